// The 3D sketch's modulation matrix and colour tools (issue 17, items 3 and 4): bindings set by
// Commands, targets that follow their sources continuously (the blow strength included), the
// recolour brush and the global hue / saturation / brightness adjustment with its exact undo.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/command.hpp"
#include "session/history.hpp"
#include "sketch3d/colour.hpp"
#include "sketch3d/sketch.hpp"
#include "support/commands.hpp"
#include "support/sketch.hpp"

namespace {

using flowsculpt::core::Command;
using flowsculpt::core::CommandKind;
using flowsculpt::core::Rgba8;
using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;
using namespace flowsculpt::test;

Command modulate(double t, const std::string& name, float value, std::uint32_t rgba = 0) {
  Command c = valued(t, CommandKind::kModulate, value);
  c.name = name, c.rgba = rgba;
  return c;
}

Command blow(double t, float level, flowsculpt::core::Vec2 joystick = {}) {
  Command c = valued(t, CommandKind::kBlow, level);
  c.position = {0, 1, 0.5f}, c.direction = {0, 0, -1}, c.joystick = joystick;
  return c;
}

/// A stroke along x at y = 1 from x0 to x1, 60 Hz samples over `seconds`, each with `audio`.
std::vector<Command> stroke(double t0, float x0, float x1, double seconds = 0.5,
                            std::array<float, 4> audio = {}) {
  std::vector<Command> s;
  const int n = int(std::lround(seconds * 60));
  for (int k = 0; k <= n; ++k) {
    Command c = brush(t0 + k / 60.0, k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend,
                      {x0 + (x1 - x0) * float(k) / float(n), 1.0f, 0.0f});
    c.audio = audio;
    s.push_back(c);
  }
  s.push_back(brush(t0 + seconds, CommandKind::kBrushEnd, {}));
  return s;
}

void apply_all(Sketch& s, const std::vector<Command>& cmds) {
  for (const Command& c : cmds) ASSERT_TRUE(s.apply(c).ok()) << flowsculpt::core::to_string(c.kind);
}

TEST(Modulation, ACommandBindsUpdatesAndRemovesOneCellOfTheMatrix) {
  Sketch s = make_sketch();
  ASSERT_TRUE(s.apply(modulate(0, "joystick_x_to_size", 0.02f)).ok());
  ASSERT_TRUE(s.apply(modulate(0, "mic_low_to_color", 0.5f, Rgba8{255, 0, 0, 255}.packed())).ok());
  ASSERT_EQ(s.settings().brush.modulations.size(), 2u);
  EXPECT_EQ(s.settings().brush.modulations[0],
            (Modulation{ModSource::kJoystickX, ModTarget::kSize, 1.0f, 0.02f, {255, 255, 255, 255}}));
  EXPECT_EQ(s.settings().brush.modulations[1].weight, 0.5f);
  EXPECT_EQ(s.settings().brush.modulations[1].color, (Rgba8{255, 0, 0, 255}));
  ASSERT_TRUE(s.apply(modulate(0, "joystick_x_to_size", -0.01f)).ok());  // in place
  EXPECT_EQ(s.settings().brush.modulations[0].offset, -0.01f);
  ASSERT_TRUE(s.apply(modulate(0, "joystick_x_to_size", 0.0f)).ok());  // 0 unbinds
  ASSERT_EQ(s.settings().brush.modulations.size(), 1u);
  EXPECT_EQ(s.settings().brush.modulations[0].source, ModSource::kMicLow);

  const Preset before = s.settings();
  for (const Command& bad : {modulate(0, "joystick_z_to_size", 0.1f), modulate(0, "velocity_to_size", 3.0f),
                             modulate(0, "velocity_to_color", 0.5f), modulate(0, "velocity_to_spray", 1, 0xff0000ffu)}) {
    const auto st = s.apply(bad);
    EXPECT_FALSE(st.ok()) << bad.name;
    EXPECT_EQ(s.settings(), before) << "a refused binding changes nothing";
  }
  EXPECT_NE(s.apply(modulate(0, "velocity_to_size", 3.0f)).error().message.find("offset: must be in [-1, 1] m"),
            std::string::npos);
}

TEST(Modulation, SetBindingKeepsOneModulationPerCellInListOrder) {
  std::vector<Modulation> mods = {{ModSource::kVelocity, ModTarget::kSize, 0.5f, 0.1f, {}},
                                  {ModSource::kPressure, ModTarget::kDensity, 1.0f, 5.0f, {}},
                                  {ModSource::kVelocity, ModTarget::kSize, 1.0f, 0.2f, {}}};
  set_binding(mods, {ModSource::kVelocity, ModTarget::kSize, 1.0f, 0.3f, {}});
  ASSERT_EQ(mods.size(), 2u);
  EXPECT_EQ(mods[0].offset, 0.3f);
  EXPECT_EQ(mods[1].target, ModTarget::kDensity);
  set_binding(mods, {ModSource::kMicHigh, ModTarget::kSpray, 1.0f, 2.0f, {}});
  ASSERT_EQ(mods.size(), 3u);
  EXPECT_EQ(mods[2].source, ModSource::kMicHigh);
  ModSource src;
  ModTarget tgt;
  ASSERT_TRUE(parse_binding_name(binding_name(ModSource::kMicMid, ModTarget::kBlowStrength), src, tgt));
  EXPECT_EQ(src, ModSource::kMicMid);
  EXPECT_EQ(tgt, ModTarget::kBlowStrength);
  EXPECT_FALSE(parse_binding_name("velocity_size", src, tgt));
}

// The defect of issue 17: the blow strength target read the joystick latched by the last brush
// stroke, and stroke speed was always 0 there.
TEST(Modulation, MovingTheStickWhileBlowingChangesTheBlowStrengthInTheEngine) {
  Preset p;
  p.brush.modulations = {{ModSource::kJoystickX, ModTarget::kBlowStrength, 1.0f, 4.0f, {}}};
  const auto run = [&](float stick) {
    Sketch s = make_sketch(small_volume(), p);
    apply_all(s, stroke(0.0, -0.3f, 0.3f));  // drawn with the stick centred
    EXPECT_TRUE(s.apply(blow(0.6, 1.0f)).ok());
    EXPECT_FLOAT_EQ(s.tools().blow, 1.0f);
    EXPECT_TRUE(s.apply(blow(0.7, 1.0f, {stick, 0.0f})).ok());  // no stroke since: the stick alone
    EXPECT_FLOAT_EQ(s.tools().blow, 1.0f + stick * 4.0f) << "eq. 5 with the stick now";
    s.advance_to(1.2);
    return s;
  };
  const Sketch still = run(0.0f), moved = run(1.0f);
  EXPECT_NE(still.state_hash(), moved.state_hash()) << "the engine blew harder";
  // The stronger blow pushed the paint further along the cone axis (−z).
  const auto mean_z = [](const Sketch& s) {
    const Particles& q = s.engine().particles();
    double z = 0;
    for (std::size_t i = 0; i < q.size(); ++i) z += q.z[i];
    return z / double(q.size());
  };
  EXPECT_LT(mean_z(moved), mean_z(still) - 1e-3);
}

TEST(Modulation, StrokeSpeedDrivesTheBlowStrengthWhileTheBrushMoves) {
  Preset p;
  p.brush.max_stroke_speed = 2.0f;
  p.brush.modulations = {{ModSource::kVelocity, ModTarget::kBlowStrength, 1.0f, 2.0f, {}}};
  Sketch s = make_sketch(small_volume(), p);
  ASSERT_TRUE(s.apply(blow(0.0, 1.0f)).ok());
  const std::vector<Command> st = stroke(0.0, -0.5f, 0.5f, 1.0);  // 1 m/s: velocity source 0.5
  for (std::size_t k = 0; k + 1 < st.size(); ++k) ASSERT_TRUE(s.apply(st[k]).ok());
  EXPECT_NEAR(s.sources().velocity, 0.5f, 1e-4f);
  EXPECT_NEAR(s.tools().blow, 1.0f + 0.5f * 2.0f, 1e-4f);
  ASSERT_TRUE(s.apply(st.back()).ok());
  EXPECT_EQ(s.sources().velocity, 0.0f) << "the brush stopped";
  EXPECT_FLOAT_EQ(s.tools().blow, 1.0f);
}

TEST(Modulation, MusicBandsAndTheBlowLevelModulateWhatTheBrushEmits) {
  Preset p;  // spray 0 and the default size
  p.brush.modulations = {{ModSource::kMicHigh, ModTarget::kSpray, 1.0f, 3.0f, {}},
                         {ModSource::kBlow, ModTarget::kSize, 1.0f, 0.2f, {}}};
  const auto speeds = [&](std::array<float, 4> audio) {
    Sketch s = make_sketch(small_volume(), p);
    apply_all(s, stroke(0.0, -0.3f, 0.3f, 0.5, audio));
    const Particles& q = s.engine().particles();
    std::vector<float> v;
    for (std::size_t i = 0; i < q.size(); ++i) v.push_back(std::sqrt(q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i]));
    return v;
  };
  for (float v : speeds({})) EXPECT_EQ(v, 0.0f);
  const std::vector<float> loud = speeds({0.0f, 0.0f, 0.0f, 0.5f});
  ASSERT_FALSE(loud.empty());
  for (float v : loud) EXPECT_NEAR(v, 1.5f, 1e-4f) << "spray 0 + 0.5 × 3 m/s";

