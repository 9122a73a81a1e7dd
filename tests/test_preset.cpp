// Presets (seed 001 §4.6; sketch3d/preset, io/preset_json): the shipped presets load and are
// written canonically, save → load gives back every field, and a bad file gives one line
// `FILE:LINE:COL: FIELD: what` that points at the right line, column and field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/preset_json.hpp"
#include "sketch3d/brush.hpp"
#include "sketch3d/preset.hpp"
#include "support/files.hpp"
#include "support/sketch.hpp"
#include "support/text.hpp"

namespace fs = std::filesystem;
using flowsculpt::core::Rgba8;
using namespace flowsculpt::sketch3d;
using flowsculpt::core::SplitMix64;
using namespace flowsculpt::io;
using flowsculpt::test::read_text;

namespace {

/// A preset with every field away from its default.
Preset full_preset() {
  Preset p;
  p.description = "Everything set — with UTF-8 and \"quotes\" \\ backslash";
  p.brush.size = 0.0437f;
  p.brush.color = {12, 200, 99, 170};
  p.brush.damping = 0.333f;
  p.brush.density = 27.5f;
  p.brush.spray_speed = 0.75f;
  p.brush.max_stroke_speed = 3.1f;
  p.brush.modulations = {
      {ModSource::kJoystickX, ModTarget::kSize, 0.9f, 0.021f, {255, 255, 255, 255}},
      {ModSource::kJoystickY, ModTarget::kDensity, 0.1f, -7.25f, {255, 255, 255, 255}},
      {ModSource::kVelocity, ModTarget::kColor, 0.6f, 0.0f, {1, 2, 3, 4}},
      {ModSource::kPressure, ModTarget::kBlowStrength, 1.0f, 2.5f, {255, 255, 255, 255}},
  };
  p.fluid = {0.71f, 0.2f, 1.7f, true, 12.5f};
  p.tools = {0.14f, 2.2f, 1.3f, 0.4f, 0.05f};
  return p;
}

const char* const kShipped[] = {"water", "honey", "smoke", "ink", "marbling"};

TEST(Preset, ShippedPresetsLoadAndAreWrittenCanonically) {
  for (const char* name : kShipped) {
    const fs::path path =
        fs::path(FLOWSCULPT_SOURCE_DIR) / "presets" / (std::string(name) + ".json");
    const auto r = load_preset(path.string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Preset& p = r.value();
    EXPECT_FALSE(p.description.empty()) << name;
    EXPECT_TRUE(validate(p).ok()) << name;
    // The file is exactly what save_preset would write (so editing by hand and by program
    // agree), and loads back to the same value.
    EXPECT_EQ(preset_to_json(p), read_text(path)) << name;
  }
}

TEST(Preset, ShippedPresetsDiffer) {
  std::vector<Preset> all;
  for (const char* name : kShipped) {
    const auto r = load_preset(std::string(FLOWSCULPT_SOURCE_DIR) + "/presets/" + name + ".json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    all.push_back(r.value());
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_NE(all[i], all[j]) << kShipped[i] << " vs " << kShipped[j];
    }
  }
  // Honey is the viscous one, water and smoke the thin ones (seed 001 §4.2 "water ... honey").
  EXPECT_GT(all[1].brush.damping, 0.8f);
  EXPECT_LT(all[0].brush.damping, 0.1f);
  EXPECT_FALSE(all[2].fluid.settling);
}

TEST(Preset, SaveThenLoadGivesBackEveryField) {
  const fs::path dir = flowsculpt::test::fresh_temp_dir("preset_roundtrip");
  const Preset p = full_preset();
  const std::string path = (dir / "mine.json").string();
  ASSERT_TRUE(save_preset(path, p).ok());
  const auto r = load_preset(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value(), p);
  // Saving over it again is atomic: no temporary files are left next to it.
  ASSERT_TRUE(save_preset(path, Preset{}).ok());
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  EXPECT_EQ(load_preset(path).value(), Preset{});
  fs::remove_all(dir);
}

TEST(Preset, RandomPresetsRoundTripExactly) {
  SplitMix64 rng(2024);
  const auto in = [&](float lo, float hi) { return lo + (hi - lo) * rng.uniform(); };
  for (int trial = 0; trial < 300; ++trial) {
    Preset p;
    p.description = "trial " + std::to_string(trial);
    for (const FloatParam& fp : float_params()) {
      float v = fp.kind == flowsculpt::core::ParamKind::kToggle ? float(rng.next() & 1) : in(fp.lo, fp.hi);
      if (fp.lo_open && v == fp.lo) v = fp.hi;
      fp.set(p, v);
    }
    p.brush.color = {std::uint8_t(rng.next()), std::uint8_t(rng.next()), std::uint8_t(rng.next()),
                     std::uint8_t(rng.next())};
    p.fluid.settling = rng.next() & 1;
    const int n = int(rng.next() % (kMaxModulations + 1));
    for (int k = 0; k < n; ++k) {
      Modulation m;
      m.source = kAllModSources[rng.next() % kAllModSources.size()];
      m.target = kAllModTargets[rng.next() % kAllModTargets.size()];
      m.weight = rng.uniform();
      if (m.target == ModTarget::kColor) {
        m.color = {std::uint8_t(rng.next()), std::uint8_t(rng.next()), std::uint8_t(rng.next()),
                   std::uint8_t(rng.next())};
      } else {
        m.offset = in(-1.0f, 1.0f);
      }
      p.brush.modulations.push_back(m);
    }
    ASSERT_TRUE(validate(p).ok()) << validate(p).error().message;
    const auto r = parse_preset(preset_to_json(p), "mem.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r.value(), p) << preset_to_json(p);
  }
}

TEST(Preset, MissingKeysTakeTheDefaults) {
  auto r = parse_preset("{}", "empty.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value(), Preset{});
  r = parse_preset(R"({"brush": {"size": 0.05, "color": [1, 2, 3]}, "fluid": {"settling": true}})",
                   "partial.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  Preset want;
  want.brush.size = 0.05f;
  want.brush.color = {1, 2, 3, 255};
  want.fluid.settling = true;
  EXPECT_EQ(r.value(), want);
  // Colour channels are whole numbers however written, as in scene files (core::json::color).
  r = parse_preset(R"({"brush": {"color": [255.0, 0, 2e0]}})", "whole.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().brush.color, (Rgba8{255, 0, 2, 255}));
  // A UTF-8 byte order mark is accepted; escaped keys are the same keys.
  r = parse_preset("\xEF\xBB\xBF{\"br\\u0075sh\": {\"density\": 33}}", "bom.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().brush.density, 33.0f);
}

struct BadCase {
  const char* text;
  const char* message;  ///< the whole expected error
};

TEST(Preset, BadFilesGiveOneLineNamingFileLineAndField) {
  const BadCase cases[] = {
      // unknown keys (at the key), with a suggestion for a near miss
      {"{\n  \"brush\": {\n    \"colour\": \"#ffffff\"\n  }\n}",
       "bad.json:3:5: brush.colour: unknown key (did you mean \"color\"?)"},
      {"{\"brush\": {\"spray\": 1}}",
       "bad.json:1:12: brush.spray: unknown key (expected one of \"size\", \"color\", "
       "\"viscosity\", \"density\", \"spray_speed\", \"max_stroke_speed\", \"modulations\")"},
      {"{\"description\": \"x\",\n \"paint\": 1}",
       "bad.json:2:2: paint: unknown key (expected one of \"version\", \"description\", "
       "\"brush\", \"fluid\", \"tools\")"},
      // columns count code points, not bytes
      {"{\"description\": \"h\xC3\xA9 \xE2\x80\x94 \xC3\xA9\", \"brush\": {\"size\": 2}}",
       "bad.json:1:45: brush.size: must be in (0, 1] m, got 2"},
      {"{\"description\": \"h\\u00e9 \\u2014\", \"brush\": {\"size\": 2}}",
       "bad.json:1:53: brush.size: must be in (0, 1] m, got 2"},
      // wrong types (at the value)
      {"{\n  \"brush\": {\"size\": \"big\"}\n}",
       "bad.json:2:21: brush.size: wrong type: got a string (expected a number in (0, 1] m)"},
      {"{\"fluid\": {\n\"settling\": 1}}",
       "bad.json:2:13: fluid.settling: wrong type: got a number (expected true or false)"},
      {"{\"tools\": [1, 2]}",
       "bad.json:1:11: tools: wrong type: got an array (expected an object {\"hand_radius\": ..., "
       "...})"},
      {"[1, 2]",
       "bad.json:1:1: top level: wrong type: got an array (expected an object {\"description\": "
       "..., \"brush\": {...}, \"fluid\": {...}, \"tools\": {...}})"},
      {"{\"description\": 5}",
       "bad.json:1:17: description: wrong type: got a number (expected one line of text)"},
      // ranges
      {"{\n\n  \"brush\": {\n    \"size\": 3\n  }\n}",
       "bad.json:4:13: brush.size: must be in (0, 1] m, got 3"},
      {"{\"brush\": {\"size\": 0}}", "bad.json:1:20: brush.size: must be in (0, 1] m, got 0"},
      {"{\"brush\": {\"size\": 1e-50}}",
       "bad.json:1:20: brush.size: must be in (0, 1] m, got 1e-50 (0 in single precision)"},
      {"{\"brush\": {\"size\": 1e400}}",
       "bad.json:1:20: brush.size: number 1e400 is too large (expected a number in (0, 1] m)"},
      {"{\"brush\": {\"density\": true}}",
       "bad.json:1:23: brush.density: wrong type: got a boolean (expected a number in [0, 200] "
       "(particles/m)^(1/3))"},
      {"{\"brush\": {\"modulations\": [{\"source\": \"velocity\", \"target\": \"size\", "
       "\"color\": \"#ffffff\"}]}}",
       "bad.json:1:78: brush.modulations[0].color: only the \"color\" target takes a colour "
       "(\"size\" takes an \"offset\")"},
      {"{\"fluid\": {\"turbulence\": -0.5}}",
       "bad.json:1:26: fluid.turbulence: must be in [0, 1], got -0.5"},
      {"{\"tools\": {\"blow_range\": 1e9}}",
       "bad.json:1:26: tools.blow_range: must be in (0, 5] m, got 1e9"},
      // colours
      {"{\"brush\": {\"color\": \"#12345\"}}",
       "bad.json:1:21: brush.color: invalid colour \"#12345\" (expected \"#rrggbb\" or "
       "\"#rrggbbaa\" in hex)"},
      {"{\"brush\": {\"color\": [1, 2, 300]}}",
       "bad.json:1:28: brush.color[2]: must be in [0, 255], got 300"},
      {"{\"brush\": {\"color\": [1, 2.5, 3]}}",
       "bad.json:1:25: brush.color[1]: must be a whole number, got 2.5"},
      {"{\"brush\": {\"color\": [1, 2]}}",
       "bad.json:1:21: brush.color: must have 3 or 4 numbers, got 2 (expected [r, g, b] or "
       "[r, g, b, a] in 0..255)"},
      // modulations
      {"{\"brush\": {\"modulations\": [\n  {\"source\": \"velocity\", \"target\": \"size\", "
       "\"offset\": 0.01},\n  {\"source\": \"tilt\", \"target\": \"size\", \"offset\": 0.01}\n]}}",
       "bad.json:3:14: brush.modulations[1].source: unknown value \"tilt\" (expected one of "
       "joystick_x, joystick_y, velocity, pressure, blow, mic_level, mic_low, mic_mid, mic_high)"},
      {"{\"brush\": {\"modulations\": [\n  {\"source\": \"velocity\",\n   \"target\": "
       "\"size\"}\n]}}",
       "bad.json:2:3: brush.modulations[0].offset: missing required key for the \"size\" target "
       "(expected the offset A_m of eq. 5)"},
      {"{\"brush\": {\"modulations\": [{\"source\": \"velocity\", \"target\": \"color\"}]}}",
       "bad.json:1:28: brush.modulations[0].color: missing required key for the \"color\" "
       "target (expected \"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / [r, g, b, a] in 0..255)"},
      {"{\"brush\": {\"modulations\": [{\"source\": \"velocity\", \"target\": \"color\", "
       "\"color\": \"#fff000\", \"offset\": 1}]}}",
       "bad.json:1:100: brush.modulations[0].offset: not used by the \"color\" target (it takes "
       "a target \"color\")"},
      {"{\"brush\": {\"modulations\": [{\"source\": \"velocity\", \"target\": \"size\", "
       "\"offset\": 0.01,\n \"weight\": 1.5}]}}",
       "bad.json:2:12: brush.modulations[0].weight: must be in [0, 1], got 1.5"},
      {"{\"brush\": {\"modulations\": [{\"target\": \"size\", \"offset\": 0.01}]}}",
       "bad.json:1:28: brush.modulations[0].source: missing required key (expected one of "
       "joystick_x, joystick_y, velocity, pressure, blow, mic_level, mic_low, mic_mid, mic_high)"},
      {"{\"brush\": {\"modulations\": [{\"source\": \"pressure\", \"target\": \"density\", "
       "\"offset\": 500}]}}",
       "bad.json:1:82: brush.modulations[0].offset: must be in [-200, 200] (particles/m)^(1/3), "
       "got 500"},
      {"{\"brush\": {\"modulations\": [1]}}",
       "bad.json:1:28: brush.modulations[0]: wrong type: got a number (expected an object "
       "{\"source\": ..., \"target\": ..., \"weight\": ..., \"offset\" or \"color\": ...})"},
      // duplicates (at the second key), version, description
      {"{\"brush\": {\"size\": 0.02,\n \"size\": 0.03}}",
       "bad.json:2:2: brush.size: duplicate key (each key may appear only once)"},
      {"{\"version\": 2}",
       "bad.json:1:13: version: unsupported format version 2 (this program reads 1)"},
      {"{\"version\": 1.0}",
       "bad.json:1:13: version: wrong type: got a number (expected the integer 1)"},
      {"{\"description\": \"two\\nlines\"}",
       "bad.json:1:17: description: must be one line of text (no control characters)"},
      // syntax (at the offending character)
      {"{\n  \"brush\": {\"size\": 0.02,}\n}",
       "bad.json:2:26: syntax error: trailing comma before '}' (expected another key)"},
      {"{\n  // a comment\n  \"brush\": {}\n}",
       "bad.json:2:3: syntax error: comments are not allowed in JSON"},
      {"", "bad.json:1:1: syntax error: the file is empty (expected a JSON object)"},
      {"{\"description\": \"\xFF\"}",
       "bad.json:1:18: syntax error: invalid UTF-8 byte in a string (expected UTF-8 text)"},
  };
  for (const BadCase& c : cases) {
    const auto r = parse_preset(c.text, "bad.json");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().message, c.message) << c.text;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
}

TEST(Preset, TooManyModulationsAndTooDeepAreRefused) {
  std::string text = "{\"brush\": {\"modulations\": [";
  for (std::size_t k = 0; k <= kMaxModulations; ++k) {
    text +=
        std::string(k ? ", " : "") + R"({"source": "velocity", "target": "size", "offset": 0.01})";
  }
  text += "]}}";
  auto r = parse_preset(text, "many.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "many.json:1:27: brush.modulations: at most 16 modulations, got 17");

  std::string deep = "{\"brush\": ";
  for (int k = 0; k < 40; ++k) deep += "[";
  for (int k = 0; k < 40; ++k) deep += "]";
  deep += "}";
  r = parse_preset(deep, "deep.json");
  ASSERT_FALSE(r.ok());
  // The 33rd level: the top-level object and 32 arrays fit.
  EXPECT_EQ(r.error().message, "deep.json:1:42: syntax error: nesting deeper than 32 levels");
}

TEST(Preset, MissingFileAndInvalidSave) {
  flowsculpt::test::expect_missing_file_and_folder_refused(load_preset, "preset_missing");

  const fs::path dir = flowsculpt::test::fresh_temp_dir("preset_invalid");
  const std::string path = (dir / "keep.json").string();
  ASSERT_TRUE(save_preset(path, full_preset()).ok());
  const std::string before = read_text(path);
  Preset bad;
  bad.brush.size = std::numeric_limits<float>::quiet_NaN();
  const auto st = save_preset(path, bad);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message,
            path + ": cannot save preset: brush.size: must be in (0, 1] m, got nan");
  EXPECT_EQ(read_text(path), before);  // the old file is untouched
  bad = Preset{};
  bad.brush.modulations.push_back({ModSource::kVelocity, ModTarget::kColor, 0.5f, 1.0f, {}});
  EXPECT_FALSE(save_preset(path, bad).ok());
  fs::remove_all(dir);
}

TEST(Preset, BlowStrengthIsModulatedLikeEq5) {
  Preset p;
  p.tools.blow_strength = 2.0f;
  p.brush.modulations = {{ModSource::kJoystickX, ModTarget::kBlowStrength, 0.5f, 3.0f, {}},
                         {ModSource::kJoystickX, ModTarget::kSize, 1.0f, 0.5f, {}}};
  EXPECT_EQ(modulated_blow_strength(p, SourceValues{1.0f, 0, 0, 0}), 3.5f);
  EXPECT_EQ(modulated_blow_strength(p, SourceValues{-0.5f, 0, 0, 0}), 1.25f);
  p.tools.blow_strength = 0.5f;
  EXPECT_EQ(modulated_blow_strength(p, SourceValues{-1.0f, 0, 0, 0}), 0.0f);  // clamped at 0
}

TEST(Preset, PresetDrivesTheBrush) {
  const auto r = load_preset(std::string(FLOWSCULPT_SOURCE_DIR) + "/presets/honey.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  Brush brush(r.value().brush, 1);
  const std::vector<ParticleInit> out = flowsculpt::test::straight_stroke(brush, 0.1, {0.1f, 0, 0});
  EXPECT_EQ(out.size(), 2700u);  // 30³ · 0.1 m
  for (const ParticleInit& p : out) EXPECT_EQ(p.damping, 0.9f);
}

}  // namespace

namespace {

// The fuzz corpus doubles as a test: ok_*.json load, every other seed fails in one line.
TEST(Preset, FuzzCorpus) {
  EXPECT_GE(flowsculpt::test::expect_corpus_verdicts("corpus_presets", load_preset), 8);
}

}  // namespace
