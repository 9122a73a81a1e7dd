#include "input/leap/frame.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/names.hpp"
#include "input/leap/frame_json.hpp"

// Frames are read from core/json_reader's tree (frame_json.hpp); nlohmann::json only writes them
// (to_json_text).

namespace flowsculpt::input::leap {

using Json = nlohmann::json;

std::string_view to_string(DropReason reason) {
  using enum DropReason;
  static constexpr core::Named<DropReason> kNames[] = {{kTooLarge, "too_large"},
                                                       {kTooDeep, "too_deep"},
                                                       {kMalformedJson, "malformed_json"},
                                                       {kNotAFrame, "not_a_frame"},
                                                       {kMissingField, "missing_field"},
                                                       {kWrongType, "wrong_type"},
                                                       {kNotFinite, "not_finite"},
                                                       {kOutOfRange, "out_of_range"},
                                                       {kTooManyHands, "too_many_hands"},
                                                       {kTooManyPointables, "too_many_pointables"},
                                                       {kIncompleteHand, "incomplete_hand"}};
  static_assert(core::names_every_value(kNames, kIncompleteHand));
  return core::name_of(kNames, reason);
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

namespace {

namespace json = core::json;
using detail::FrameRefusal;
using detail::member;
using json::Kind;
using json::Node;

[[noreturn]] void refuse(DropReason reason, const Node& at, std::string field, std::string what) {
  throw FrameRefusal{reason, at.pos, std::move(field), std::move(what)};
}

/// A finite number (a token beyond the double range, 1e400, is not).
double number(const Node& v, const std::string& field) {
  if (v.kind != Kind::kNumber) refuse(DropReason::kWrongType, v, field, "not a number");
  const double d = json::to_double(v, field);
  if (!std::isfinite(d)) refuse(DropReason::kNotFinite, v, field, "not finite");
  return d;
}

/// A number stored as it is, as a float: one beyond the float range (1e39) would be infinite.
float float_number(const Node& v, const std::string& field) {
  const double d = number(v, field);
  if (std::fabs(d) > double(std::numeric_limits<float>::max())) {
    refuse(DropReason::kNotFinite, v, field, "not finite as a float");
  }
  return float(d);
}

/// The keys of one object of a frame, named by the object's field path `where` with a trailing
/// dot ("hands[0].", "" for the frame itself).
struct Fields {
  const Node& obj;
  std::string where;
  const FrameLimits& limits;

  std::string field(const char* key) const { return where + key; }
  const Node* get(const char* key) const { return member(obj, key); }
  const Node& require(const char* key) const {
    const Node* v = member(obj, key);
    if (v == nullptr) refuse(DropReason::kMissingField, obj, field(key), "missing");
    return *v;
  }
  double number(const char* key) const { return leap::number(require(key), field(key)); }

  /// A whole number within ±2^53: exact in a double, and it fits an int64.
  std::int64_t integer(const Node& v, const char* key) const {
    const double d = leap::number(v, field(key));
    if (d != std::floor(d) || std::fabs(d) > 9007199254740992.0) {
      refuse(DropReason::kOutOfRange, v, field(key), "not an integer in range");
    }
    return std::int64_t(d);
  }
  std::int64_t integer(const char* key) const { return integer(require(key), key); }

  /// [x, y, z] in mm, each within limits.max_abs_mm.
  core::Vec3 vec3(const char* key) const {
    const Node& v = require(key);
    if (v.kind != Kind::kArray || v.items.size() != 3) {
      refuse(DropReason::kWrongType, v, field(key), "not an array of 3 numbers");
    }
    float c[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const Node& e = v.items[i];
      if (e.kind != Kind::kNumber) {
        refuse(DropReason::kWrongType, e, field(key), "not an array of 3 numbers");
      }
      const double d = leap::number(e, field(key));
      if (std::fabs(d) > double(limits.max_abs_mm)) {
        refuse(DropReason::kOutOfRange, e, field(key),
               "coordinate beyond " + std::to_string(int(limits.max_abs_mm)) + " mm");
      }
      c[i] = float(d);
    }
    return {c[0], c[1], c[2]};
  }

  /// A non-zero vector, kept as sent (exact round trips); measure() normalizes.
  core::Vec3 direction(const char* key) const {
    const core::Vec3 d = vec3(key);
    if (!(length(d) > 1e-3f)) {
      refuse(DropReason::kOutOfRange, require(key), field(key), "zero direction");
    }
    return d;
  }
};

InteractionBox interaction_box(const Node& v, const FrameLimits& limits) {
  if (v.kind != Kind::kObject) refuse(DropReason::kWrongType, v, "interactionBox", "not an object");
  const Fields in{v, "interactionBox.", limits};
  InteractionBox box;
  box.center = in.vec3("center");
  box.size = in.vec3("size");
  if (!(box.size.x > 1.0f && box.size.y > 1.0f && box.size.z > 1.0f)) {
    refuse(DropReason::kOutOfRange, in.require("size"), in.field("size"), "not > 1 mm");
  }
  return box;
}

/// hands[i]; `before` holds the hands before it (their ids must differ).
LeapHand read_hand(const Node& v, const std::string& path, const std::vector<LeapHand>& before,
                   const FrameLimits& limits) {
  if (v.kind != Kind::kObject) refuse(DropReason::kWrongType, v, path, "not an object");
  const Fields in{v, path + ".", limits};
  LeapHand hand;
  hand.id = in.integer("id");
  const Node& type = in.require("type");
  if (type.kind != Kind::kString || (type.str != "left" && type.str != "right")) {
    refuse(DropReason::kWrongType, type, in.field("type"), "not \"left\" or \"right\"");
  }
  hand.type = type.str == "left" ? HandType::kLeft : HandType::kRight;
  hand.palm = in.vec3("palmPosition");
  hand.direction = in.direction("direction");
  hand.normal = in.direction("palmNormal");
  if (const Node* s = in.get("pinchStrength")) {
    hand.pinch_strength = float_number(*s, in.field("pinchStrength"));
  }
  if (const Node* s = in.get("grabStrength")) {
    hand.grab_strength = float_number(*s, in.field("grabStrength"));
  }
  if (const Node* s = in.get("confidence")) {
    hand.confidence = float_number(*s, in.field("confidence"));
  }
  for (const LeapHand& other : before) {
    if (other.id == hand.id) {
      refuse(DropReason::kOutOfRange, in.require("id"), in.field("id"),
             "two hands with id " + std::to_string(hand.id));
    }
  }
  return hand;
}

/// The fingers of `f.hands` from the pointables: tools and fingers of hands the frame does not
/// list are skipped; every hand needs each of its five fingers once.
void read_fingers(const Node& pointables, const Node& hands, LeapFrame& f,
                  const FrameLimits& limits) {
  std::vector<std::array<bool, finger::kCount>> seen(f.hands.size());
  for (std::size_t p = 0; p < pointables.items.size(); ++p) {
    const Node& v = pointables.items[p];
    const std::string path = "pointables[" + std::to_string(p) + "]";
    if (v.kind != Kind::kObject) refuse(DropReason::kWrongType, v, path, "not an object");
    const Fields in{v, path + ".", limits};
    if (const Node* tool = in.get("tool"); tool && tool->kind == Kind::kBool && tool->boolean) {
      continue;  // a pencil held in the hand: not a finger
    }
    const std::int64_t hand_id = in.integer("handId");
    const std::int64_t type = in.integer("type");
    if (type < 0 || type >= finger::kCount) {
      refuse(DropReason::kOutOfRange, in.require("type"), in.field("type"),
             "not a finger type 0..4");
    }
    std::size_t h = 0;
    while (h < f.hands.size() && f.hands[h].id != hand_id) ++h;
    if (h == f.hands.size()) continue;  // a finger of a hand the frame does not list
    if (seen[h][std::size_t(type)]) {
      refuse(DropReason::kIncompleteHand, in.require("type"), in.field("type"),
             "finger " + std::to_string(type) + " of hand " + std::to_string(hand_id) + " twice");
    }
    seen[h][std::size_t(type)] = true;
    LeapFinger& fg = f.hands[h].fingers[std::size_t(type)];
    fg.mcp = in.vec3("mcpPosition");
    fg.pip = in.vec3("pipPosition");
    fg.dip = in.vec3("dipPosition");
    fg.tip = in.vec3("tipPosition");
    if (const Node* ext = in.get("extended")) {
      if (ext->kind != Kind::kBool) {
        refuse(DropReason::kWrongType, *ext, in.field("extended"), "not a boolean");
      }
      fg.extended = ext->boolean;
    }
  }
  for (std::size_t h = 0; h < f.hands.size(); ++h) {
    for (int k = 0; k < finger::kCount; ++k) {
      if (!seen[h][std::size_t(k)]) {
        refuse(DropReason::kIncompleteHand, hands.items[h], "hands[" + std::to_string(h) + "]",
               "finger " + std::to_string(k) + " missing from pointables");
      }
    }
  }
}

}  // namespace

const Node* detail::member(const Node& obj, std::string_view key) {
  for (auto m = obj.members.rbegin(); m != obj.members.rend(); ++m) {
    if (m->key == key) return &m->value;
  }
  return nullptr;
}

LeapFrame detail::read_frame(const Node& v, const FrameLimits& limits) {
  if (v.kind != Kind::kObject) refuse(DropReason::kNotAFrame, v, "", "not a frame object");
  const Fields in{v, "", limits};
  // A v6 frame always carries "hands" and "pointables"; anything else is another message.
  const Node* hands = in.get("hands");
  const Node* pointables = in.get("pointables");
  if (!hands && !pointables) {
    refuse(DropReason::kNotAFrame, v, "", "not a frame object (no \"hands\" / \"pointables\")");
  }
  if (!hands || !pointables) {
    refuse(DropReason::kMissingField, v, hands ? "pointables" : "hands", "missing");
  }
  if (hands->kind != Kind::kArray) refuse(DropReason::kWrongType, *hands, "hands", "not an array");
  if (pointables->kind != Kind::kArray) {
    refuse(DropReason::kWrongType, *pointables, "pointables", "not an array");
  }
  if (hands->items.size() > std::size_t(limits.max_hands)) {
    refuse(DropReason::kTooManyHands, *hands, "hands",
           std::to_string(hands->items.size()) + " hands (at most " +
               std::to_string(limits.max_hands) + ")");
  }
  if (pointables->items.size() > std::size_t(limits.max_pointables)) {
    refuse(DropReason::kTooManyPointables, *pointables, "pointables",
           std::to_string(pointables->items.size()) + " (at most " +
               std::to_string(limits.max_pointables) + ")");
  }
  LeapFrame f;
  if (const Node* id = in.get("id")) f.id = in.integer(*id, "id");
  const double ts = in.number("timestamp");
  if (ts < 0.0 || ts > 9.0e18) {
    refuse(DropReason::kOutOfRange, in.require("timestamp"), "timestamp",
           "negative or beyond int64 µs");
  }
  f.timestamp_us = std::int64_t(ts);
  if (const Node* box = in.get("interactionBox")) f.box = interaction_box(*box, limits);
  f.hands.reserve(hands->items.size());
  for (std::size_t h = 0; h < hands->items.size(); ++h) {
    f.hands.push_back(
        read_hand(hands->items[h], "hands[" + std::to_string(h) + "]", f.hands, limits));
  }
  read_fingers(*pointables, *hands, f, limits);
  return f;
}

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
                          {"grabStrength", double(h.grab_strength)},
                          {"confidence", double(h.confidence)}});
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