  // Blowing while drawing: the blow level widens the brush (size 0.03 + 1 × 0.2 m).
  const auto spread = [&](float level) {
    Sketch s = make_sketch(small_volume(), p);
    if (level > 0) {
      EXPECT_TRUE(s.apply(blow(0.0, level)).ok());
    }
    apply_all(s, stroke(0.0, -0.3f, 0.3f));
    const Particles& q = s.engine().particles();
    float ymax = 0;
    for (std::size_t i = 0; i < q.size(); ++i) ymax = std::max(ymax, std::fabs(q.y[i] - 1.0f));
    return ymax;
  };
  EXPECT_LE(spread(0.0f), 0.015f + 1e-5f);
  EXPECT_GT(spread(1.0f), 0.05f);
}

TEST(Colour, HsvRoundTripsEveryEightBitColourOfAGridAndTurnsHue) {
  for (int r = 0; r < 256; r += 15)
    for (int g = 0; g < 256; g += 15)
      for (int b = 0; b < 256; b += 15) {
        const Rgba8 c{std::uint8_t(r), std::uint8_t(g), std::uint8_t(b), 77};
        EXPECT_EQ(from_hsv(to_hsv(c), 77), c);
      }
  EXPECT_EQ(adjust({255, 0, 0, 200}, {120.0f, 0.0f, 0.0f}), (Rgba8{0, 255, 0, 200}));
  EXPECT_EQ(adjust({255, 0, 0, 200}, {-120.0f, 0.0f, 0.0f}), (Rgba8{0, 0, 255, 200}));
  EXPECT_EQ(adjust({200, 100, 50, 255}, {0.0f, -1.0f, 0.0f}), (Rgba8{200, 200, 200, 255})) << "grey";
  EXPECT_EQ(adjust({200, 100, 50, 255}, {0.0f, 0.0f, -1.0f}), (Rgba8{0, 0, 0, 255})) << "black";
  EXPECT_EQ(towards({0, 100, 200, 9}, {200, 100, 0, 255}, 0.5f), (Rgba8{100, 100, 100, 9}));
}

