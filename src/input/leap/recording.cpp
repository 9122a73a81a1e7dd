#include "input/leap/recording.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "input/leap/frame_json.hpp"

namespace flowsculpt::input::leap {

using Json = nlohmann::json;

core::Result<Recording> parse_recording(std::string_view text, std::string_view name,
                                        const RecordingLimits& limits) {
  const std::string where = std::string(name) + ": ";
  if (text.size() > limits.max_file_bytes) {
    return core::Error{where + "file of " + std::to_string(text.size()) + " bytes (at most " +
                       std::to_string(limits.max_file_bytes) + ")"};
  }
  // metadata + frames array + a frame's own depth.
  const int max_depth = limits.frame.max_depth + 2;
  if (detail::json_depth(text, max_depth) > max_depth) {
    return core::Error{where + "JSON nested deeper than " + std::to_string(max_depth) + " levels"};
  }
  Json j;
  try {
    j = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.byte is the 1-based offset where parsing stopped.
    return core::Error{where + "not valid JSON at byte " + std::to_string(e.byte) +
                       " (a LeapJS playback recording is {\"metadata\": ..., \"frames\": [...]})"};
  } catch (const Json::exception& e) {  // e.g. out_of_range: a number that overflows
    return core::Error{where + "not valid JSON (" + e.what() + ")"};
  }
  if (!j.is_object()) {
    return core::Error{where +
                       "not a LeapJS playback recording (expected an object with "
                       "\"metadata\" and \"frames\")"};
  }
  const auto frames = j.find("frames");
  if (frames == j.end()) return core::Error{where + "frames: missing"};
  if (!frames->is_array()) return core::Error{where + "frames: not an array"};
  if (frames->size() > limits.max_frames) {
    return core::Error{where + "frames: " + std::to_string(frames->size()) + " entries (at most " +
                       std::to_string(limits.max_frames) + ")"};
  }
  Recording rec;
  if (const auto meta = j.find("metadata"); meta != j.end()) {
    if (!meta->is_object()) return core::Error{where + "metadata: not an object"};
    if (const auto pv = meta->find("protocolVersion"); pv != meta->end()) {
      if (!pv->is_number() || pv->get<double>() != 6.0) {
        return core::Error{where + "metadata.protocolVersion: not 6 (only v6 frames are read)"};
      }
    }
    if (const auto n = meta->find("frames"); n != meta->end() && n->is_number_integer()) {
      rec.declared_frames = n->get<std::int64_t>();
    }
  }
  rec.frames.reserve(frames->size());
  for (std::size_t i = 0; i < frames->size(); ++i) {
    const Json& f = (*frames)[i];
    if (!f.is_object()) {
      ++rec.skipped;
      continue;
    }
    ParseResult p = detail::parse_frame_value(f, limits.frame);
    if (!p.ok()) {
      return core::Error{where + "frames[" + std::to_string(i) + "]: " + p.error.message};
    }
    rec.frames.push_back(std::move(p.frame));
    rec.file_index.push_back(i);
  }
  if (rec.frames.empty()) return core::Error{where + "frames: no frame objects"};
  return rec;
}

core::Result<Recording> load_recording(const std::string& path, const RecordingLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Error{path + ": cannot open the file"};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return core::Error{path + ": cannot read the file"};
  if (std::size_t(size) > limits.max_file_bytes) {
    return core::Error{path + ": file of " + std::to_string(size) + " bytes (at most " +
                       std::to_string(limits.max_file_bytes) + ")"};
  }
  in.seekg(0, std::ios::beg);
  std::string text(std::size_t(size), '\0');
  if (!in.read(text.data(), size)) return core::Error{path + ": cannot read the file"};
  return parse_recording(text, path, limits);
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
