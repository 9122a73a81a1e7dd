// Command streams (io/command_stream, with the checks of session/commands): bit-exact round
// trips of every kind, atomic saves, comments, and one-line errors that name the right file,
// line, column and field — also for a damaged stream and the fuzz corpus.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/command_stream.hpp"
#include "session/commands.hpp"

#include "support/commands.hpp"
#include "support/files.hpp"
#include "support/text.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt::core;
using namespace flowsculpt::io;
using namespace flowsculpt::session;

namespace {

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }
std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Equality of every field, floats compared by their bits (so -0 differs from 0).
::testing::AssertionResult same_bits(const Command& a, const Command& b) {
  std::ostringstream why;
  if (bits(a.t) != bits(b.t)) {
    why << "t " << a.t << " vs " << b.t;
  } else if (a.kind != b.kind) {
    why << "kind " << int(a.kind) << " vs " << int(b.kind);
  } else if (a.target != b.target) {
    why << "target " << int(a.target) << " vs " << int(b.target);
  } else if (a.on != b.on) {
    why << "on";
  } else if (bits(a.value) != bits(b.value)) {
    why << "value " << a.value << " vs " << b.value;
  } else if (bits(a.point.x) != bits(b.point.x) || bits(a.point.y) != bits(b.point.y)) {
    why << "point";
  } else if (a.points.size() != b.points.size()) {
    why << "points.size " << a.points.size() << " vs " << b.points.size();
  } else if (a.name != b.name) {
    why << "name " << a.name << " vs " << b.name;
  } else if (bits(a.position.x) != bits(b.position.x) || bits(a.position.y) != bits(b.position.y) ||
             bits(a.position.z) != bits(b.position.z)) {
    why << "position";
  } else if (bits(a.direction.x) != bits(b.direction.x) ||
             bits(a.direction.y) != bits(b.direction.y) ||
             bits(a.direction.z) != bits(b.direction.z)) {
    why << "direction";
  } else if (bits(a.joystick.x) != bits(b.joystick.x) || bits(a.joystick.y) != bits(b.joystick.y)) {
    why << "joystick " << a.joystick.x << ", " << a.joystick.y << " vs " << b.joystick.x << ", "
        << b.joystick.y;
  } else if (bits(a.pressure) != bits(b.pressure)) {
    why << "pressure " << a.pressure << " vs " << b.pressure;
  } else if (bits(a.width) != bits(b.width)) {
    why << "width " << a.width << " vs " << b.width;
  } else if (a.rgba != b.rgba) {
    why << "rgba " << a.rgba << " vs " << b.rgba;
  } else {
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      if (bits(a.points[i].x) != bits(b.points[i].x) ||
          bits(a.points[i].y) != bits(b.points[i].y)) {
        return ::testing::AssertionFailure() << "points[" << i << "]";
      }
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << why.str();
}

// The support's command(t, kind), under the short name the tables below use.
const auto make = flowsculpt::test::command;

// `c` placed in the volume: at `pos`, pointing along `dir`.
Command posed(Command c, Vec3 pos, Vec3 dir = {}) {
  c.position = pos;
  c.direction = dir;
  return c;
}

// One command of every kind, with values that are awkward to write (no short decimal form,
// denormals, -0, the range limits).
std::vector<Command> every_kind() {
  using flowsculpt::test::on_off;
  using flowsculpt::test::set_param;
  using flowsculpt::test::stroke;
  using flowsculpt::test::valued;
  using K = CommandKind;
  using T = CommandTarget;
  constexpr float kTiny = std::numeric_limits<float>::denorm_min();
  const auto select = [](double t, T target) { return stroke(t, K::kSelect, {}, target); };
  const auto touch = [](double t, std::vector<Vec2> outline) {
    Command c = on_off(t, K::kTouch, true);
    c.points = std::move(outline);
    return c;
  };
  const auto preset = [](double t, const std::string& name) {
    Command c = make(t, K::kPreset);
    c.name = name;
    return c;
  };
  // A brush command with the pen's joystick and pressure.
  const auto pen = [&](double t, K kind, Vec3 pos, Vec3 dir, Vec2 joy, float pressure) {
    Command c = posed(make(t, kind), pos, dir);
    c.joystick = joy;
    c.pressure = pressure;
    return c;
  };
  const auto modulate = [](double t, const std::string& name, float value, std::uint32_t rgba) {
    Command c = valued(t, K::kModulate, value);
    c.name = name;
    c.rgba = rgba;
    return c;
  };
  const auto music = [](Command c, std::array<float, 4> audio) {
    c.audio = audio;
    return c;
  };
  const auto recolor = [](double t, Vec3 at, float strength) {
    Command c = posed(on_off(t, K::kRecolor, true), at);
    c.value = strength;
    return c;
  };
  const auto adjust = [](double t, Vec3 hsb) {
    Command c = make(t, K::kAdjustColor);
    c.hsb = hsb;
    return c;
  };
  const auto emit = [](double t, Vec2 at, Vec3 dir, float speed, float width, Rgba8 rgba) {
    Command c = on_off(t, K::kEmit, true);
    c.point = at;
    c.direction = dir;
    c.value = speed;
    c.width = width;
    c.rgba = rgba.packed();
    return c;
  };
  return {
      make(0.0, K::kReset),
      stroke(0.1, K::kStrokeBegin, {1.0f / 3.0f, -0.0f}, T::kControl),
      stroke(0.1 + 0.2, K::kStrokeExtend, {1e4f, -1e4f}),
      stroke(1.0 / 3.0, K::kStrokeExtend, {kTiny, 2.7182817f}),
      make(1.0 / 3.0, K::kStrokeEnd),
      stroke(0.5, K::kStrokeBegin, {0.123456789f, 9999.999f}, T::kLasso),
      select(0.5, T::kFluid),
      select(0.5, T::kControl),
      on_off(0.75, K::kAttract, true),
      valued(0.75, K::kFlow, 100.0f),
      valued(0.8, K::kFlow, 1.17549435e-38f),  // the smallest normal float
      on_off(1.0, K::kScale, true),
      make(1.0, K::kScale),
      valued(1.25, K::kViscosityBegin, 1e-6f),
      valued(1.25, K::kViscosity, 0.99999994f),  // the float just below 1
      touch(1.5, {{0.1f, 0.2f}, {0.30000001f, 0.2f}, {0.2f, 0.7f}, {-0.0f, 1e-30f}}),
      make(1.5, K::kTouch),
      make(2.0, K::kAttract),
      set_param(2.0, "gravity_y", -9.80665f),
      // The 3D sketch (seed 001).
      preset(2.0, "ink"),
      pen(2.0, K::kBrushBegin, {1.0f / 3.0f, -0.0f, 1e4f}, {0.0f, 0.0f, -1.0f}, {-1.0f, 1.0f},
          1.0f),
      // Joystick and pressure at their default; then -0.0, which differs from it; then only
      // the pen.
      posed(make(2.0 + 1.0 / 60.0, K::kBrushExtend), {kTiny, -1e4f, 2.7182817f},
            {1e-30f, -0.0f, 0.0f}),
      pen(2.0 + 2.0 / 60.0, K::kBrushExtend, {0.1f, 0.2f, 0.3f}, {-1e4f, kTiny, 0.5f},
          {-0.0f, 0.99999994f}, -0.0f),
      pen(2.0 + 3.0 / 60.0, K::kBrushExtend, {0.1f, 0.25f, 0.3f}, {0.0f, 1.0f, 0.0f}, {}, kTiny),
      make(2.1, K::kBrushEnd),
      posed(on_off(2.1, K::kHand, true), {0.30000001f, -9999.999f, 1e-30f}),
      make(2.2, K::kHand),
      posed(valued(2.2, K::kBlow, 100.0f), {0.0f, 1.5f, 2.0f}, {0.0f, -0.70710677f, -0.70710677f}),
      posed(make(2.3, K::kBlow), {0.0f, 1.5f, 2.0f}, {0.0f, 0.0f, 7.0f}),  // stops
      posed(on_off(2.3, K::kErase, true), {-0.0f, 0.0f, 1.17549435e-38f}),
      make(2.4, K::kErase),
      on_off(2.4, K::kFreeze, true),
      make(2.5, K::kFreeze),
      on_off(2.5, K::kPause, true),
      make(2.6, K::kPause),
      preset(2.6, "_" + std::string(62, '-') + "9"),  // 64 characters
      // The 2D emitter: on with and without a colour, off.
      emit(2.7, {0.175f, -9999.999f}, {1.0f, -0.2f, 0.0f}, 1.5f, 1000.0f, {231, 111, 81, 128}),
      emit(2.8, {-0.0f, 1e4f}, {kTiny, 0.0f, 0.0f}, 100.0f, kTiny, {0, 0, 0, 0}),
      make(2.9, K::kEmit),
      // The modulation matrix and the colour tools; the music sources on brush and blow.
      modulate(2.9, "velocity_to_size", -0.25f, 0),
      modulate(2.9, "mic_low_to_color", 0.99999994f, 0xff0000ffu),
      recolor(2.95, {0.1f, 1.0f, -0.0f}, 1.0f),
      make(2.95, K::kRecolor),
      adjust(2.95, {-180.0f, kTiny, 1.0f}),
      music(pen(2.96, K::kBrushBegin, {0, 1, 0}, {0, 0, -1}, {}, 0.0f), {1.0f, -0.0f, kTiny, 0.5f}),
      music(posed(valued(2.97, K::kBlow, 1.0f), {0, 1, 1}, {0, 0, -1}), {0.25f, 0.0f, 0.0f, 0.0f}),
      set_param(3600.0, "_a0", std::numeric_limits<float>::max()),
      set_param(1e300, std::string(64, 'z'), -kTiny),
  };
}

// Random bit patterns for the round-trip tests: each finite value is as likely as its bits.
struct RandomBits {
  std::mt19937_64 rng;
  // A finite float with |f| <= limit.
  float real(float limit) {
    for (;;) {
      const float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
      if (std::isfinite(f) && std::fabs(f) <= limit) {
        return f;
      }
    }
  }
  Vec3 vec3(float limit) { return {real(limit), real(limit), real(limit)}; }
  // A vec3 that is not all zero.
  Vec3 direction(float limit) {
    Vec3 d;
    do {
      d = vec3(limit);
    } while (d == Vec3{});
    return d;
  }
  // A finite time >= 0 (the sign bit clear).
  double time() {
    double t;
    do {
      t = std::bit_cast<double>(rng() >> 1);
    } while (!std::isfinite(t));
    return t;
  }
};

// Parses a stream that must fail; returns the message after checking it is one line.
std::string error_of(const std::string& text, const std::string& name = "demo.jsonl") {
  const std::string m =
      flowsculpt::test::one_line_error(parse_command_stream(text, name), text, name);
  EXPECT_EQ(m.find('\r'), std::string::npos) << m;
  return m;
}

}  // namespace