/// A sketch with one stroke drawn in blue (the default brush), then the brush turned red.
Sketch blue_stroke_red_brush() {
  Sketch s = make_sketch();
  for (const Command& c : stroke(0.0, -0.4f, 0.4f)) EXPECT_TRUE(s.apply(c).ok());
  for (const char* ch : {"brush_color_r", "brush_color_g", "brush_color_b"})
    EXPECT_TRUE(s.apply(set_param(0.5, ch, ch[12] == 'r' ? 1.0f : 0.0f)).ok());
  return s;
}

TEST(Colour, RecolourChangesTheColoursInsideTheBrushSphereOnly) {
  Sketch s = blue_stroke_red_brush();
  const Particles before = s.engine().particles();
  ASSERT_GT(before.size(), 1000u);
  Command c = on_off(0.5, CommandKind::kRecolor, true);
  c.position = {0.0f, 1.0f, 0.0f}, c.value = 1.0f;
  ASSERT_TRUE(s.apply(c).ok());
  EXPECT_TRUE(s.tools().recolor);
  const float r = 0.5f * s.settings().brush.size;
  const Particles& after = s.engine().particles();
  std::size_t inside = 0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const Vec3 d{after.x[i], after.y[i] - 1.0f, after.z[i]};
    const Rgba8 old = Rgba8::unpack(before.rgba[i]), now = Rgba8::unpack(after.rgba[i]);
    if (flowsculpt::core::dot(d, d) <= r * r) {
      ++inside;
      EXPECT_EQ(now, (Rgba8{255, 0, 0, old.a})) << i;
    } else {
      EXPECT_EQ(now, old) << "outside the sphere: untouched, particle " << i;
    }
  }
  EXPECT_GT(inside, 10u);
  // Half strength: half way, per channel.
  Sketch h = blue_stroke_red_brush();
  c.value = 0.5f;
  ASSERT_TRUE(h.apply(c).ok());
  for (std::size_t i = 0; i < after.size(); ++i) {
    const Vec3 d{after.x[i], after.y[i] - 1.0f, after.z[i]};
    if (flowsculpt::core::dot(d, d) <= r * r) {
      EXPECT_EQ(Rgba8::unpack(h.engine().particles().rgba[i]), towards(Rgba8::unpack(before.rgba[i]), {255, 0, 0, 255}, 0.5f));
    }
  }
  Command bad = c;
  bad.value = 1.5f;
  EXPECT_FALSE(h.apply(bad).ok());
}

