// flowsculpt hands: per-frame finger states and recognized commands from Leap frames (a
// recording file, or the live service at ws://…). A debugging tool for users with a device;
// docs/hand-tracking.md.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <memory>
#include <thread>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "core/atomic_file.hpp"
#include "core/command.hpp"
#include "input/gesture_table.hpp"
#include "input/leap/agreement.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/recording.hpp"
#include "input/leap/tracker.hpp"
#include "input/leap_ws/leap_ws_client.hpp"
#include "io/scene_json.hpp"

namespace flowsculpt::cli {

namespace leap = input::leap;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) { g_stop = 1; }

// Live frames from the Leap / Ultraleap service: each text message the WebSocket client
// received is one message here. next() waits for the next one (printing the tracker's status
// line to stderr whenever it changes: connecting, not found and retrying, connected) and
// returns nullopt on Ctrl+C.
class WsMessageSource final : public leap::MessageSource {
 public:
  explicit WsMessageSource(std::unique_ptr<input::LeapWsClient> client) : client_(std::move(client)) {}
  std::optional<std::string> next() override {
    while (pending_.empty()) {
      if (g_stop) return std::nullopt;
      const input::LeapWsStatus st = client_->status();
      if (st.text != last_status_) {
        std::fprintf(stderr, "%s%s%s\n", st.text.c_str(), st.reason.empty() ? "" : ": ", st.reason.c_str());
        last_status_ = st.text;
      }
      if (client_->poll(batch_) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      for (std::string& m : batch_) pending_.push_back(std::move(m));
    }
    std::string m = std::move(pending_.front());
    pending_.pop_front();
    return m;
  }

 private:
  std::unique_ptr<input::LeapWsClient> client_;
  std::vector<std::string> batch_;
  std::deque<std::string> pending_;
  std::string last_status_;
};

std::unique_ptr<leap::MessageSource> open_websocket(const std::string& url, std::string& error) {
  input::LeapWsOptions options;
  options.url = url;
  auto client = input::LeapWsClient::start(options);
  if (!client) {
    error = client.error().message;
    return nullptr;
  }
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // live: each frame's line at once, also into a pipe
  return std::make_unique<WsMessageSource>(std::move(client).value());
}

// A message source that keeps a copy of every message for --record.
class TeeSource final : public leap::MessageSource {
 public:
  TeeSource(leap::MessageSource& src, leap::Recorder* rec) : src_(src), rec_(rec) {}
  std::optional<std::string> next() override {
    std::optional<std::string> m = src_.next();
    if (m && rec_) rec_->add(*m);
    return m;
  }

 private:
  leap::MessageSource& src_;
  leap::Recorder* rec_;
};

std::string fingers(const input::HandState& h) {
  if (!h.present) return "-----";
  static constexpr char kLetters[] = "TIMRP";
  std::string s(5, '.');
  for (int f = 0; f < 5; ++f) {
    if (h.up[f]) s[std::size_t(f)] = kLetters[f];
  }
  return s;
}

std::string describe(const core::Command& c) {
  std::string s(core::to_string(c.kind));
  char buf[160];
  switch (c.kind) {
    case core::CommandKind::kStrokeBegin:
    case core::CommandKind::kStrokeExtend:
      std::snprintf(buf, sizeof buf, " %s (%.3f,%.3f)", std::string(to_string(c.target)).c_str(),
                    double(c.point.x), double(c.point.y));
      s += buf;
      break;
    case core::CommandKind::kStrokeEnd:
    case core::CommandKind::kSelect:
      s += ' ';
      s += to_string(c.target);
      break;
    case core::CommandKind::kAttract:
    case core::CommandKind::kScale:
      s += c.on ? " on" : " off";
      break;
    case core::CommandKind::kTouch:
      std::snprintf(buf, sizeof buf, " %s (%zu points)", c.on ? "on" : "off", c.points.size());
      s += buf;
      break;
    case core::CommandKind::kFlow:
    case core::CommandKind::kViscosityBegin:
    case core::CommandKind::kViscosity:
      std::snprintf(buf, sizeof buf, " %.4g", double(c.value));
      s += buf;
      break;
    case core::CommandKind::kBrushBegin:
    case core::CommandKind::kBrushExtend:
    case core::CommandKind::kHand:
      std::snprintf(buf, sizeof buf, "%s (%.3f,%.3f,%.3f)",
                    c.kind == core::CommandKind::kHand ? (c.on ? " on" : " off") : "",
                    double(c.position.x), double(c.position.y), double(c.position.z));
      s += buf;
      break;
    default:
      break;
  }
  return s;
}

}  // namespace