TEST(CommandStream, RoundTripOfEveryKindIsBitExact) {
  std::set<CommandKind> kinds;
  for (const Command& c : every_kind()) {
    kinds.insert(c.kind);
    ASSERT_TRUE(validate_command(c).ok()) << validate_command(c).error().message;
    const std::string line = to_json_line(c);
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    auto r = parse_command(line);
    ASSERT_TRUE(r.ok()) << r.error().message << "\n" << line;
    EXPECT_TRUE(same_bits(r.value(), c)) << line;
    EXPECT_EQ(to_json_line(r.value()), line);  // writing is a fixed point
  }
  EXPECT_EQ(kinds.size(), 25u);  // every CommandKind
}

TEST(CommandStream, RoundTripOfRandomBitsIsExact) {
  RandomBits bits{std::mt19937_64(2024)};
  std::uniform_real_distribution<float> coord(-1e4f, 1e4f);
  for (int i = 0; i < 20000; ++i) {
    Command c = make(0.0, i % 2 == 0 ? CommandKind::kSetParam : CommandKind::kStrokeExtend);
    c.t = bits.time();
    if (c.kind == CommandKind::kSetParam) {
      c.name = std::string(1, 'p');  // not = "p": g++ 12 warns wrongly (-Wrestrict)
      c.value = bits.real(std::numeric_limits<float>::max());
    } else {
      c.point = {i % 4 == 1 ? bits.real(1e4f) : coord(bits.rng), coord(bits.rng)};
    }
    const std::string line = to_json_line(c);
    auto r = parse_command(line);
    ASSERT_TRUE(r.ok()) << r.error().message << "\n" << line;
    ASSERT_TRUE(same_bits(r.value(), c)) << line;
  }
}

TEST(CommandStream, RoundTripOfRandom3DBitsIsExact) {
  RandomBits bits{std::mt19937_64(2025)};
  const CommandKind kinds[] = {CommandKind::kBrushBegin, CommandKind::kBrushExtend,
                               CommandKind::kBlow, CommandKind::kHand, CommandKind::kErase};
  std::uniform_real_distribution<float> coord(-1e4f, 1e4f);
  for (int i = 0; i < 20000; ++i) {
    Command c = make(0.0, kinds[i % 5]);
    c.t = bits.time();
    c.position =
        i % 3 == 0 ? bits.vec3(1e4f) : Vec3{coord(bits.rng), coord(bits.rng), coord(bits.rng)};
    switch (c.kind) {
      case CommandKind::kBrushBegin:
      case CommandKind::kBrushExtend:
        c.direction = bits.direction(1e4f);
        // Now and then the defaults (left out by the writer) or one of them.
        if (i % 7 != 0) {
          c.joystick = {bits.real(1.0f), i % 11 == 0 ? 0.0f : bits.real(1.0f)};
        }
        if (i % 13 != 0) {
          // Negative pressures are invalid, -0.0 is not (and is written: it is not the default).
          c.pressure = i % 17 == 0 ? -0.0f : std::fabs(bits.real(1.0f));
        }
        break;
      case CommandKind::kBlow:
        c.value = std::fabs(bits.real(100.0f));
        c.direction = bits.direction(1e4f);
        break;
      default:
        c.on = true;
        break;
    }
    ASSERT_TRUE(validate_command(c).ok()) << validate_command(c).error().message;
    const std::string line = to_json_line(c);
    auto r = parse_command(line);
    ASSERT_TRUE(r.ok()) << r.error().message << "\n" << line;
    ASSERT_TRUE(same_bits(r.value(), c)) << line;
    ASSERT_EQ(to_json_line(r.value()), line);
  }
}

// The one positive float whose shortest decimal (7.038531e-26) does not survive the reader's
// double step: read as a double it lands next to a midpoint and rounds to the neighbouring
// float. Found by checking all 2^31 positive floats; the writer must use 9 digits for it.
TEST(CommandStream, FloatWhoseShortestFormFailsViaDouble) {
  for (const std::uint32_t b : {0x15ae43fdu, 0x95ae43fdu}) {
    const float v = std::bit_cast<float>(b);
    Command c = make(0, CommandKind::kSetParam);
    c.name = "tiny";
    c.value = v;
    const std::string line = to_json_line(c);
    EXPECT_EQ(line.find("7.038531e-26,"), std::string::npos) << line;
    auto r = parse_command(line);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(bits(r.value().value), b) << line;
    Command p = make(0, CommandKind::kStrokeExtend);
    p.point = {v, v};
    auto q = parse_command(to_json_line(p));
    ASSERT_TRUE(q.ok()) << q.error().message;
    EXPECT_TRUE(same_bits(q.value(), p)) << to_json_line(p);
  }
  // The reason: the shortest form, read as a double and then rounded, gives another float.
  EXPECT_NE(bits(static_cast<float>(7.038531e-26)), 0x15ae43fdu);
}

TEST(CommandStream, WritesOnlyTheFieldsOfTheKind) {
  Command c = make(0.25, CommandKind::kStrokeBegin);
  c.target = CommandTarget::kControl;
  c.point = {0.1f, 0.2f};
  c.value = 5.0f;  // not a field of stroke_begin: not written
  EXPECT_EQ(to_json_line(c),
            R"({"t": 0.25, "cmd": "stroke_begin", "target": "control", "x": 0.1, "y": 0.2})");

  Command end = make(1, CommandKind::kStrokeEnd);
  end.point = {3, 4};
  end.on = true;
  end.name = "x";
  EXPECT_EQ(to_json_line(end), R"({"t": 1, "cmd": "stroke_end"})");

  Command off = make(2, CommandKind::kTouch);
  off.points = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_EQ(to_json_line(off), R"({"t": 2, "cmd": "touch", "on": false})");
  off.on = true;
  EXPECT_EQ(to_json_line(off),
            R"({"t": 2, "cmd": "touch", "on": true, "outline": [[0, 0], [1, 0], [0, 1]]})");

  Command set = make(0, CommandKind::kSetParam);
  set.name = "gravity_y";
  set.value = -9.81f;
  EXPECT_EQ(to_json_line(set), R"({"t": 0, "cmd": "set", "name": "gravity_y", "value": -9.81})");

  Command neg = make(-0.0, CommandKind::kStrokeExtend);
  neg.point = {-0.0f, 1e-7f};
  EXPECT_EQ(to_json_line(neg), R"({"t": -0.0, "cmd": "stroke_extend", "x": -0.0, "y": 1e-07})");

  // A read gives back exactly the normalized command.
  for (const Command& x : {c, end, off, set, neg}) {
    auto r = parse_command(to_json_line(x));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(same_bits(r.value(), normalized(x))) << to_json_line(x);
  }
  const Command n = normalized(c);
  EXPECT_EQ(n.value, 0.0f);
  EXPECT_EQ(n.point, (Vec2{0.1f, 0.2f}));
  EXPECT_EQ(normalized(end), make(1, CommandKind::kStrokeEnd));
  Command touch_off = off;
  touch_off.on = false;
  EXPECT_TRUE(normalized(touch_off).points.empty());
}