TEST(Colour, HueShiftIsUndoneBitForBitByTheHistory) {
  Sketch s = make_sketch();
  flowsculpt::session::History<Sketch> history(s, {.tick = double(s.step_seconds())});
  for (const Command& c : stroke(0.0, -0.4f, 0.4f)) ASSERT_TRUE(history.record(c).ok());
  history.advance_to(1.0);
  const std::vector<std::uint32_t> rgba = s.engine().particles().rgba;
  const std::uint64_t hash = s.state_hash();
  Command adjust = flowsculpt::test::command(1.0, CommandKind::kAdjustColor);
  adjust.hsb = {77.0f, 0.3f, -0.2f};
  ASSERT_TRUE(history.record(adjust).ok());
  ASSERT_NE(s.engine().particles().rgba, rgba) << "the hue turned";
  history.advance_to(1.5);
  ASSERT_TRUE(history.undo().ok());
  EXPECT_EQ(s.engine().particles().rgba, rgba) << "Ctrl+Z: every colour back, bit for bit";
  EXPECT_EQ(s.state_hash(), hash);
  ASSERT_TRUE(history.redo().ok());
  EXPECT_NE(s.engine().particles().rgba, rgba);
}

TEST(Colour, ARecolourDragIsOneActionAndASliderDragOnOneCellIsOne) {
  Sketch s = blue_stroke_red_brush();
  flowsculpt::session::History<Sketch> history(s, {.tick = double(s.step_seconds())});
  for (int k = 0; k < 5; ++k) {
    Command c = on_off(0.6 + 0.01 * k, CommandKind::kRecolor, true);
    c.position = {-0.2f + 0.1f * float(k), 1.0f, 0.0f}, c.value = 0.3f;
    ASSERT_TRUE(history.record(c).ok());
  }
  ASSERT_TRUE(history.record(on_off(0.7, CommandKind::kRecolor, false)).ok());
  for (float v : {0.01f, 0.02f, 0.03f}) ASSERT_TRUE(history.record(modulate(0.8, "velocity_to_size", v)).ok());
  ASSERT_TRUE(history.record(modulate(0.8, "pressure_to_size", 0.01f)).ok());
  EXPECT_EQ(history.action_count(), 3u);
}

}  // namespace
