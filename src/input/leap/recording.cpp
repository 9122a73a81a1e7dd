#include "input/leap/recording.hpp"

#include <charconv>
#include <string>
#include <thread>

#include "core/json_reader.hpp"
#include "input/leap/frame_json.hpp"

// A recording is a file a person keeps and edits: it is read like every such file, by the
// strict positioned reader of core/json_reader.hpp, with one-line errors
// "NAME:LINE:COL: FIELD: what". Each frame object goes through the frame reader that live
// messages use (frame_json.hpp). No exception leaves json::read_document().

namespace flowsculpt::input::leap {
namespace {

namespace json = core::json;
using detail::member;
using json::Kind;
using json::Node;

Recording read_recording(const Node& root, const RecordingLimits& limits) {
  // Keys other than these two (and metadata's other keys) are the player's business: kept
  // out of the way, not refused.
  if (root.kind != Kind::kObject) {
    json::fail_type(root, "top level",
                    "a LeapJS playback recording {\"metadata\": {...}, \"frames\": [...]}");
  }
  const Node* frames = member(root, "frames");
  if (frames == nullptr) {
    json::fail(root.pos, "frames", "missing required key (expected an array of frames)");
  }
  if (frames->kind != Kind::kArray) json::fail_type(*frames, "frames", "an array of frames");
  if (frames->items.size() > limits.max_frames) {
    json::fail(frames->pos, "frames",
               std::to_string(frames->items.size()) + " entries (at most " +
                   std::to_string(limits.max_frames) + ")");
  }
  Recording rec;
  if (const Node* meta = member(root, "metadata")) {
    if (meta->kind != Kind::kObject) json::fail_type(*meta, "metadata", "an object");
    if (const Node* pv = member(*meta, "protocolVersion")) {
      if (pv->kind != Kind::kNumber ||
          json::number(*pv, "metadata.protocolVersion", "6").d != 6.0) {
        json::fail(pv->pos, "metadata.protocolVersion", "not 6 (only v6 frames are read)");
      }
    }
    if (const Node* n = member(*meta, "frames"); n != nullptr && n->kind == Kind::kNumber) {
      // The count the player declared, when written as an integer; only reported.
      std::int64_t declared = 0;
      const auto [end, ec] =
          std::from_chars(n->raw.data(), n->raw.data() + n->raw.size(), declared);
      if (ec == std::errc() && end == n->raw.data() + n->raw.size()) rec.declared_frames = declared;
    }
  }
  rec.frames.reserve(frames->items.size());
  for (std::size_t i = 0; i < frames->items.size(); ++i) {
    const Node& f = frames->items[i];
    if (f.kind != Kind::kObject) {
      ++rec.skipped;  // playback metadata
      continue;
    }
    try {
      rec.frames.push_back(detail::read_frame(f, limits.frame));
    } catch (const detail::FrameRefusal& e) {
      const std::string entry = json::index_path("frames", i);
      json::fail(e.pos, e.field.empty() ? entry : entry + "." + e.field, e.what);
    }
    rec.file_index.push_back(i);
  }
  if (rec.frames.empty()) json::fail(frames->pos, "frames", "no frame objects");
  return rec;
}

}  // namespace

core::Result<Recording> parse_recording(std::string_view text, std::string_view name,
                                        const RecordingLimits& limits) {
  // The top-level object and the frames array hold the frames.
  const json::Limits bounds{limits.max_file_bytes, limits.frame.max_depth + 2, limits.max_values};
  return json::read_document<Recording>(
      text, std::string(name), bounds, "the recording",
      [&](const Node& root, const std::string&) -> core::Result<Recording> {
        return read_recording(root, limits);
      });
}

core::Result<Recording> load_recording(const std::string& path, const RecordingLimits& limits) {
  return json::load_file(path, limits.max_file_bytes,
                         [&](std::string_view text, const std::string& name) {
                           return parse_recording(text, name, limits);
                         });
}

bool Recorder::add(std::string_view message, const FrameLimits& limits) {
  const ParseResult p = parse_frame(message, limits);
  if (!p.ok()) {
    drops_.add(p.error);
    return false;
  }
  if (bytes_ + message.size() > max_bytes_) {
    drops_.add(
        {DropReason::kTooLarge, "recording full (" + std::to_string(max_bytes_) + " bytes)"});
    return false;
  }
  bytes_ += message.size();
  frames_.emplace_back(message);
  return true;
}

std::string Recorder::to_json() const {
  std::string s;
  s.reserve(bytes_ + frames_.size() * 2 + 160);
  s += "{\"metadata\":{\"formatVersion\":1,\"generatedBy\":\"flowsculpt\",\"protocolVersion\":6,"
       "\"frames\":";
  s += std::to_string(frames_.size());
  s += "},\n\"frames\":[";
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (i) s += ",\n";
    s += frames_[i];
  }
  s += "]}\n";
  return s;
}

std::optional<LeapFrame> MessageFrameSource::next() {
  while (std::optional<std::string> m = messages_.next()) {
    ParseResult p = parse_frame(*m, limits_);
    if (p.ok()) {
      ++accepted_;
      return std::move(p.frame);
    }
    drops_.add(p.error);
  }
  return std::nullopt;
}

std::optional<LeapFrame> RecordingSource::next() {
  if (i_ >= rec_.frames.size()) return std::nullopt;
  return rec_.frames[i_++];
}

std::int64_t SteadyClock::now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyClock::sleep_until_us(std::int64_t t_us) {
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::microseconds(t_us)));
}

std::optional<LeapFrame> Playback::next() {
  std::optional<LeapFrame> f = src_.next();
  if (!f || pacing_ == Pacing::kAsFastAsPossible) return f;
  const std::int64_t ts = f->timestamp_us;
  if (!started_ || ts < last_ts_ || ts - last_ts_ > max_gap_us_) {
    started_ = true;
    wall0_ = clock_.now_us();
    ts0_ = ts;
  } else {
    clock_.sleep_until_us(wall0_ + (ts - ts0_));
  }
  last_ts_ = ts;
  return f;
}

}  // namespace flowsculpt::input::leap