TEST(CommandStream, Writes3DKindsWithTheirFieldsOnly) {
  Command b = posed(make(2, CommandKind::kBrushBegin), {0.1f, 0.2f, 0.3f}, {0, 0, -1});
  b.value = 5;  // not fields of brush_begin: not written
  b.on = true;
  b.point = {1, 2};
  b.name = "x";
  EXPECT_EQ(to_json_line(b),
            R"({"t": 2, "cmd": "brush_begin", "pos": [0.1, 0.2, 0.3], "dir": [0, 0, -1]})");
  b.joystick = {0.5f, -1};
  b.pressure = 0.75f;
  EXPECT_EQ(to_json_line(b), R"({"t": 2, "cmd": "brush_begin", "pos": [0.1, 0.2, 0.3], )"
                             R"("dir": [0, 0, -1], "joy": [0.5, -1], "pressure": 0.75})");
  // Each optional field is written on its own, when it is not the default (in bits).
  Command e = posed(make(2.5, CommandKind::kBrushExtend), {1, 2, 3}, {1, 0, 0});
  e.joystick = {0, 0.25f};
  EXPECT_EQ(to_json_line(e), R"({"t": 2.5, "cmd": "brush_extend", "pos": [1, 2, 3], )"
                             R"("dir": [1, 0, 0], "joy": [0, 0.25]})");
  e.joystick = {};
  e.pressure = 0.5f;
  EXPECT_EQ(to_json_line(e), R"({"t": 2.5, "cmd": "brush_extend", "pos": [1, 2, 3], )"
                             R"("dir": [1, 0, 0], "pressure": 0.5})");
  e.pressure = -0.0f;
  e.joystick = {-0.0f, 0};
  EXPECT_EQ(to_json_line(e), R"({"t": 2.5, "cmd": "brush_extend", "pos": [1, 2, 3], )"
                             R"("dir": [1, 0, 0], "joy": [-0.0, 0], "pressure": -0.0})");

  Command end = posed(make(3, CommandKind::kBrushEnd), {1, 2, 3}, {1, 0, 0});
  end.joystick = {1, 1};
  end.pressure = 1;
  end.on = true;
  EXPECT_EQ(to_json_line(end), R"({"t": 3, "cmd": "brush_end"})");

  // The direction is not a field of hand.
  Command hand = posed(make(4, CommandKind::kHand), {-0.5f, 1, 1e-7f}, {1, 0, 0});
  hand.on = true;
  EXPECT_EQ(to_json_line(hand), R"({"t": 4, "cmd": "hand", "on": true, "pos": [-0.5, 1, 1e-07]})");
  Command hand_off = hand;
  hand_off.on = false;
  EXPECT_EQ(to_json_line(hand_off), R"({"t": 4, "cmd": "hand", "on": false})");
  Command erase = hand;
  erase.kind = CommandKind::kErase;
  EXPECT_EQ(to_json_line(erase),
            R"({"t": 4, "cmd": "erase", "on": true, "pos": [-0.5, 1, 1e-07]})");
  Command erase_off = erase;
  erase_off.on = false;
  EXPECT_EQ(to_json_line(erase_off), R"({"t": 4, "cmd": "erase", "on": false})");

  Command blow = posed(make(5, CommandKind::kBlow), {0, 1, 2}, {0, 0, 1});
  blow.value = 50;
  blow.joystick = {1, 1};  // the modulation sources now (a modulated blow strength follows them)
  blow.pressure = 1;
  blow.width = 2;  // not a field of blow
  EXPECT_EQ(to_json_line(blow), R"({"t": 5, "cmd": "blow", "value": 50, "pos": [0, 1, 2], "dir": [0, 0, 1], )"
                                R"("joy": [1, 1], "pressure": 1})");

  Command freeze = make(6, CommandKind::kFreeze);
  freeze.on = true;
  freeze.position = {1, 1, 1};
  EXPECT_EQ(to_json_line(freeze), R"({"t": 6, "cmd": "freeze", "on": true})");
  Command pause = make(6, CommandKind::kPause);
  EXPECT_EQ(to_json_line(pause), R"({"t": 6, "cmd": "pause", "on": false})");
  Command preset = make(7, CommandKind::kPreset);
  preset.name = "my-ink_2";
  preset.value = 3;
  EXPECT_EQ(to_json_line(preset), R"({"t": 7, "cmd": "preset", "name": "my-ink_2"})");

  // 2D kinds carry no 3D fields.
  Command stroke = make(8, CommandKind::kStrokeExtend);
  stroke.position = {1, 2, 3};
  stroke.pressure = 1;
  EXPECT_EQ(to_json_line(stroke), R"({"t": 8, "cmd": "stroke_extend", "x": 0, "y": 0})");
  EXPECT_EQ(normalized(stroke), make(8, CommandKind::kStrokeExtend));

  // A read gives back exactly the normalized command.
  for (const Command& x :
       {b, e, end, hand, hand_off, erase, erase_off, blow, freeze, pause, preset, stroke}) {
    ASSERT_TRUE(validate_command(x).ok()) << validate_command(x).error().message;
    auto r = parse_command(to_json_line(x));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(same_bits(r.value(), normalized(x))) << to_json_line(x);
  }
  EXPECT_EQ(normalized(end), make(3, CommandKind::kBrushEnd));
  EXPECT_EQ(normalized(hand_off).position, Vec3{});
  EXPECT_EQ(normalized(hand).position, (Vec3{-0.5f, 1, 1e-7f}));
  EXPECT_EQ(normalized(hand).direction, Vec3{});
  EXPECT_EQ(normalized(erase_off), make(4, CommandKind::kErase));
  const Command nb = normalized(blow);
  EXPECT_EQ(nb.joystick, (Vec2{1, 1}));
  EXPECT_EQ(nb.pressure, 1.0f);
  EXPECT_EQ(nb.width, 0.0f);
  EXPECT_EQ(nb.direction, (Vec3{0, 0, 1}));
  const Command nbr = normalized(b);
  EXPECT_EQ(nbr.value, 0.0f);
  EXPECT_FALSE(nbr.on);
  EXPECT_EQ(nbr.point, Vec2{});
  EXPECT_EQ(nbr.name, "");
  EXPECT_EQ(nbr.joystick, (Vec2{0.5f, -1}));
  EXPECT_EQ(normalized(freeze).position, Vec3{});
  EXPECT_EQ(normalized(preset).value, 0.0f);
}

TEST(CommandStream, OptionalBrushFieldsDefaultToZero) {
  const std::string bare = R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [1, 0, 0]})";
  auto a = parse_command(bare);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a.value().joystick, Vec2{});
  EXPECT_EQ(bits(a.value().pressure), 0u);
  // Given explicitly at their default they read the same, and are not written back.
  auto b = parse_command(
      R"({"pressure": 0, "joy": [0, 0], "t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [1, 0, 0]})");
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_TRUE(same_bits(b.value(), a.value()));
  EXPECT_EQ(to_json_line(b.value()), bare);
  // -0.0 is not the default: kept, and written.
  auto c = parse_command(
      R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [1, 0, 0], "joy": [0, -0.0]})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(std::signbit(c.value().joystick.y));
  EXPECT_EQ(
      to_json_line(c.value()),
      R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [1, 0, 0], "joy": [0, -0.0]})");
  // The range limits are inclusive.
  auto d = parse_command(R"({"t": 0, "cmd": "brush_begin", "pos": [-10000, 10000, 0], )"
                         R"("dir": [1e-30, 0, 0], "joy": [-1, 1], "pressure": 1})");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d.value().joystick, (Vec2{-1, 1}));
  EXPECT_EQ(d.value().pressure, 1.0f);
  EXPECT_EQ(d.value().position, (Vec3{-1e4f, 1e4f, 0}));
  EXPECT_EQ(d.value().direction, (Vec3{1e-30f, 0, 0}));
}

