#pragma once
/// The hand tracker in the studio ([seed000 §3], [seed001 §4.5.1]): frames from the Leap /
/// Ultraleap service (input::LeapWsClient) → finger states (input::leap::HandTracker) →
/// Shape mode: Table 1's commands (input::GestureRecognizer); Sketch mode: brush at the right
/// index tip, hand sphere at the left palm (input::leap::SketchHands). The mouse keeps working
/// beside it; without a service the status reads "hand tracker: not found (retrying ...)".
#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/math.hpp"
#include "input/gesture_table.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/tracker.hpp"
#include "input/leap_ws/leap_ws_client.hpp"

namespace flowsculpt::studio {

class HandInput {
 public:
  /// `url`: the service (ws://127.0.0.1:6437/v6.json) or "off". `canvas`: the Shape scene's
  /// container (the interaction box maps onto it); `volume`: the sketch volume.
  HandInput(const std::string& url, core::Box2 canvas, core::Box3 volume);
  /// Takes the frames that arrived since the last call; the Commands they produce for the
  /// mode on screen are appended to `out` (their t is the frame time: the caller stamps them).
  void update(bool sketch_mode, std::vector<core::Command>& out);
  /// Tells the service whether the window has the focus (it favours the focused app).
  void set_focused(bool focused);
  /// "hand tracker: connected (service 2.3.1)", "hand tracker: off", ...
  std::string status() const;
  /// Dots along both hands' projected skeletons [canvas m] (empty when no hand is seen).
  const std::vector<core::Vec2>& overlay() const { return overlay_; }
  /// Frames taken so far, and those dropped as malformed (summary "" when none).
  std::uint64_t frames() const { return frames_; }
  std::string drop_summary() const { return drops_.summary(); }

 private:
  std::unique_ptr<input::LeapWsClient> client_;
  std::string error_;
  input::leap::HandTracker tracker_;
  input::GestureRecognizer recognizer_;
  bool recognizer_fitted_ = false;
  input::leap::SketchHands sketch_;
  input::leap::DropCounter drops_;
  std::vector<std::string> texts_;
  std::vector<core::Vec2> overlay_;
  std::uint64_t frames_ = 0;
  bool focused_ = true;
};

}  // namespace flowsculpt::studio
