#include "input/leap/frame.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "input/leap/frame_json.hpp"

namespace flowsculpt::input::leap {

using Json = nlohmann::json;

std::string_view to_string(DropReason reason) {
  switch (reason) {
    case DropReason::kTooLarge:
      return "too_large";
    case DropReason::kTooDeep:
      return "too_deep";
    case DropReason::kMalformedJson:
      return "malformed_json";
    case DropReason::kNotAFrame:
      return "not_a_frame";
    case DropReason::kMissingField:
      return "missing_field";
    case DropReason::kWrongType:
      return "wrong_type";
    case DropReason::kNotFinite:
      return "not_finite";
    case DropReason::kOutOfRange:
      return "out_of_range";
    case DropReason::kTooManyHands:
      return "too_many_hands";
    case DropReason::kTooManyPointables:
      return "too_many_pointables";
    case DropReason::kIncompleteHand:
      return "incomplete_hand";
    case DropReason::kCount_:
      break;
  }
  return "?";
}

void DropCounter::add(const FrameError& error) {
  const auto i = std::size_t(error.reason);
  if (i >= counts_.size()) return;
  if (counts_[i]++ == 0) first_[i] = error.message;
}

std::uint64_t DropCounter::total() const {
  std::uint64_t n = 0;
  for (std::uint64_t c : counts_) n += c;
  return n;
}

std::string DropCounter::summary() const {
  const std::uint64_t n = total();
  if (n == 0) return {};
  std::string s = "dropped " + std::to_string(n) + (n == 1 ? " frame:" : " frames:");
  bool first = true;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    if (counts_[i] == 0) continue;
    s += first ? " " : ", ";
    first = false;
    s += std::string(to_string(DropReason(i))) + " " + std::to_string(counts_[i]) +
         " (first: " + first_[i] + ")";
  }
  return s;
}

namespace detail {

int json_depth(std::string_view text, int stop_above) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (deepest > stop_above) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

namespace {

// One refusal in flight: the first problem found wins.
struct Fail {
  DropReason reason;
  std::string message;
};

class Reader {
 public:
  explicit Reader(const FrameLimits& limits) : limits_(limits) {}
  bool failed() const { return failed_; }
  FrameError error() const { return {reason_, message_}; }

  bool fail(DropReason r, std::string msg) {
    if (!failed_) {
      failed_ = true;
      reason_ = r;
      message_ = std::move(msg);
    }
    return false;
  }

  const Json* field(const Json& obj, const char* key, const std::string& where, bool required) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(DropReason::kMissingField, where + key + ": missing");
      return nullptr;
    }
    return &*it;
  }

  bool number(const Json& obj, const char* key, const std::string& where, double& out,
              bool required = true) {
    const Json* v = field(obj, key, where, required);
    if (!v) return !required;
    if (!v->is_number()) return fail(DropReason::kWrongType, where + key + ": not a number");
    out = v->get<double>();
    if (!std::isfinite(out)) return fail(DropReason::kNotFinite, where + key + ": not finite");
    return true;
  }

  bool integer(const Json& obj, const char* key, const std::string& where, std::int64_t& out,
               bool required = true) {
    double d = 0.0;
    const bool had = obj.contains(key);
    if (!number(obj, key, where, d, required)) return false;
    if (!had) return true;
    // ±2^53: every integer there is exact in a double, and it fits an int64.
    if (d != std::floor(d) || std::fabs(d) > 9007199254740992.0) {
      return fail(DropReason::kOutOfRange, where + key + ": not an integer in range");
    }
    out = std::int64_t(d);
    return true;
  }

  bool vec3(const Json& obj, const char* key, const std::string& where, core::Vec3& out,
            bool required = true) {
    const Json* v = field(obj, key, where, required);
    if (!v) return !required;
    if (!v->is_array() || v->size() != 3) {
      return fail(DropReason::kWrongType, where + key + ": not an array of 3 numbers");
    }
    float c[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const Json& e = (*v)[i];
      if (!e.is_number()) {
        return fail(DropReason::kWrongType, where + key + ": not an array of 3 numbers");
      }
      const double d = e.get<double>();
      if (!std::isfinite(d)) return fail(DropReason::kNotFinite, where + key + ": not finite");
      if (std::fabs(d) > double(limits_.max_abs_mm)) {
        return fail(DropReason::kOutOfRange, where + key + ": coordinate beyond " +
                                                 std::to_string(int(limits_.max_abs_mm)) + " mm");
      }
      c[i] = float(d);
    }
    out = {c[0], c[1], c[2]};
    return true;
  }

  bool direction(const Json& obj, const char* key, const std::string& where, core::Vec3& out) {
    if (!vec3(obj, key, where, out)) return false;
    const float n = length(out);
    if (!(n > 1e-3f)) return fail(DropReason::kOutOfRange, where + key + ": zero direction");
    return true;  // kept as sent (exact round trips); measure() normalizes
  }