ParseResult parse_frame(std::string_view text, const FrameLimits& limits) {
  ParseResult r;
  if (text.size() > limits.max_message_bytes) {
    r.error = {DropReason::kTooLarge, "message of " + std::to_string(text.size()) +
                                          " bytes (at most " +
                                          std::to_string(limits.max_message_bytes) + ")"};
    return r;
  }
  try {
    // A text of N bytes holds fewer than N values: the byte bound bounds the tree too.
    const json::Node root = json::parse_document(
        text, json::Limits{limits.max_message_bytes, limits.max_depth, limits.max_message_bytes});
    r.frame = detail::read_frame(root, limits);
  } catch (const json::Failure& f) {
    // The parser reports the nesting bound as a syntax error; it is counted apart.
    std::string_view what = f.text;
    if (what.starts_with("syntax error: ")) what.remove_prefix(14);
    if (what.starts_with("nesting deeper than ")) {
      r.error = {DropReason::kTooDeep,
                 "nested deeper than " + std::to_string(limits.max_depth) + " levels"};
    } else {
      r.error = {DropReason::kMalformedJson, "not valid JSON at " + std::to_string(f.pos.line) +
                                                 ":" + std::to_string(f.pos.col) + ": " +
                                                 std::string(what)};
    }
  } catch (const detail::FrameRefusal& e) {
    r.error = {e.reason, e.message()};
  }
  return r;
}

}  // namespace flowsculpt::input::leap
