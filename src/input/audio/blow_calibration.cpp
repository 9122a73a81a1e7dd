#include "input/audio/blow_calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <span>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"

namespace flowsculpt::input::audio {

namespace json = core::json;

namespace {

constexpr std::size_t kMaxBytes = 16 * 1024;
constexpr json::Limits kLimits{kMaxBytes, 4, 256};

float percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0f;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

bool inside(double t, const double span[2]) { return t > span[0] && t <= span[1]; }

/// Share of the blocks in `span` (from `skip_s` after its start) that are blowing.
float blowing_share(const std::vector<BlowFrame>& frames, const double span[2], double skip_s) {
  std::size_t n = 0, on = 0;
  for (const BlowFrame& f : frames)
    if (f.t > span[0] + skip_s && f.t <= span[1]) ++n, on += f.blowing;
  return n ? float(on) / float(n) : 0.0f;
}

core::Status check_spans(const AudioClip& clip, const CalibrationSpans& s) {
  const struct {
    const char* name;
    const double* span;
    double min_s;
  } parts[] = {{"quiet", s.quiet, 1.0}, {"blow", s.blow, 0.2}, {"speech", s.speech, 1.0}};
  double last_end = 0.0;
  for (const auto& p : parts) {
    char buf[200];
    if (!(p.span[1] - p.span[0] >= p.min_s) || p.span[0] < last_end - 1e-9 ||
        p.span[1] > clip.seconds() + 1e-6) {
      std::snprintf(buf, sizeof buf,
                    "calibration: the %s span %.2f-%.2f s must last at least %.1f s, come after the "
                    "one before and end within the recording (%.2f s)",
                    p.name, p.span[0], p.span[1], p.min_s, clip.seconds());
      return core::Error{buf};
    }
    last_end = p.span[1];
  }
  return {};
}

}  // namespace

bool parse_span(std::string_view text, double span[2]) {
  const std::size_t dash = text.find('-', 1);
  if (dash == std::string_view::npos) return false;
  double a = 0, b = 0;
  const auto ra = std::from_chars(text.data(), text.data() + dash, a);
  const auto rb = std::from_chars(text.data() + dash + 1, text.data() + text.size(), b);
  if (ra.ec != std::errc{} || ra.ptr != text.data() + dash || rb.ec != std::errc{} ||
      rb.ptr != text.data() + text.size() || !(a >= 0.0 && b > a && b < 1e6))
    return false;
  span[0] = a, span[1] = b;
  return true;
}

core::Result<BlowCalibration> calibrate(const AudioClip& clip, const CalibrationSpans& spans,
                                        const BlowParams& base) {
  if (auto s = check_spans(clip, spans); !s) return s.error();
  // What the quiet and the blow read against the floor, with the defaults.
  const std::vector<BlowFrame> frames = analyze(clip, base);
  std::vector<float> quiet, blow;
  for (const BlowFrame& f : frames) {
    if (inside(f.t, spans.quiet) && f.t > spans.quiet[0] + 0.5) quiet.push_back(f.snr_db);
    if (inside(f.t, spans.blow)) blow.push_back(f.snr_db);
  }
  BlowCalibration c;
  c.quiet_snr_db = percentile(quiet, 0.99);
  // The blow's loud blocks: those above the quiet's 99th percentile + 3 dB.
  std::vector<float> loud;
  for (float s : blow)
    if (s >= c.quiet_snr_db + 3.0f) loud.push_back(s);
  if (loud.size() < 20)
    return core::Error{"calibration: no blow heard in the blow span " +
                       json::fmt(spans.blow[0]) + "-" + json::fmt(spans.blow[1]) +
                       " s (blow for a second or more, closer to the microphone)"};
  c.blow_snr_db = percentile(loud, 0.5);
  // Candidate onset thresholds from 6 dB under the blow's median (at least 3 dB over the
  // room's loudest quiet blocks, 6 dB at least) up to the default + 6 dB, each with sustain 4
  // dB lower and strength 1 at the blow's 90th percentile. The one that detects most of the
  // blow while the sentence reads ≤ 1% blowing wins (each point of sentence over 1% costs ten
  // of the blow's); at a tie, the more sensitive one.
  const float lowest = std::max({6.0f, c.quiet_snr_db + 3.0f, std::min(base.on_snr_db, c.blow_snr_db - 6.0f)});
  BlowParams p = base;
  BlowCalibration best;
  float best_score = 0.0f;
  bool have = false;
  for (float on = lowest; on <= base.on_snr_db + 6.0f + 1e-3f; on += 1.0f) {
    BlowCalibration t = c;
    t.on_snr_db = on;
    t.off_snr_db = std::clamp(on - 4.0f, std::min(c.quiet_snr_db + 1.0f, on), on);
    t.full_snr_db = std::clamp(percentile(loud, 0.9), t.off_snr_db + 6.0f, 100.0f);
    apply(t, p);
    const std::vector<BlowFrame> check = analyze(clip, p);
    t.speech_blowing = blowing_share(check, spans.speech, 0.0);
    std::size_t n = 0, on_blocks = 0;  // the blow's loud blocks, detected
    for (std::size_t i = 0; i < check.size(); ++i)
      if (inside(check[i].t, spans.blow) && frames[i].snr_db >= c.quiet_snr_db + 3.0f)
        ++n, on_blocks += check[i].blowing;
    t.blow_recall = n ? float(on_blocks) / float(n) : 0.0f;
    const float score = t.blow_recall - 10.0f * std::max(0.0f, t.speech_blowing - 0.01f);
    if (!have || score > best_score) best = t, best_score = score, have = true;
  }
  return best;
}

void apply(const BlowCalibration& c, BlowParams& p) {
  p.on_snr_db = c.on_snr_db;
  p.off_snr_db = c.off_snr_db;
  p.full_snr_db = c.full_snr_db;
}

std::string calibration_json(const BlowCalibration& c) {
  return "{\n  \"version\": 1,\n  \"on_snr_db\": " + json::num(c.on_snr_db) +
         ",\n  \"off_snr_db\": " + json::num(c.off_snr_db) +
         ",\n  \"full_snr_db\": " + json::num(c.full_snr_db) +
         ",\n  \"quiet_snr_db\": " + json::num(c.quiet_snr_db) +
         ",\n  \"blow_snr_db\": " + json::num(c.blow_snr_db) +
         ",\n  \"blow_recall\": " + json::num(c.blow_recall) +
         ",\n  \"speech_blowing\": " + json::num(c.speech_blowing) + "\n}\n";
}

core::Result<BlowCalibration> load_calibration(const std::string& path) {
  auto read = [](const json::Node& root, const std::string&) -> core::Result<BlowCalibration> {
    const json::Obj top(root, "",
                        {"version", "on_snr_db", "off_snr_db", "full_snr_db", "quiet_snr_db",
                         "blow_snr_db", "blow_recall", "speech_blowing"},
                        "a blow calibration object {\"version\": 1, \"on_snr_db\": ..., ...}");
    json::integer_in(top.require("version", "1"), "version", 1, 1);
    BlowCalibration c;
    c.on_snr_db = json::number_in(top.require("on_snr_db", "a number in dB"), "on_snr_db", 0.0, 60.0, json::Lo::kClosed, " dB");
    c.off_snr_db = json::number_in(top.require("off_snr_db", "a number in dB"), "off_snr_db", 0.0, c.on_snr_db, json::Lo::kClosed, " dB (at most on_snr_db)");
    c.full_snr_db = json::number_in(top.require("full_snr_db", "a number in dB"), "full_snr_db", c.off_snr_db, 100.0, json::Lo::kOpen, " dB (above off_snr_db)");
    auto optional = [&](const char* key, float& out, double lo, double hi) {
      if (const json::Node* v = top.get(key)) out = json::number_in(*v, key, lo, hi);
    };
    optional("quiet_snr_db", c.quiet_snr_db, -100.0, 100.0);
    optional("blow_snr_db", c.blow_snr_db, -100.0, 100.0);
    optional("blow_recall", c.blow_recall, 0.0, 1.0);
    optional("speech_blowing", c.speech_blowing, 0.0, 1.0);
    return c;
  };
  return json::load_file(path, kMaxBytes, [&](std::string_view text, const std::string& name) {
    return json::read_document<BlowCalibration>(text, name, kLimits, "the blow calibration", read);
  });
}

core::Status save_calibration(const std::string& path, const BlowCalibration& c) {
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) return core::Error{path + ": cannot create its folder: " + ec.message()};
  const std::string text = calibration_json(c);
  return core::write_file_atomic(path, std::span<const char>(text.data(), text.size()));
}

std::string calibration_path(const std::string& dir) { return dir.empty() ? dir : dir + "/blow.json"; }

std::string apply_saved_calibration(const std::string& dir, BlowParams& p) {
  const std::string path = calibration_path(dir);
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return "";
  auto c = load_calibration(path);
  if (!c) return c.error().message + ", using the defaults";
  BlowParams q = p;
  apply(c.value(), q);
  if (auto s = validate(q); !s) return path + ": " + s.error().message + ", using the defaults";
  p = q;
  return "using calibration " + path;
}

}  // namespace flowsculpt::input::audio