TEST(CommandStream, ValidateNamesTheField) {
  Command v = make(1, CommandKind::kViscosity);
  v.value = 1.5f;
  EXPECT_EQ(validate_command(v).error().message,
            "value: 1.5 is out of range 0..1 for \"viscosity\"");
  Command f = make(1, CommandKind::kFlow);
  f.value = 100.3f;  // shown as the float it is, not as 100.30000305175781
  EXPECT_EQ(validate_command(f).error().message,
            "value: 100.3 is out of range 0..100 for \"flow\"");
  Command s = make(1, CommandKind::kStrokeExtend);
  s.point = {std::nanf(""), 0};
  EXPECT_EQ(validate_command(s).error().message, "x: nan is not a finite number");
  Command b = make(1, CommandKind::kStrokeBegin);  // target left at kNone
  EXPECT_EQ(validate_command(b).error().message,
            "target: \"none\" is not allowed for \"stroke_begin\" (expected \"control\" or "
            "\"lasso\")");
  Command t = make(-1, CommandKind::kReset);
  EXPECT_EQ(validate_command(t).error().message,
            "t: -1 is negative (expected simulated time in seconds >= 0)");
  Command k = make(1, static_cast<CommandKind>(200));
  EXPECT_EQ(validate_command(k).error().message.rfind("cmd: unknown kind 200", 0), 0u);
  Command touch = make(1, CommandKind::kTouch);
  touch.on = true;
  touch.points = {{0, 0}, {1, 1}};
  EXPECT_EQ(validate_command(touch).error().message,
            "outline: 2 vertices are too few (expected 3..4096 when \"on\" is true)");
  touch.points.push_back({0, std::numeric_limits<float>::infinity()});
  EXPECT_EQ(validate_command(touch).error().message, "outline[2][1]: inf is not a finite number");
  Command name = make(1, CommandKind::kSetParam);
  name.name = "9lives";
  EXPECT_EQ(validate_command(name).error().message.rfind(
                "name: \"9lives\" is not a valid parameter name", 0),
            0u);
  name.name = "a-b";  // '-' is for preset names only
  EXPECT_FALSE(validate_command(name).ok());

  // The 3D kinds.
  Command brush = make(1, CommandKind::kBrushBegin);  // direction left at {0, 0, 0}
  EXPECT_EQ(validate_command(brush).error().message,
            "dir: [0, 0, 0] is the zero vector (expected a direction [x, y, z], not all zero)");
  brush.direction = {0, -0.0f, 0};
  EXPECT_EQ(validate_command(brush).error().message,
            "dir: [0, -0, 0] is the zero vector (expected a direction [x, y, z], not all zero)");
  brush.direction = {0, std::numeric_limits<float>::denorm_min(), 0};
  EXPECT_TRUE(validate_command(brush).ok());
  brush.position.z = std::nanf("");
  EXPECT_EQ(validate_command(brush).error().message, "pos[2]: nan is not a finite number");
  brush.position.z = -2e4f;
  EXPECT_EQ(validate_command(brush).error().message,
            "pos[2]: -20000 is out of range -10000..10000 for \"brush_begin\"");
  brush.position = {};
  brush.direction = {1e5f, 0, 0};
  EXPECT_EQ(validate_command(brush).error().message,
            "dir[0]: 100000 is out of range -10000..10000 for \"brush_begin\"");
  brush.direction = {1, 0, 0};
  brush.kind = CommandKind::kBrushExtend;
  brush.joystick = {-1.5f, 0};
  EXPECT_EQ(validate_command(brush).error().message,
            "joy[0]: -1.5 is out of range -1..1 for \"brush_extend\"");
  brush.joystick = {0, std::numeric_limits<float>::infinity()};
  EXPECT_EQ(validate_command(brush).error().message, "joy[1]: inf is not a finite number");
  brush.joystick = {};
  brush.pressure = 2;
  EXPECT_EQ(validate_command(brush).error().message,
            "pressure: 2 is out of range 0..1 for \"brush_extend\"");
  brush.pressure = -0.0f;
  EXPECT_TRUE(validate_command(brush).ok());

  Command hand = make(1, CommandKind::kHand);
  hand.position = {std::nanf(""), 0, 0};  // off: the position is not used, and not checked
  EXPECT_TRUE(validate_command(hand).ok());
  hand.on = true;
  EXPECT_EQ(validate_command(hand).error().message, "pos[0]: nan is not a finite number");
  Command erase = make(1, CommandKind::kErase);
  erase.on = true;
  erase.position = {0, 1e6f, 0};
  EXPECT_EQ(validate_command(erase).error().message,
            "pos[1]: 1000000 is out of range -10000..10000 for \"erase\"");

  Command blow = make(1, CommandKind::kBlow);
  blow.value = -1;
  EXPECT_EQ(validate_command(blow).error().message,
            "value: -1 is out of range 0..100 for \"blow\"");
  blow.value = 0;  // 0 stops, but the cone still needs an axis
  EXPECT_EQ(validate_command(blow).error().message,
            "dir: [0, 0, 0] is the zero vector (expected a direction [x, y, z], not all zero)");
  blow.direction = {0, 0, 1};
  EXPECT_TRUE(validate_command(blow).ok());

  Command preset = make(1, CommandKind::kPreset);
  EXPECT_EQ(validate_command(preset).error().message,
            "name: \"\" is not a valid preset name (expected a preset name matching "
            "[a-z_][a-z0-9_-]*, at most 64 characters: presets/<name>.json)");
  for (const std::string bad : {"../ink", "a/b", "ink.json", "-ink", "Ink", "9ink", "in k"}) {
    preset.name = bad;
    EXPECT_EQ(validate_command(preset).error().message.rfind(
                  "name: " + std::string("\"") + bad + "\" is not a valid preset name", 0),
              0u)
        << bad;
  }
  preset.name = std::string(65, 'a');
  EXPECT_FALSE(validate_command(preset).ok());
  for (const std::string& good :
       std::vector<std::string>{"ink", "_", "a-", "my-ink_2", std::string(64, 'z')}) {
    preset.name = good;
    EXPECT_TRUE(validate_command(preset).ok()) << good;
  }
}

TEST(CommandStream, SaveAndLoadAFile) {
  const fs::path dir = flowsculpt::test::fresh_temp_dir("command_stream_save");
  const std::string path = (dir / "session.jsonl").string();
  { std::ofstream(path) << "old contents"; }
  const std::vector<Command> commands = every_kind();
  ASSERT_TRUE(save_command_stream(path, commands).ok());
  auto r = load_command_stream(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r.value().size(), commands.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    EXPECT_TRUE(same_bits(r.value()[i], commands[i])) << i;
  }
  // One line per command, and only the file is left in the folder: no temporary file.
  const std::string text = flowsculpt::test::read_text(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), std::ptrdiff_t(commands.size()));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"session.jsonl"});

  // An invalid command: an error naming it, and the file is left as it was.
  std::vector<Command> bad = commands;
  bad[2].point.x = 2e4f;
  const auto st = save_command_stream(path, bad);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message,
            path + ": command 3: x: 20000 is out of range -10000..10000 for \"stroke_extend\"");
  std::vector<Command> backwards = {make(2, CommandKind::kReset), make(1, CommandKind::kReset)};
  EXPECT_EQ(save_command_stream(path, backwards).error().message,
            path + ": command 2: t: 1 is earlier than 2 on command 1 (t must not decrease)");
  EXPECT_EQ(flowsculpt::test::read_text(path), text);

  // A folder that does not exist.
  const std::string missing = (dir / "missing" / "s.jsonl").string();
  const auto no_dir = save_command_stream(missing, commands);
  ASSERT_FALSE(no_dir.ok());
  EXPECT_EQ(no_dir.error().message.rfind(missing + ": cannot write file:", 0), 0u)
      << no_dir.error().message;

  // An empty stream is an empty file, and reads back empty.
  ASSERT_TRUE(save_command_stream(path, {}).ok());
  EXPECT_EQ(flowsculpt::test::read_text(path), "");
  auto empty = load_command_stream(path);
  ASSERT_TRUE(empty.ok()) << empty.error().message;
  EXPECT_TRUE(empty.value().empty());
  fs::remove_all(dir);
}

TEST(CommandStream, LoadReadsLinesAcrossChunksLikeParse) {
  // Lines of every length cross the reader's 64 KiB chunks; load must equal parse.
  const fs::path dir = flowsculpt::test::fresh_temp_dir("command_stream_chunks");
  const std::string path = (dir / "long.jsonl").string();
  std::string text = "\xEF\xBB\xBF# generated\r\n";
  std::mt19937 rng(3);
  for (int i = 0; i < 3000; ++i) {
    Command c = make(i * 0.01, CommandKind::kTouch);
    c.on = true;
    const int n = 3 + int(rng() % 60);
    for (int k = 0; k < n; ++k) {
      c.points.push_back({float(rng() % 1000) * 0.001f, float(k) * 0.01f});
    }
    text += to_json_line(c) + (i % 3 == 0 ? "\r\n" : "\n");
    if (i % 7 == 0) {
      text += "   # note\n\n";
    }
  }
  text += R"({"t": 100, "cmd": "reset"})";  // no newline at the end
  { std::ofstream(path, std::ios::binary) << text; }
  ASSERT_GT(text.size(), std::size_t{4} << 16);
  auto loaded = load_command_stream(path);
  auto parsed = parse_command_stream(text, path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  ASSERT_EQ(loaded.value().size(), 3001u);
  EXPECT_EQ(loaded.value(), parsed.value());

  // A line over the limit after some good lines: the same error from both.
  std::string big = "{\"t\": 0, \"cmd\": \"reset\"}\n# ";
  big += std::string(kMaxCommandLineBytes, 'x');
  big += "\n{\"t\": 1, \"cmd\": \"reset\"}\n";
  { std::ofstream(path, std::ios::binary) << big; }
  auto l = load_command_stream(path);
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.error().message, path +
                                   ":2:1: line: longer than 1 MiB (1048576 bytes; one command "
                                   "per line)");
  EXPECT_EQ(error_of(big, path), l.error().message);
  fs::remove_all(dir);
}

