#include "hands.hpp"

namespace flowsculpt::studio {

HandInput::HandInput(const std::string& url, core::Box2 canvas, core::Box3 volume)
    : tracker_(canvas), sketch_(volume) {
  if (url == "off") {
    error_ = "hand tracker: off";
    return;
  }
  input::LeapWsOptions options;
  options.url = url;
  auto client = input::LeapWsClient::start(options);
  if (client) client_ = std::move(client).value();
  else error_ = "hand tracker: " + client.error().message;
}

void HandInput::set_focused(bool focused) {
  if (client_ && focused != focused_) client_->set_focused(focused);
  focused_ = focused;
}

std::string HandInput::status() const { return client_ ? client_->status().text : error_; }

void HandInput::update(bool sketch_mode, std::vector<core::Command>& out) {
  if (!client_ || client_->poll(texts_) == 0) return;
  for (const std::string& text : texts_) {
    input::leap::ParseResult parsed = input::leap::parse_frame(text);
    if (!parsed.ok()) {
      drops_.add(parsed.error);  // counted, summarized in the panel; never a crash
      continue;
    }
    ++frames_;
    const input::leap::TrackedFrame tracked = tracker_.update(parsed.frame);
    // Gesture lengths in real millimetres, once the interaction box (first frame) is known.
    if (!recognizer_fitted_) {
      recognizer_ = input::GestureRecognizer(input::leap::leap_gesture_options(tracker_.mapping()));
      recognizer_fitted_ = true;
    }
    std::vector<core::Command> commands =
        sketch_mode ? sketch_.update(tracked, parsed.frame) : recognizer_.update(tracked.hands);
    out.insert(out.end(), commands.begin(), commands.end());
    overlay_.clear();
    const float spacing = tracker_.mapping().length(6.0f);  // a dot every 6 mm of hand
    for (const input::leap::HandDrawing* d : {&tracked.left_drawing, &tracked.right_drawing})
      if (d->present) {
        const std::vector<core::Vec2> dots = input::leap::overlay_points(*d, spacing);
        overlay_.insert(overlay_.end(), dots.begin(), dots.end());
      }
  }
}

}  // namespace flowsculpt::studio