 private:
  const FrameLimits& limits_;
  bool failed_ = false;
  DropReason reason_ = DropReason::kMalformedJson;
  std::string message_;
};

}  // namespace

ParseResult parse_frame_value(const Json& j, const FrameLimits& limits) {
  ParseResult r;
  Reader in(limits);
  auto done = [&]() {
    r.error = in.error();
    if (r.error.message.empty()) r.error.message = "invalid frame";
    r.frame = {};
    return r;
  };
  if (!j.is_object()) {
    in.fail(DropReason::kNotAFrame, "not a frame object");
    return done();
  }
  // A v6 frame always carries "hands" and "pointables"; anything else is another message.
  const Json* hands = in.field(j, "hands", "", false);
  const Json* pointables = in.field(j, "pointables", "", false);
  if (!hands && !pointables) {
    in.fail(DropReason::kNotAFrame, "not a frame object (no \"hands\" / \"pointables\")");
    return done();
  }
  if (!hands || !pointables) {
    in.fail(DropReason::kMissingField, hands ? "pointables: missing" : "hands: missing");
    return done();
  }
  if (!hands->is_array()) {
    in.fail(DropReason::kWrongType, "hands: not an array");
    return done();
  }
  if (!pointables->is_array()) {
    in.fail(DropReason::kWrongType, "pointables: not an array");
    return done();
  }
  if (hands->size() > std::size_t(limits.max_hands)) {
    in.fail(DropReason::kTooManyHands, "hands: " + std::to_string(hands->size()) +
                                           " hands (at most " + std::to_string(limits.max_hands) +
                                           ")");
    return done();
  }
  if (pointables->size() > std::size_t(limits.max_pointables)) {
    in.fail(DropReason::kTooManyPointables, "pointables: " + std::to_string(pointables->size()) +
                                                " (at most " +
                                                std::to_string(limits.max_pointables) + ")");
    return done();
  }
  LeapFrame& f = r.frame;
  if (!in.integer(j, "id", "", f.id, false)) return done();
  double ts = 0.0;
  if (!in.number(j, "timestamp", "", ts)) return done();
  if (ts < 0.0 || ts > 9.0e18) {
    in.fail(DropReason::kOutOfRange, "timestamp: negative or beyond int64 µs");
    return done();
  }
  f.timestamp_us = std::int64_t(ts);
  if (const Json* box = in.field(j, "interactionBox", "", false)) {
    if (!box->is_object()) {
      in.fail(DropReason::kWrongType, "interactionBox: not an object");
      return done();
    }
    if (!in.vec3(*box, "center", "interactionBox.", f.box.center) ||
        !in.vec3(*box, "size", "interactionBox.", f.box.size)) {
      return done();
    }
    if (!(f.box.size.x > 1.0f && f.box.size.y > 1.0f && f.box.size.z > 1.0f)) {
      in.fail(DropReason::kOutOfRange, "interactionBox.size: not > 1 mm");
      return done();
    }
  }

  f.hands.reserve(hands->size());
  for (std::size_t h = 0; h < hands->size(); ++h) {
    const Json& jh = (*hands)[h];
    const std::string where = "hands[" + std::to_string(h) + "].";
    if (!jh.is_object()) {
      in.fail(DropReason::kWrongType, where.substr(0, where.size() - 1) + ": not an object");
      return done();
    }
    LeapHand hand;
    if (!in.integer(jh, "id", where, hand.id)) return done();
    const Json* type = in.field(jh, "type", where, true);
    if (!type) return done();
    if (!type->is_string() || (*type != "left" && *type != "right")) {
      in.fail(DropReason::kWrongType, where + "type: not \"left\" or \"right\"");
      return done();
    }
    hand.type = *type == "left" ? HandType::kLeft : HandType::kRight;
    if (!in.vec3(jh, "palmPosition", where, hand.palm) ||
        !in.direction(jh, "direction", where, hand.direction) ||
        !in.direction(jh, "palmNormal", where, hand.normal)) {
      return done();
    }
    double ps = 0.0, gs = 0.0;
    if (!in.number(jh, "pinchStrength", where, ps, false) ||
        !in.number(jh, "grabStrength", where, gs, false)) {
      return done();
    }
    hand.pinch_strength = float(ps);
    hand.grab_strength = float(gs);
    for (const LeapHand& other : f.hands) {
      if (other.id == hand.id) {
        in.fail(DropReason::kOutOfRange,
                where + "id: two hands with id " + std::to_string(hand.id));
        return done();
      }
    }
    f.hands.push_back(hand);
  }

  std::vector<std::array<bool, finger::kCount>> seen(f.hands.size());
  for (std::size_t p = 0; p < pointables->size(); ++p) {
    const Json& jp = (*pointables)[p];
    const std::string where = "pointables[" + std::to_string(p) + "].";
    if (!jp.is_object()) {
      in.fail(DropReason::kWrongType, where.substr(0, where.size() - 1) + ": not an object");
      return done();
    }
    if (const auto tool = jp.find("tool"); tool != jp.end() && tool->is_boolean() && *tool) {
      continue;  // a pencil held in the hand: not a finger
    }
    std::int64_t hand_id = 0, type = 0;
    if (!in.integer(jp, "handId", where, hand_id) || !in.integer(jp, "type", where, type)) {
      return done();
    }
    if (type < 0 || type >= finger::kCount) {
      in.fail(DropReason::kOutOfRange, where + "type: not a finger type 0..4");
      return done();
    }
    std::size_t h = 0;
    while (h < f.hands.size() && f.hands[h].id != hand_id) ++h;
    if (h == f.hands.size()) continue;  // a finger of a hand the frame does not list
    LeapFinger& fg = f.hands[h].fingers[std::size_t(type)];
    if (seen[h][std::size_t(type)]) {
      in.fail(DropReason::kIncompleteHand, where + "type: finger " + std::to_string(type) +
                                               " of hand " + std::to_string(hand_id) + " twice");
      return done();
    }
    seen[h][std::size_t(type)] = true;
    if (!in.vec3(jp, "mcpPosition", where, fg.mcp) || !in.vec3(jp, "pipPosition", where, fg.pip) ||
        !in.vec3(jp, "dipPosition", where, fg.dip) || !in.vec3(jp, "tipPosition", where, fg.tip)) {
      return done();
    }
    if (const auto ext = jp.find("extended"); ext != jp.end()) {
      if (!ext->is_boolean()) {
        in.fail(DropReason::kWrongType, where + "extended: not a boolean");
        return done();
      }
      fg.extended = ext->get<bool>();
    }
  }
  for (std::size_t h = 0; h < f.hands.size(); ++h) {
    for (int k = 0; k < finger::kCount; ++k) {
      if (!seen[h][std::size_t(k)]) {
        in.fail(DropReason::kIncompleteHand, "hands[" + std::to_string(h) + "]: finger " +
                                                 std::to_string(k) + " missing from pointables");
        return done();
      }
    }
  }
  return r;
}

}  // namespace detail