TEST(CommandStream, CommentsBlankLinesAndLineEndings) {
  const std::string text =
      "\xEF\xBB\xBF# a demo: comments and blank lines are skipped\n"
      "\n"
      "   \t\n"
      "{\"t\": 0, \"cmd\": \"reset\"}\r\n"
      "  # an indented comment {\"t\": 9, \"cmd\": \"reset\"}\n"
      "\t{\"t\": 0.5, \"cmd\" : \"attract\", \"on\" : true}   \n"
      "#\n"
      "{\"cmd\": \"flow\", \"value\": 2, \"t\": 0.5}";
  auto r = parse_command_stream(text, "demo.jsonl");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r.value().size(), 3u);
  EXPECT_EQ(r.value()[0], make(0, CommandKind::kReset));
  EXPECT_EQ(r.value()[1].kind, CommandKind::kAttract);
  EXPECT_TRUE(r.value()[1].on);
  EXPECT_EQ(r.value()[2].kind, CommandKind::kFlow);
  EXPECT_EQ(r.value()[2].value, 2.0f);

  // Comment and blank lines count: an error on the 9th line says 9.
  EXPECT_EQ(error_of(text + "\n{\"t\": 1, \"cmd\": \"flow\"}"),
            "demo.jsonl:9:1: value: missing required key for \"flow\" (expected hand speed in "
            "m/s, 0..100)");
  // Only comments, or nothing at all, is an empty stream.
  for (const std::string empty : {"", "\n", "# x\n\n# y", "\r\n"}) {
    auto e = parse_command_stream(empty, "e.jsonl");
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_TRUE(e.value().empty());
  }
}