int run_hands(const HandsArgs& args) {
  core::Box2 canvas{{0, 0}, {1, 1}};
  if (!args.scene.empty()) {
    auto scene = io::load_scene(args.scene);
    if (!scene) {
      std::fprintf(stderr, "flowsculpt hands: %s\n", scene.error().message.c_str());
      return 1;
    }
    canvas = scene.value().scene.container;
  }
  leap::FingerOptions fopts =
      args.thumb == "palm" ? leap::FingerOptions::palm_thumb() : leap::FingerOptions{};
  if (args.method == "palm") fopts.method = leap::FingerMethod::kPalmTip;

  std::optional<leap::Recording> recording;
  std::unique_ptr<leap::MessageSource> live;
  std::unique_ptr<TeeSource> tee;
  std::unique_ptr<leap::MessageFrameSource> live_frames;
  std::unique_ptr<leap::RecordingSource> file_frames;
  leap::Recorder recorder;
  leap::FrameSource* source = nullptr;
  const bool is_ws = args.source.rfind("ws://", 0) == 0 || args.source.rfind("wss://", 0) == 0;
  if (is_ws) {
    std::string error;
    live = open_websocket(args.source, error);
    if (!live) {
      std::fprintf(stderr, "flowsculpt hands: %s\n", error.c_str());
      return 2;
    }
    tee = std::make_unique<TeeSource>(*live, args.record.empty() ? nullptr : &recorder);
    live_frames = std::make_unique<leap::MessageFrameSource>(*tee);
    source = live_frames.get();
  } else {
    auto rec = leap::load_recording(args.source);
    if (!rec) {
      std::fprintf(stderr, "flowsculpt hands: %s\n", rec.error().message.c_str());
      return 1;
    }
    recording = std::move(rec.value());
    file_frames = std::make_unique<leap::RecordingSource>(*recording);
    source = file_frames.get();
  }

  leap::SteadyClock clock;
  leap::Playback playback(
      *source, args.realtime || is_ws ? leap::Pacing::kOwnTiming : leap::Pacing::kAsFastAsPossible,
      clock);
  leap::HandTracker tracker(canvas, fopts);
  std::optional<input::GestureRecognizer> gestures;
  leap::SketchHands sketch;

  std::printf("# frame  t[s]     left  right  pinch/H  pose(L,R)  commands\n");
  std::size_t n = 0, n_commands = 0;
  leap::LabelAgreement agreement;
  while (std::optional<leap::LeapFrame> f = playback.next()) {
    if (!gestures) gestures.emplace(leap::leap_gesture_options(tracker.mapping()));
    if (!is_ws && !args.record.empty()) recorder.add(leap::to_json_text(*f));
    const leap::TrackedFrame tf = tracker.update(*f);
    agreement.add(tf);
    // The recognizer always runs, so the pose column means the same in both modes.
    std::vector<core::Command> cmds = gestures->update(tf.hands);
    if (args.sketch) cmds = sketch.update(tf, *f);
    n_commands += cmds.size();
    std::string line;
    for (const core::Command& c : cmds) {
      if (!line.empty()) line += ", ";
      line += describe(c);
    }
    char pinch[16] = "   -";
    if (tf.right.present)
      std::snprintf(pinch, sizeof pinch, "%.3f", double(tf.right.geometry.pinch));
    std::printf("%7zu  %7.4f  %s  %s  %7s  %s,%s  %s\n", n, tf.hands.t,
                fingers(tf.hands.left).c_str(), fingers(tf.hands.right).c_str(), pinch,
                std::string(to_string(gestures->left_pose())).c_str(),
                std::string(to_string(gestures->right_pose())).c_str(), line.c_str());
    ++n;
  }
  std::printf("# %zu frames, %zu commands\n", n, n_commands);
  if (args.agreement) {
    std::printf("# agreement with `extended`, %s\n", agreement.summary().c_str());
  }
  if (recording && recording->skipped > 0) {
    std::printf("# skipped %zu non-frame entries\n", recording->skipped);
  }
  if (live_frames && live_frames->drops().total() > 0) {
    std::fprintf(stderr, "flowsculpt hands: %s\n", live_frames->drops().summary().c_str());
  }
  if (!args.record.empty()) {
    const std::string text = recorder.to_json();
    if (auto s = core::write_file_atomic(args.record, text); !s) {
      std::fprintf(stderr, "flowsculpt hands: %s\n", s.error().message.c_str());
      return 1;
    }
    std::printf("# recorded %zu frames to %s\n", recorder.size(), args.record.c_str());
  }
  return 0;
}

}  // namespace flowsculpt::cli