namespace {
Json vec_json(core::Vec3 v) { return Json::array({double(v.x), double(v.y), double(v.z)}); }
}  // namespace

std::string to_json_text(const LeapFrame& f) {
  Json j;
  j["id"] = f.id;
  j["timestamp"] = f.timestamp_us;
  j["interactionBox"] = {{"center", vec_json(f.box.center)}, {"size", vec_json(f.box.size)}};
  j["hands"] = Json::array();
  j["pointables"] = Json::array();
  for (const LeapHand& h : f.hands) {
    j["hands"].push_back({{"id", h.id},
                          {"type", h.type == HandType::kLeft ? "left" : "right"},
                          {"palmPosition", vec_json(h.palm)},
                          {"direction", vec_json(h.direction)},
                          {"palmNormal", vec_json(h.normal)},
                          {"pinchStrength", double(h.pinch_strength)},
                          {"grabStrength", double(h.grab_strength)}});
    for (std::size_t k = 0; k < h.fingers.size(); ++k) {
      const LeapFinger& fg = h.fingers[k];
      j["pointables"].push_back({{"id", h.id * 10 + std::int64_t(k)},
                                 {"handId", h.id},
                                 {"type", int(k)},
                                 {"tool", false},
                                 {"extended", fg.extended},
                                 {"mcpPosition", vec_json(fg.mcp)},
                                 {"pipPosition", vec_json(fg.pip)},
                                 {"dipPosition", vec_json(fg.dip)},
                                 {"tipPosition", vec_json(fg.tip)}});
    }
  }
  return j.dump();
}

ParseResult parse_frame(std::string_view json, const FrameLimits& limits) {
  ParseResult r;
  if (json.size() > limits.max_message_bytes) {
    r.error = {DropReason::kTooLarge, "message of " + std::to_string(json.size()) +
                                          " bytes (at most " +
                                          std::to_string(limits.max_message_bytes) + ")"};
    return r;
  }
  if (detail::json_depth(json, limits.max_depth) > limits.max_depth) {
    r.error = {DropReason::kTooDeep,
               "nested deeper than " + std::to_string(limits.max_depth) + " levels"};
    return r;
  }
  const Json j = Json::parse(json.begin(), json.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    r.error = {DropReason::kMalformedJson, "not valid JSON"};
    return r;
  }
  return detail::parse_frame_value(j, limits);
}

}  // namespace flowsculpt::input::leap