TEST(CommandStream, MalformedLinesNameTheLineAndField) {
  struct Case {
    std::string line;
    std::string at;        // where the error points: the column of this text ("": column 1)
    std::string expected;  // the whole message after "demo.jsonl:3:<column>: "
  };
  const std::string kinds =
      "stroke_begin, stroke_extend, stroke_end, attract, flow, select, scale, "
      "viscosity_begin, viscosity, touch, reset, set, brush_begin, brush_extend, brush_end, "
      "hand, blow, erase, freeze, pause, preset, emit, symmetry, modulate, recolor, adjust_color";
  const std::string pos_expected = "(expected [x, y, z] in metres, each -10000..10000)";
  const std::string dir_expected =
      "(expected a direction [x, y, z], not all zero, each -10000..10000)";
  const std::string preset_expected =
      "(expected a preset name matching [a-z_][a-z0-9_-]*, at most 64 characters: "
      "presets/<name>.json)";
  const std::vector<Case> cases = {
      {R"({"t": 0.5, "cmd": "viscosity", "value": 1.5})", R"(1.5)",
       "value: 1.5 is out of range 0..1 for \"viscosity\""},
      {R"({"t": 0, "cmd": "adjust_color", "hsb": [10, 2, 0]})", R"(2, 0])",
       "hsb[1]: 2 is out of range -1..1 for \"adjust_color\" (saturation)"},
      {R"({"t": 0, "cmd": "adjust_color", "hsb": [190, 0, 0]})", R"(190)",
       "hsb[0]: 190 is out of range -180..180 for \"adjust_color\""},
      {R"({"t": 0, "cmd": "adjust_color"})", "",
       "hsb: missing required key for \"adjust_color\" (expected [hue degrees -180..180, "
       "saturation -1..1, brightness -1..1])"},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 0, -1], "audio": [0, 1.5, 0, 0]})",
       R"(1.5)", "audio[1]: 1.5 is out of range 0..1 for \"brush_begin\""},
      {R"({"t": 0, "cmd": "recolor", "on": true, "pos": [0, 0, 0], "value": 2})", R"(2})",
       "value: 2 is out of range 0..1 for \"recolor\""},
      {R"({"t": 0, "cmd": "flow", "value": 1, "speed": 2})", R"("speed")",
       "speed: unknown key (expected one of \"t\", \"cmd\", \"value\")"},
      {R"({"t": 0, "cmd": "flow", "valeu": 1})", R"("valeu")",
       "valeu: unknown key (did you mean \"value\"?)"},
      {R"({"t": 0, "cmd": "flow", "value": 1, "value": 2})", R"("value": 2)",
       "value: duplicate key (each key may appear only once)"},
      {R"({"t": 0, "cmd": "reset", "value": 1})", R"("value")",
       "value: unknown key (expected one of \"t\", \"cmd\")"},
      {R"({"t": 0, "cmd": "reset", "a b": 1})", R"("a b")",
       "a b: unknown key (expected one of \"t\", \"cmd\")"},
      {R"({"t": 0})", "", "cmd: missing required key (expected one of " + kinds + ")"},
      {R"({"t": 0, "cmd": 3})", R"(3})",
       "cmd: wrong type: got a number (expected one of " + kinds + ")"},
      {R"({"t": 0, "cmd": "strok"})", R"("strok")",
       "cmd: unknown command \"strok\" (expected one of " + kinds + ")"},
      {R"({"cmd": "reset"})", "",
       "t: missing required key (expected simulated time in seconds >= 0)"},
      {R"({"t": -1, "cmd": "reset"})", R"(-1)",
       "t: -1 is negative (expected simulated time in seconds >= 0)"},
      {R"({"t": "0", "cmd": "reset"})", R"("0")",
       "t: wrong type: got a string (expected simulated time in seconds >= 0)"},
      {R"({"t": null, "cmd": "reset"})", R"(null)",
       "t: wrong type: got null (expected simulated time in seconds >= 0)"},
      {R"({"t": 0, "cmd": "reset", "t": 1})", R"("t": 1)",
       "t: duplicate key (each key may appear only once)"},
      {R"({"t": 0, "cmd": "stroke_begin", "x": 0, "y": 0})", "",
       "target: missing required key for \"stroke_begin\" (expected \"control\" or \"lasso\")"},
      {R"({"t": 0, "cmd": "stroke_begin", "target": "fluid", "x": 0, "y": 0})", R"("fluid")",
       "target: \"fluid\" is not allowed for \"stroke_begin\" (expected \"control\" or "
       "\"lasso\")"},
      {R"({"t": 0, "cmd": "select", "target": "lasso"})", R"("lasso")",
       "target: \"lasso\" is not allowed for \"select\" (expected \"fluid\" or \"control\")"},
      {R"({"t": 0, "cmd": "select", "target": 1})", R"(1})",
       "target: wrong type: got a number (expected \"fluid\" or \"control\")"},
      {R"({"t": 0, "cmd": "stroke_extend", "x": 20000, "y": 0})", R"(20000)",
       "x: 20000 is out of range -10000..10000 for \"stroke_extend\""},
      {R"({"t": 0, "cmd": "stroke_extend", "x": 1})", "",
       "y: missing required key for \"stroke_extend\" (expected a coordinate in metres, "
       "-10000..10000)"},
      {R"({"t": 0, "cmd": "stroke_extend", "x": [1], "y": 2})", R"([1])",
       "x: wrong type: got an array (expected a number in metres)"},
      {R"({"t": 0, "cmd": "stroke_end", "x": 1})", R"("x")",
       "x: unknown key (expected one of \"t\", \"cmd\")"},
      {R"({"t": 0, "cmd": "attract", "on": 1})", R"(1})",
       "on: wrong type: got a number (expected true or false)"},
      {R"({"t": 0, "cmd": "scale"})", "",
       "on: missing required key for \"scale\" (expected true or false)"},
      {R"({"t": 0, "cmd": "flow", "value": -0.5})", R"(-0.5)",
       "value: -0.5 is out of range 0..100 for \"flow\""},
      {R"({"t": 0, "cmd": "flow", "value": 101})", R"(101)",
       "value: 101 is out of range 0..100 for \"flow\""},
      {R"({"t": 0, "cmd": "flow", "value": true})", R"(true)",
       "value: wrong type: got a boolean (expected hand speed in m/s, 0..100)"},
      {R"({"t": 0, "cmd": "viscosity_begin", "value": 0})", R"(0})",
       "value: 0 is out of range (0, 1] for \"viscosity_begin\""},
      {R"({"t": 0, "cmd": "viscosity_begin", "value": 1e-50})", R"(1e-50)",
       "value: 1e-50 is out of range (0, 1] for \"viscosity_begin\" (it rounds to 0 as a "
       "float)"},
      {R"({"t": 0, "cmd": "touch", "on": true})", "",
       "outline: missing required key for \"touch\" when \"on\" is true (expected [[x, y], "
       "...] in metres with 3..4096 vertices)"},
      {R"({"t": 0, "cmd": "touch", "on": true, "outline": [[0, 0], [1, 0]]})",
       R"([[0, 0], [1, 0]])",
       "outline: 2 vertices are too few (expected 3..4096 when \"on\" is true)"},
      {R"({"t": 0, "cmd": "touch", "on": false, "outline": [[0, 0], [1, 0], [1, 1]]})",
       R"([[0, 0], [1, 0], [1, 1]])",
       "outline: must be absent or [] when \"on\" is false (got 3 vertices)"},
      {R"({"t": 0, "cmd": "touch", "on": true, "outline": [[0, 0], [1, 0], [0.5, "a"]]})", R"("a")",
       "outline[2][1]: wrong type: got a string (expected a number in metres)"},
      {R"({"t": 0, "cmd": "touch", "on": true, "outline": [[0, 0], [1, 0, 0], [1, 1]]})",
       R"([1, 0, 0])", "outline[1]: has 3 numbers (expected a vertex [x, y] in metres)"},
      {R"({"t": 0, "cmd": "touch", "on": true, "outline": [[0, 0], [1, 0], [1, -1e5]]})", R"(-1e5)",
       "outline[2][1]: -100000 is out of range -10000..10000 for \"touch\""},
      {R"({"t": 0, "cmd": "touch", "on": true, "outline": {"x": 1}})", R"({"x")",
       "outline: wrong type: got an object (expected [[x, y], ...] in metres with 3..4096 "
       "vertices)"},
      {R"({"t": 0, "cmd": "set", "name": "Gravity", "value": 1})", R"("Gravity")",
       "name: \"Gravity\" is not a valid parameter name (expected a parameter name matching "
       "[a-z_][a-z0-9_]*, at most 64 characters)"},
      {R"({"t": 0, "cmd": "set", "name": "tab\there", "value": 1})", R"("tab)",
       "name: \"tab\\there\" is not a valid parameter name (expected a parameter name matching "
       "[a-z_][a-z0-9_]*, at most 64 characters)"},
      {R"({"t": 0, "cmd": "set", "value": 1})", "",
       "name: missing required key for \"set\" (expected a parameter name matching "
       "[a-z_][a-z0-9_]*, at most 64 characters)"},
      {R"({"t": 0, "cmd": "set", "name": "g", "value": 1e300})", R"(1e300)",
       "value: 1e+300 is out of range for a float (|value| <= 3.40282347e+38)"},
      {R"([{"t": 0, "cmd": "reset"}])", "",
       "top level: wrong type: got an array (expected an object {\"t\": ..., \"cmd\": ..., "
       "...})"},
      {R"("reset")", "",
       "top level: wrong type: got a string (expected an object {\"t\": ..., \"cmd\": ..., "
       "...})"},
      // The 3D kinds: brush.
      {R"({"t": 0, "cmd": "brush_begin", "dir": [0, 0, 1]})", "",
       "pos: missing required key for \"brush_begin\" " + pos_expected},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0]})", "",
       "dir: missing required key for \"brush_extend\" " + dir_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, -0.0, 0]})",
       R"([0, -0.0, 0])",
       "dir: [0, -0, 0] is the zero vector (expected a direction [x, y, z], not all zero)"},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [1e-50, 0, 0]})", R"([1e-50)",
       "dir: [1e-50, 0, 0] is the zero vector once rounded to floats (expected a direction "
       "[x, y, z], not all zero)"},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 1e5, 0]})", R"(1e5)",
       "dir[1]: 100000 is out of range -10000..10000 for \"brush_begin\""},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": "up"})", R"("up")",
       "dir: wrong type: got a string " + dir_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [1, 2], "dir": [0, 0, 1]})", R"([1, 2])",
       "pos: has 2 numbers " + pos_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [1, 2, 3, 4], "dir": [0, 0, 1]})",
       R"([1, 2, 3, 4])", "pos: has 4 numbers " + pos_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": 1, "dir": [0, 0, 1]})", R"(1, )",
       "pos: wrong type: got a number " + pos_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": {"x": 1}, "dir": [0, 0, 1]})", R"({"x")",
       "pos: wrong type: got an object " + pos_expected},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [1, 2, "3"], "dir": [0, 0, 1]})", R"("3")",
       "pos[2]: wrong type: got a string (expected a number in metres)"},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [2e4, 0, 0], "dir": [0, 0, 1]})", R"(2e4)",
       "pos[0]: 20000 is out of range -10000..10000 for \"brush_extend\""},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [0, 0, 1], "joy": [0, 1.5]})",
       R"(1.5)", "joy[1]: 1.5 is out of range -1..1 for \"brush_extend\""},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [0, 0, 1], "joy": [-1.01, 0]})",
       R"(-1.01)", "joy[0]: -1.01 is out of range -1..1 for \"brush_extend\""},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [0, 0, 1], "joy": [0]})",
       R"([0]})", "joy: has 1 number (expected [jx, jy], each -1..1)"},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [0, 0, 1], "joy": "left"})",
       R"("left")", "joy: wrong type: got a string (expected [jx, jy], each -1..1)"},
      {R"({"t": 0, "cmd": "brush_extend", "pos": [0, 0, 0], "dir": [0, 0, 1], "joy": [null, 0]})",
       R"(null)", "joy[0]: wrong type: got null (expected a number, -1..1)"},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 0, 1], "pressure": 1.5})",
       R"(1.5)", "pressure: 1.5 is out of range 0..1 for \"brush_begin\""},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 0, 1], "pressure": -0.1})",
       R"(-0.1)", "pressure: -0.1 is out of range 0..1 for \"brush_begin\""},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 0, 1], "pressure": true})",
       R"(true)", "pressure: wrong type: got a boolean (expected pen pressure, 0..1)"},
      {R"({"t": 0, "cmd": "brush_begin", "pos": [0, 0, 0], "dir": [0, 0, 1], "tilt": 1})",
       R"("tilt")",
       "tilt: unknown key (expected one of \"t\", \"cmd\", \"pos\", \"dir\", \"joy\", "
       "\"pressure\", \"audio\")"},
      {R"({"t": 0, "cmd": "brush_end", "pos": [0, 0, 0]})", R"("pos")",
       "pos: unknown key (expected one of \"t\", \"cmd\")"},
      {R"({"t": 0, "cmd": "brush_end", "on": false})", R"("on")",
       "on: unknown key (expected one of \"t\", \"cmd\")"},
      // hand, erase
      {R"({"t": 0, "cmd": "hand", "on": true})", "",
       "pos: missing required key for \"hand\" when \"on\" is true " + pos_expected},
      {R"({"t": 0, "cmd": "hand", "on": false, "pos": [0, 0, 0]})", R"([0, 0, 0])",
       "pos: must be absent for \"hand\" when \"on\" is false"},
      {R"({"t": 0, "cmd": "hand", "pos": [0, 0, 0]})", "",
       "on: missing required key for \"hand\" (expected true or false)"},
      {R"({"t": 0, "cmd": "hand", "on": true, "pos": [0, 0, 0], "dir": [0, 0, 1]})", R"("dir")",
       "dir: unknown key (expected one of \"t\", \"cmd\", \"on\", \"pos\", \"hand\")"},
      {R"({"t": 0, "cmd": "erase", "on": "yes", "pos": [0, 0, 0]})", R"("yes")",
       "on: wrong type: got a string (expected true or false)"},
      {R"({"t": 0, "cmd": "erase", "on": true, "pos": [0, -1e5, 0]})", R"(-1e5)",
       "pos[1]: -100000 is out of range -10000..10000 for \"erase\""},
      {R"({"t": 0, "cmd": "erase", "on": false, "pos": null})", R"(null)",
       "pos: must be absent for \"erase\" when \"on\" is false"},
      // blow
      {R"({"t": 0, "cmd": "blow", "value": 101, "pos": [0, 0, 0], "dir": [0, 0, 1]})", R"(101)",
       "value: 101 is out of range 0..100 for \"blow\""},
      {R"({"t": 0, "cmd": "blow", "value": -1, "pos": [0, 0, 0], "dir": [0, 0, 1]})", R"(-1)",
       "value: -1 is out of range 0..100 for \"blow\""},
      {R"({"t": 0, "cmd": "blow", "pos": [0, 0, 0], "dir": [0, 0, 1]})", "",
       "value: missing required key for \"blow\" (expected blow level 0..100, 0 stops)"},
      {R"({"t": 0, "cmd": "blow", "value": "loud", "pos": [0, 0, 0], "dir": [0, 0, 1]})",
       R"("loud")", "value: wrong type: got a string (expected blow level 0..100, 0 stops)"},
      {R"({"t": 0, "cmd": "blow", "value": 0, "dir": [0, 0, 1]})", "",
       "pos: missing required key for \"blow\" " + pos_expected},
      {R"({"t": 0, "cmd": "blow", "value": 0, "pos": [0, 0, 0]})", "",
       "dir: missing required key for \"blow\" " + dir_expected},
      {R"({"t": 0, "cmd": "blow", "value": 10, "pos": [0, 0, 0], "dir": [0, 0, 0]})",
       R"([0, 0, 0]})",
       "dir: [0, 0, 0] is the zero vector (expected a direction [x, y, z], not all zero)"},
      {R"({"t": 0, "cmd": "blow", "value": 10, "pos": [0, 0, 0], "dir": [0, 0, 1], "on": true})",
       R"("on")", "on: unknown key (expected one of \"t\", \"cmd\", \"value\", \"pos\", \"dir\", \"joy\", "
       "\"pressure\", \"audio\")"},
      // freeze, pause
      {R"({"t": 0, "cmd": "freeze"})", "",
       "on: missing required key for \"freeze\" (expected true or false)"},
      {R"({"t": 0, "cmd": "pause", "on": 0})", R"(0})",
       "on: wrong type: got a number (expected true or false)"},
      {R"({"t": 0, "cmd": "pause", "on": true, "pos": [0, 0, 0]})", R"("pos")",
       "pos: unknown key (expected one of \"t\", \"cmd\", \"on\")"},
      // preset
      {R"({"t": 0, "cmd": "preset", "name": "Ink"})", R"("Ink")",
       "name: \"Ink\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": "../ink"})", R"("../ink")",
       "name: \"../ink\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": "ink.json"})", R"("ink.json")",
       "name: \"ink.json\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": "presets/ink"})", R"("presets/ink")",
       "name: \"presets/ink\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": "-ink"})", R"("-ink")",
       "name: \"-ink\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": ""})", R"("")",
       "name: \"\" is not a valid preset name " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": 3})", R"(3})",
       "name: wrong type: got a number " + preset_expected},
      {R"({"t": 0, "cmd": "preset"})", "",
       "name: missing required key for \"preset\" " + preset_expected},
      {R"({"t": 0, "cmd": "preset", "name": "ink", "value": 1})", R"("value")",
       "value: unknown key (expected one of \"t\", \"cmd\", \"name\")"},
      // set keeps its own names: no '-'.
      {R"({"t": 0, "cmd": "set", "name": "a-b", "value": 1})", R"("a-b")",
       "name: \"a-b\" is not a valid parameter name (expected a parameter name matching "
       "[a-z_][a-z0-9_]*, at most 64 characters)"},
  };
  ASSERT_GE(cases.size(), 15u);
  const std::string before = "# two lines before the bad one\n{\"t\": 0, \"cmd\": \"reset\"}\n";
  for (const Case& c : cases) {
    ASSERT_TRUE(c.at.empty() || c.line.find(c.at) == c.line.rfind(c.at))
        << c.at << " in " << c.line;
    const std::string where =
        "demo.jsonl:3:" + std::to_string(c.at.empty() ? 1 : c.line.find(c.at) + 1) + ": ";
    EXPECT_EQ(error_of(before + c.line + "\n{\"t\": 9, \"cmd\": \"reset\"}\n"), where + c.expected);
    // parse_command() reports the same, at the line it is told.
    auto one = parse_command(c.line, "demo.jsonl", 3);
    ASSERT_FALSE(one.ok()) << c.line;
    EXPECT_EQ(one.error().message, where + c.expected);
  }
  // A name of 65 characters is one too many.
  EXPECT_EQ(error_of("{\"t\": 0, \"cmd\": \"set\", \"value\": 0, \"name\": \"" +
                     std::string(65, 'a') + "\"}")
                .rfind("demo.jsonl:1:44: name: \"aaaa", 0),
            0u);
  EXPECT_EQ(error_of("{\"t\": 0, \"cmd\": \"preset\", \"name\": \"" + std::string(65, 'a') + "\"}")
                .rfind("demo.jsonl:1:35: name: \"aaaa", 0),
            0u);
  auto longest =
      parse_command("{\"t\": 0, \"cmd\": \"preset\", \"name\": \"" + std::string(64, 'a') + "\"}");
  ASSERT_TRUE(longest.ok()) << longest.error().message;
  EXPECT_EQ(longest.value().name, std::string(64, 'a'));
}

TEST(CommandStream, TimeMustNotDecrease) {
  const std::string text =
      "{\"t\": 0.5, \"cmd\": \"reset\"}\n"
      "{\"t\": 0.75, \"cmd\": \"reset\"}\n"
      "# comment\n"
      "{\"t\": 0.75, \"cmd\": \"reset\"}\n"  // equal times are fine
      "{\"t\": 0.25, \"cmd\": \"reset\"}\n";
  EXPECT_EQ(error_of(text),
            "demo.jsonl:5:7: t: 0.25 is earlier than 0.75 on line 4 (t must not decrease)");
}

TEST(CommandStream, SyntaxErrorsHaveAColumn) {
  struct Case {
    std::string text;
    std::string expected;
  };
  // The column is where the offending token starts, counted in code points.
  const std::vector<Case> cases = {
      {"{\"t\": 0, \"cmd\": \"reset\",}",
       "demo.jsonl:1:25: syntax error: trailing comma before '}' (expected another key)"},
      {"\n\n{\"t\": 0 \"cmd\": \"reset\"}",
       "demo.jsonl:3:9: syntax error: unexpected '\"' in an object (expected ',' or '}')"},
      {"{\"t\": NaN, \"cmd\": \"reset\"}",
       "demo.jsonl:1:7: syntax error: invalid token 'NaN': JSON has no NaN or Infinity "
       "(expected a finite number)"},
      {"{\"t\": 0, \"cmd\": \"reset\"} {}",
       "demo.jsonl:1:26: syntax error: unexpected '{' after the end of the JSON document "
       "(expected end of file)"},
      {"{\"t\": 0, \"cmd\": \"res",
       "demo.jsonl:1:17: syntax error: unterminated string (expected a closing '\"')"},
      {"{\"t\": 0, \"cmd\": \"r\xC3\xA9set\",}",
       "demo.jsonl:1:25: syntax error: trailing comma before '}' (expected another key)"},
      // After a byte order mark the column starts after it (it is invisible in editors).
      {"\xEF\xBB\xBF{\"t\": 0,}",
       "demo.jsonl:1:9: syntax error: trailing comma before '}' (expected another key)"},
      {"\xEF\xBB\xBF{\"t\": -1, \"cmd\": \"reset\"}",
       "demo.jsonl:1:7: t: -1 is negative (expected simulated time in seconds >= 0)"},
      // Control characters and invalid UTF-8 are escaped in the message.
      {"{\"t\": 0, \"cmd\": \"a\x01\"}",
       "demo.jsonl:1:19: syntax error: control character \\x01 inside a string (expected it "
       "escaped as \\u00XX)"},
      {"{\"t\": 0, \"cmd\": \"\xFF\"}",
       "demo.jsonl:1:18: syntax error: invalid UTF-8 byte in a string (expected UTF-8 text)"},
      {"{\"t\": 0, \"cmd\": \"\\ud800\"}",
       "demo.jsonl:1:18: syntax error: unpaired high surrogate in \\u escape (expected a low "
       "surrogate \\uDC00..\\uDFFF after it)"},
      {"{\"t\": 0, \"cmd\": \"reset\", // note\n}",
       "demo.jsonl:1:26: syntax error: comments are not allowed in JSON"},
      {"{\"t\": 01, \"cmd\": \"reset\"}",
       "demo.jsonl:1:7: syntax error: invalid number: leading zeros are not allowed"},
      // A number too large for a double is an error of its field.
      {"{\"t\": 1e400, \"cmd\": \"reset\"}",
       "demo.jsonl:1:7: t: number 1e400 is too large (expected simulated time in seconds >= 0)"},
      {"{\"t\": 0, \"cmd\": \"flow\", \"value\": -1e999}",
       "demo.jsonl:1:34: value: number -1e999 is too large (expected hand speed in m/s, "
       "0..100)"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(error_of(c.text), c.expected);
  }
  // A number too small for a double reads as 0.
  auto tiny = parse_command("{\"t\": 1e-400, \"cmd\": \"flow\", \"value\": 1e-999}");
  ASSERT_TRUE(tiny.ok()) << tiny.error().message;
  EXPECT_EQ(tiny.value().t, 0.0);
  EXPECT_EQ(tiny.value().value, 0.0f);
}

TEST(CommandStream, LimitsOnLineLengthDepthAndOutline) {
  // A line of exactly 1 MiB is read (here a comment); one byte more is refused.
  const std::string ok_line = "#" + std::string(kMaxCommandLineBytes - 1, 'x');
  auto ok = parse_command_stream(ok_line + "\n{\"t\": 0, \"cmd\": \"reset\"}", "demo.jsonl");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok.value().size(), 1u);
  EXPECT_EQ(error_of("{\"t\": 0, \"cmd\": \"reset\"}\n" + ok_line + "x"),
            "demo.jsonl:2:1: line: longer than 1 MiB (1048576 bytes; one command per line)");
  // A 16 MiB line of one character never gets to the JSON parser.
  EXPECT_EQ(error_of(std::string(std::size_t{16} << 20, '[')),
            "demo.jsonl:1:1: line: longer than 1 MiB (1048576 bytes; one command per line)");

  // Deep nesting is refused at the 65th level.
  const std::string head = "{\"t\": 0, \"cmd\": \"touch\", \"on\": true, \"outline\": ";
  EXPECT_EQ(error_of(head + std::string(100000, '[')),
            "demo.jsonl:1:" + std::to_string(head.size() + 64) +
                ": syntax error: nesting deeper than 64 levels");
  // Brackets inside strings do not count.
  EXPECT_EQ(error_of("{\"t\": 0, \"cmd\": \"" + std::string(100, '[') + "\"}")
                .rfind("demo.jsonl:1:17: cmd: unknown command \"[[[[", 0),
            0u);

  // 4096 outline vertices are fine, 4097 are not.
  std::string outline = "[0, 0]";
  for (int i = 1; i < 4096; ++i) {
    outline += ", [" + std::to_string(i % 100) + ", 1.5]";
  }
  auto big = parse_command(head + "[" + outline + "]}");
  ASSERT_TRUE(big.ok()) << big.error().message;
  EXPECT_EQ(big.value().points.size(), 4096u);
  EXPECT_EQ(big.value().points[4095], (Vec2{95, 1.5f}));
  EXPECT_EQ(error_of(head + "[" + outline + ", [1, 2]]}"),
            "demo.jsonl:1:" + std::to_string(head.size() + 1) +
                ": outline: 4097 vertices are too many (expected 3..4096)");
  // A line's tree holds at most kMaxCommandJsonValues values (3 per vertex): refused while
  // parsing, at the value past the limit, before any outline is read.
  std::string huge = "[0, 0]";
  for (std::size_t i = 1; i < kMaxCommandJsonValues / 3 + 1; ++i) {
    huge += ", [0, 0]";
  }
  const std::string too_many = error_of(head + "[" + huge + "]}");
  EXPECT_EQ(too_many.rfind("demo.jsonl:1:", 0), 0u) << too_many;
  EXPECT_NE(too_many.find(": syntax error: too many values (limit 65536)"), std::string::npos)
      << too_many;
}

TEST(CommandStream, ParseCommandTakesExactlyOneLine) {
  auto a = parse_command("{\"t\": 1, \"cmd\": \"reset\"}\r\n");
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a.value(), make(1, CommandKind::kReset));
  auto two = parse_command("{\"t\": 1, \"cmd\": \"reset\"}\n{\"t\": 2, \"cmd\": \"reset\"}");
  ASSERT_FALSE(two.ok());
  EXPECT_EQ(two.error().message,
            "command:1:25: line: holds a line break (expected one command on one line)");
  auto blank = parse_command("  # note", "live", 42);
  ASSERT_FALSE(blank.ok());
  EXPECT_EQ(blank.error().message,
            "live:42:1: line: is blank or a comment (expected a command {\"t\": ..., \"cmd\": "
            "...})");
  // A source name with a line break stays one line in the message.
  auto odd = parse_command("[]", "a\nb", 1);
  ASSERT_FALSE(odd.ok());
  EXPECT_EQ(odd.error().message.rfind("a\\nb:1:1: top level:", 0), 0u) << odd.error().message;
}

TEST(CommandStream, MissingFileAndDirectory) {
  flowsculpt::test::expect_missing_file_and_folder_refused(load_command_stream,
                                                           "command_stream_missing");
}

TEST(CommandStream, RecorderKeepsNormalizedCommandsAndSavesThem) {
  CommandRecorder rec;
  for (const Command& c : every_kind()) {
    Command noisy = c;
    if (c.kind == CommandKind::kStrokeEnd) {
      noisy.point = {5, 6};  // e.g. a pointer adapter that fills in the last position
    }
    if (c.kind == CommandKind::kBrushEnd || c.kind == CommandKind::kFreeze ||
        c.kind == CommandKind::kPreset || (c.kind == CommandKind::kHand && !c.on)) {
      noisy.position = {5, 6, 7};  // e.g. a tracker adapter that fills in the last sample
      noisy.direction = {0, 0, 1};
      noisy.joystick = {0.5f, 0.5f};
      noisy.pressure = 0.5f;
    }
    ASSERT_TRUE(rec.record(noisy).ok());
  }
  const std::size_t n = rec.commands().size();
  EXPECT_EQ(rec.commands()[4], make(1.0 / 3.0, CommandKind::kStrokeEnd));
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(same_bits(rec.commands()[i], every_kind()[i])) << i;  // every_kind() is normalized
  }

  // Invalid or out-of-order commands are refused and not recorded.
  Command late = make(0.5, CommandKind::kReset);
  const auto st = rec.record(late);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "command " + std::to_string(n + 1) +
                                    ": t: 0.5 is earlier than 1e+300 on command " +
                                    std::to_string(n) + " (t must not decrease)");
  Command bad = make(1e300, CommandKind::kFlow);
  bad.value = -1;
  EXPECT_EQ(rec.record(bad).error().message,
            "command " + std::to_string(n + 1) + ": value: -1 is out of range 0..100 for \"flow\"");
  EXPECT_EQ(rec.commands().size(), n);

  // What is saved is what is loaded: a recording and a replay are the same thing.
  const fs::path dir = flowsculpt::test::fresh_temp_dir("command_stream_recorder");
  const std::string path = (dir / "rec.jsonl").string();
  ASSERT_TRUE(save_command_stream(path, rec.commands()).ok());
  auto back = load_command_stream(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(same_bits(back.value()[i], rec.commands()[i])) << i;
  }
  rec.clear();
  EXPECT_TRUE(rec.commands().empty());
  fs::remove_all(dir);
}

// Random damage to a valid stream: every result is a stream or one line naming the file, and
// whatever parses survives a write and a second read.
TEST(CommandStream, MutatedInputNeverCrashes) {
  std::string base = "# demo\n";
  for (const Command& c : every_kind()) {
    base += to_json_line(c) + "\n";
  }
  std::vector<std::string> tokens = flowsculpt::test::json_damage_tokens();
  tokens.insert(tokens.end(),
                {"\n", "\r\n", " ", "#", "[[[[", "\"x\":", "1.5e+", std::string(1, '\0'),
                 "\"cmd\": \"set\"", "\"on\": true", "\"pos\": [0, 0, 0]", "\"joy\": [1, -1]",
                 "\"pressure\": 0.5", "\"cmd\": \"brush_end\"", "-0"});
  std::mt19937 rng(99);
  int ok = 0;
  int failed = 0;
  for (int run = 0; run < 6000; ++run) {
    const std::string t = flowsculpt::test::damaged(base, rng, tokens);
    auto r = parse_command_stream(t, "fuzz.jsonl");
    if (!r.ok()) {
      ++failed;
      const std::string& m = r.error().message;
      ASSERT_EQ(m.find('\n'), std::string::npos) << m;
      ASSERT_EQ(m.find('\r'), std::string::npos) << m;
      ASSERT_EQ(m.rfind("fuzz.jsonl:", 0), 0u) << m;
      continue;
    }
    ++ok;
    std::string again;
    for (const Command& c : r.value()) {
      again += to_json_line(c) + "\n";
    }
    auto back = parse_command_stream(again, "again.jsonl");
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back.value().size(), r.value().size());
    for (std::size_t i = 0; i < r.value().size(); ++i) {
      ASSERT_TRUE(same_bits(back.value()[i], r.value()[i])) << i;
    }
  }
  EXPECT_GT(failed, 1000);  // the mutations do break things
  EXPECT_GT(ok, 100);       // and some (a changed digit, a damaged comment) still parse
}

#ifdef FLOWSCULPT_SOURCE_DIR
// The fuzz corpus doubles as a test: ok_*.jsonl load, every other seed fails in one line.
TEST(CommandStream, FuzzCorpus) {
  EXPECT_GE(flowsculpt::test::expect_corpus_verdicts("corpus_commands", load_command_stream), 10);
}
#endif
