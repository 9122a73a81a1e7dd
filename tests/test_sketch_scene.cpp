// Sketch scene files (io/sketch_scene): every field read, defaults, exact round trips (also of
// random files), one-line errors at the right line:col in the same spelling as the 2D scene
// files, and telling sketch scenes from 2D scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "support/files.hpp"
#include "support/text.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt::core;
using namespace flowsculpt::io;
using namespace flowsculpt::test;

namespace {

// Every key, none at its default value.
constexpr const char* kFull = R"({
  "name": "swirl of coloured strokes settling",
  "sketch": {
    "volume": {"min": [-2, -0.5, -1.5], "max": [2, 3, 1.25]},
    "cell_size": 0.05,
    "capacity": 123456,
    "seed": 9007199254740992,
    "preset": "ink-2_b",
    "commands": "strokes/sketch-swirl.jsonl"
  },
  "view": {
    "target": [0.25, 1.5, -0.5],
    "yaw": -30,
    "pitch": 45.5,
    "distance": 3.25,
    "fov": 60,
    "orbit": -12.5,
    "size": [640, 480],
    "fps": 24,
    "background": "#10203040",
    "exposure": 1.75,
    "diameter": 0.02,
    "style": "lit",
    "fog": {"density": 0.75, "start": -0.5, "color": "#0a0b0c"},
    "ground": {"on": true, "grid": false, "spacing": 0.5, "shadow": 0.25}
  },
  "duration": 12.5
}
)";

// Parses text that must fail; returns the message after checking it is one non-empty line
// that starts with the file name.
std::string error_of(const std::string& text, const std::string& name = "scenes/s.json") {
  return flowsculpt::test::one_line_error(parse_sketch_scene(text, name), text, name);
}

// Every field alike; a failure shows both files as the writer spells them.
void expect_same(const SketchSceneFile& a, const SketchSceneFile& b) {
  EXPECT_TRUE(a == b) << to_json(a) << "path " << a.path << "\n--- vs ---\n"
                      << to_json(b) << "path " << b.path;
}

}  // namespace

TEST(SketchScene, FullFileParsesEveryField) {
  auto r = parse_sketch_scene(kFull, "scenes/full.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SketchSceneFile& f = r.value();
  EXPECT_EQ(f.path, "scenes/full.json");
  EXPECT_EQ(f.name, "swirl of coloured strokes settling");
  EXPECT_EQ(f.volume, (Box3{{-2.0f, -0.5f, -1.5f}, {2.0f, 3.0f, 1.25f}}));
  EXPECT_EQ(f.cell_size, 0.05f);
  EXPECT_EQ(f.capacity, 123456u);
  EXPECT_EQ(f.seed, std::uint64_t{1} << 53);
  EXPECT_EQ(f.preset, "ink-2_b");
  EXPECT_EQ(f.commands, "strokes/sketch-swirl.jsonl");
  EXPECT_EQ(f.view.target, (Vec3{0.25f, 1.5f, -0.5f}));
  EXPECT_EQ(f.view.yaw_deg, -30.0f);
  EXPECT_EQ(f.view.pitch_deg, 45.5f);
  EXPECT_EQ(f.view.distance, 3.25f);
  EXPECT_EQ(f.view.fov_deg, 60.0f);
  EXPECT_EQ(f.view.orbit_deg_per_s, -12.5f);
  EXPECT_EQ(f.view.pixels_w, 640);
  EXPECT_EQ(f.view.pixels_h, 480);
  EXPECT_EQ(f.view.fps, 24.0f);
  EXPECT_EQ(f.view.background, (Rgba8{0x10, 0x20, 0x30, 0x40}));
  EXPECT_EQ(f.view.exposure, 1.75f);
  EXPECT_EQ(f.view.diameter, 0.02f);
  EXPECT_EQ(f.view.style, flowsculpt::core::SketchStyle::kLit);
  EXPECT_EQ(f.view.fog.density, 0.75f);
  EXPECT_EQ(f.view.fog.start, -0.5f);
  EXPECT_TRUE(f.view.fog.has_color);
  EXPECT_EQ(f.view.fog.color, (Rgba8{10, 11, 12, 255}));
  EXPECT_TRUE(f.view.ground.on);
  EXPECT_FALSE(f.view.ground.grid);
  EXPECT_EQ(f.view.ground.spacing, 0.5f);
  EXPECT_EQ(f.view.ground.shadow, 0.25f);
  EXPECT_EQ(f.duration, 12.5f);
}

#ifdef FLOWSCULPT_SOURCE_DIR
// The example of docs/scene-format.md is a valid file with the values it shows.
TEST(SketchScene, DocumentedExampleParses) {
  const std::string doc = read_text(fs::path(FLOWSCULPT_SOURCE_DIR) / "docs" / "scene-format.md");
  const std::size_t section = doc.find("## Sketch scenes (3D, seed 001)");
  ASSERT_NE(section, std::string::npos);
  const std::size_t open = doc.find("```json\n", section);
  ASSERT_NE(open, std::string::npos);
  const std::size_t start = open + 8;
  const std::size_t end = doc.find("```", start);
  ASSERT_NE(end, std::string::npos);
  const std::string example = doc.substr(start, end - start);
  EXPECT_TRUE(is_sketch_scene_text(example));
  auto r = parse_sketch_scene(example, "doc.json");
  ASSERT_TRUE(r.ok()) << r.error().message << "\n" << example;
  const SketchSceneFile& f = r.value();
  EXPECT_EQ(f.name, "swirl of coloured strokes settling");
  EXPECT_EQ(f.volume, (Box3{{-1, 0, -1}, {1, 2, 1}}));
  EXPECT_EQ(f.cell_size, 0.1f);
  EXPECT_EQ(f.capacity, 2'000'000u);
  EXPECT_EQ(f.seed, 1u);
  EXPECT_EQ(f.preset, "ink");
  EXPECT_EQ(f.commands, "sketch-swirl.jsonl");
  EXPECT_EQ(f.view.target, (Vec3{0, 1, 0}));
  EXPECT_EQ(f.view.yaw_deg, 20.0f);
  EXPECT_EQ(f.view.pitch_deg, 15.0f);
  EXPECT_EQ(f.view.distance, 2.5f);
  EXPECT_EQ(f.view.fov_deg, 50.0f);
  EXPECT_EQ(f.view.orbit_deg_per_s, 10.0f);
  EXPECT_EQ(f.view.pixels_w, 960);
  EXPECT_EQ(f.view.pixels_h, 960);
  EXPECT_EQ(f.view.fps, 30.0f);
  EXPECT_EQ(f.view.background, (Rgba8{192, 192, 192, 255}));
  EXPECT_EQ(f.view.exposure, 0.5f);
  EXPECT_EQ(f.view.diameter, 0.01f);
  EXPECT_EQ(f.view.style, flowsculpt::core::SketchStyle::kLit);
  EXPECT_EQ(f.view.fog.density, 0.5f);
  EXPECT_FALSE(f.view.fog.has_color);
  EXPECT_TRUE(f.view.ground.on);
  EXPECT_TRUE(f.view.ground.grid);
  EXPECT_EQ(f.duration, 8.0f);
}
#endif

TEST(SketchScene, MissingKeysTakeTheDefaults) {
  SketchSceneFile defaults;
  defaults.path = "min.json";
  auto r = parse_sketch_scene("{\"sketch\": {}}", "min.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_same(defaults, r.value());
  EXPECT_EQ(r.value().preset, "");
  EXPECT_EQ(r.value().commands, "");
  EXPECT_EQ(r.value().volume, (Box3{{-1, 0, -1}, {1, 2, 1}}));
  EXPECT_EQ(r.value().view.background, (Rgba8{192, 192, 192, 255}));
  EXPECT_EQ(r.value().view.style, flowsculpt::core::SketchStyle::kGlow);
  EXPECT_EQ(r.value().view.fog.density, 0.0f);
  EXPECT_FALSE(r.value().view.ground.on);

  // null preset and commands are the same as leaving them out; an empty view is all defaults.
  auto n = parse_sketch_scene("{\"sketch\": {\"preset\": null, \"commands\": null}, \"view\": {}}",
                              "min.json");
  ASSERT_TRUE(n.ok()) << n.error().message;
  expect_same(defaults, n.value());

  // Some keys given: only those change.
  auto some = parse_sketch_scene(
      "{\"sketch\": {\"seed\": 7}, \"view\": {\"yaw\": 90, \"compositing\": \"additive\"}}",
      "min.json");
  ASSERT_TRUE(some.ok()) << some.error().message;
  SketchSceneFile expected = defaults;
  expected.seed = 7;
  expected.view.yaw_deg = 90.0f;
  expect_same(expected, some.value());
}

TEST(SketchScene, WholeNumbersAreReadExactly) {
  const auto seed_of = [](const std::string& text) -> std::uint64_t {
    auto r = parse_sketch_scene("{\"sketch\": {\"seed\": " + text + "}}", "n.json");
    EXPECT_TRUE(r.ok()) << text << ": " << r.error().message;
    return r.ok() ? r.value().seed : ~std::uint64_t{0};
  };
  EXPECT_EQ(seed_of("0"), 0u);
  EXPECT_EQ(seed_of("-0"), 0u);
  EXPECT_EQ(seed_of("7.0"), 7u);
  EXPECT_EQ(seed_of("1e3"), 1000u);
  EXPECT_EQ(seed_of("1.5e1"), 15u);
  EXPECT_EQ(seed_of("200e-2"), 2u);
  EXPECT_EQ(seed_of("9007199254740991"), (std::uint64_t{1} << 53) - 1);
  EXPECT_EQ(seed_of("9007199254740992"), std::uint64_t{1} << 53);
  EXPECT_EQ(seed_of("9.007199254740992e15"), std::uint64_t{1} << 53);
  EXPECT_EQ(seed_of("4294967297"), 4294967297u);

  auto cap = parse_sketch_scene("{\"sketch\": {\"capacity\": 5e7}}", "n.json");
  ASSERT_TRUE(cap.ok()) << cap.error().message;
  EXPECT_EQ(cap.value().capacity, 50'000'000u);
}

TEST(SketchScene, RoundTripOfAParsedFile) {
  auto a = parse_sketch_scene(kFull, "rt.json");
  ASSERT_TRUE(a.ok()) << a.error().message;
  const std::string text = to_json(a.value());
  EXPECT_TRUE(is_sketch_scene_text(text));
  auto b = parse_sketch_scene(text, "rt.json");
  ASSERT_TRUE(b.ok()) << b.error().message << "\n" << text;
  expect_same(a.value(), b.value());
  EXPECT_EQ(to_json(b.value()), text);  // writing is a fixed point

  // Defaults write every key too, with null for no preset and no commands.
  SketchSceneFile d;
  const std::string dt = to_json(d);
  for (const char* key : {"\"name\"",
                          "\"volume\"",
                          "\"cell_size\"",
                          "\"capacity\"",
                          "\"seed\"",
                          "\"preset\": null",
                          "\"commands\": null",
                          "\"target\"",
                          "\"yaw\"",
                          "\"pitch\"",
                          "\"distance\"",
                          "\"fov\"",
                          "\"orbit\"",
                          "\"size\"",
                          "\"fps\"",
                          "\"background\": \"#c0c0c0\"",
                          "\"exposure\"",
                          "\"diameter\"",
                          "\"style\": \"glow\"",
                          "\"fog\": {\"density\": 0, \"start\": -1, \"color\": null}",
                          "\"ground\": {\"on\": false, \"grid\": true, \"spacing\": 0.25, "
                          "\"shadow\": 0.6}",
                          "\"duration\""}) {
    EXPECT_NE(dt.find(key), std::string::npos) << key << "\n" << dt;
  }
  auto db = parse_sketch_scene(dt, "");
  ASSERT_TRUE(db.ok()) << db.error().message << "\n" << dt;
  expect_same(d, db.value());
}

TEST(SketchScene, RoundTripIsExactForAwkwardValues) {
  SketchSceneFile f;
  f.path = "code.json";
  f.name = "quote \" backslash \\ tab \t newline \n nul " + std::string(1, '\0') +
           " unicode \xC3\xA9\xF0\x9F\x8C\x8A";
  f.volume = {{-10000.0f, -1.0f / 3.0f, 0.1f}, {10000.0f, 3.1415927f, 0.10000001f}};
  f.cell_size = 10.0f;
  f.capacity = 50'000'000;
  f.seed = 0;
  f.preset = std::string(64, 'z');
  f.commands = "/abs/path with spaces/\xC3\xA9t\xC3\xA9 \"quoted\".jsonl";
  f.view.target = {1e-7f, -9.80665f, 10000.0f};
  f.view.yaw_deg = -360.0f;
  f.view.pitch_deg = 89.0f;
  f.view.distance = 1e-30f;
  f.view.fov_deg = 150.0f;
  f.view.orbit_deg_per_s = 360.0f;
  f.view.pixels_w = 8192;
  f.view.pixels_h = 16;
  f.view.fps = 23.976f;
  f.view.background = {0, 0, 0, 0};
  f.view.exposure = 1000.0f;
  f.view.diameter = 1.1754944e-38f;  // the smallest normal float
  f.view.style = flowsculpt::core::SketchStyle::kLit;
  f.view.fog = {.density = 100.0f, .start = -10000.0f, .has_color = true, .color = {1, 2, 3, 4}};
  f.view.ground = {.on = false, .grid = false, .spacing = 1000.0f, .shadow = 0.0f};
  f.duration = 3600.0f;
  const std::string text = to_json(f);
  auto r = parse_sketch_scene(text, "code.json");
  ASSERT_TRUE(r.ok()) << r.error().message << "\n" << text;
  expect_same(f, r.value());
  EXPECT_EQ(to_json(r.value()), text);
}

TEST(SketchScene, RandomFilesRoundTripExactly) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto in = [&](float lo, float hi) { return std::clamp(lo + (hi - lo) * u(rng), lo, hi); };
  const std::string first = "abcdefghijklmnopqrstuvwxyz_";
  const std::string rest = first + "0123456789-";
  for (int i = 0; i < 500; ++i) {
    SketchSceneFile f;
    f.path = "rand" + std::to_string(i) + ".json";
    for (int k = int(rng() % 12); k > 0; --k) {
      f.name += char(0x20 + rng() % 95);
    }
    const Vec3 lo{in(-100.0f, 0.0f), in(-100.0f, 0.0f), in(-100.0f, 0.0f)};
    f.volume = {lo, {lo.x + in(0.01f, 50.0f), lo.y + in(0.01f, 50.0f), lo.z + in(0.01f, 50.0f)}};
    f.cell_size = in(1e-4f, 10.0f);
    f.capacity = 1 + std::uint32_t(rng() % 50'000'000);
    f.seed = rng() % ((std::uint64_t{1} << 53) + 1);
    if (rng() % 3 != 0) {
      f.preset = first[rng() % first.size()];
      for (int k = int(rng() % 63); k > 0; --k) {
        f.preset += rest[rng() % rest.size()];
      }
    }
    if (rng() % 3 != 0) {
      f.commands = "dir " + std::to_string(rng() % 1000) + "/s\xC3\xA9.jsonl";
    }
    f.view.target = {in(-1e4f, 1e4f), in(-1e4f, 1e4f), in(-1e4f, 1e4f)};
    f.view.yaw_deg = in(-360.0f, 360.0f);
    f.view.pitch_deg = in(-89.0f, 89.0f);
    f.view.distance = in(1e-3f, 100.0f);
    f.view.fov_deg = in(5.0f, 150.0f);
    f.view.orbit_deg_per_s = in(-360.0f, 360.0f);
    f.view.pixels_w = 16 + int(rng() % (8192 - 15));
    f.view.pixels_h = 16 + int(rng() % (8192 - 15));
    f.view.fps = in(1.0f, 240.0f);
    f.view.background = Rgba8::unpack(std::uint32_t(rng()));
    if (const auto b = rng() % 3; b == 1) {
      f.view.backdrop = {Backdrop::Kind::kGradient, Rgba8::unpack(std::uint32_t(rng())), {}};
    } else if (b == 2) {
      f.view.backdrop = {Backdrop::Kind::kImage, {0, 0, 0, 255},
                         "img " + std::to_string(rng() % 100) + "/sky\xC3\xA9.jpg"};
    }
    f.view.exposure = in(1e-3f, 1000.0f);
    f.view.diameter = in(1e-5f, 10.0f);
    f.view.style = flowsculpt::core::SketchStyle(rng() % 3);
    f.view.fog.density = rng() % 2 == 0 ? 0.0f : in(0.0f, 100.0f);
    f.view.fog.start = in(-1e4f, 1e4f);
    f.view.fog.has_color = rng() % 2 == 0;
    if (f.view.fog.has_color) f.view.fog.color = Rgba8::unpack(std::uint32_t(rng()));
    f.view.ground = {.on = rng() % 2 == 0,
                     .grid = rng() % 2 == 0,
                     .spacing = in(1e-3f, 1000.0f),
                     .shadow = in(0.0f, 1.0f)};
    f.duration = in(1e-3f, 3600.0f);
    const std::string text = to_json(f);
    auto back = parse_sketch_scene(text, f.path);
    ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
    expect_same(f, back.value());
    if (::testing::Test::HasFailure()) {
      FAIL() << text;
    }
  }
}

TEST(SketchScene, LoadsFromFileWithTheSceneFileErrors) {
  const fs::path dir = flowsculpt::test::fresh_temp_dir("sketch_scene_load");
  const std::string path = (dir / "sketch.json").string();
  { std::ofstream(path, std::ios::binary) << kFull; }
  auto r = load_sketch_scene(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto p = parse_sketch_scene(kFull, path);
  ASSERT_TRUE(p.ok());
  expect_same(p.value(), r.value());

  // Errors name the file as given, and read like load_scene's.
  flowsculpt::test::expect_missing_file_and_folder_refused(load_sketch_scene,
                                                           "sketch_scene_missing");

  const std::string big = (dir / "big.json").string();
  {
    std::ofstream out(big, std::ios::binary);
    out << std::string(flowsculpt::io::kMaxSceneFileBytes + 1, ' ');
  }
  auto b = load_sketch_scene(big);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().message, big + ": file too large (expected at most 16 MiB)");
  EXPECT_EQ(b.error().message, flowsculpt::io::load_scene(big).error().message);

  const std::string bad = (dir / "bad.json").string();
  { std::ofstream(bad, std::ios::binary) << "{\n  \"sketch\": {\"cell_size\": -1}\n}\n"; }
  auto e = load_sketch_scene(bad);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message, bad + ":2:27: sketch.cell_size: must be in (0, 10] m, got -1");
  fs::remove_all(dir);
}

TEST(SketchScene, SyntaxErrors) {
  // A missing comma: reported where the next key starts, as in the 2D reader.
  const std::string text = replaced(kFull, "\"cell_size\": 0.05,", "\"cell_size\": 0.05");
  EXPECT_EQ(line_col(text, "\"capacity\""), "6:5");
  EXPECT_EQ(error_of(text),
            "scenes/s.json:6:5: syntax error: unexpected '\"' in an object (expected ',' or '}')");

  const std::string trailing = replaced(kFull, "\"shadow\": 0.25}", "\"shadow\": 0.25},");
  EXPECT_EQ(error_of(trailing), "scenes/s.json:" + line_col(trailing, "},\n  \"duration\"") +
                                    ": syntax error: trailing comma before '}' (expected another "
                                    "key)");

  const std::string nan = replaced(kFull, "\"yaw\": -30", "\"yaw\": NaN");
  EXPECT_EQ(error_of(nan), "scenes/s.json:" + line_col(nan, "NaN") +
                               ": syntax error: invalid token 'NaN': JSON has no NaN or Infinity "
                               "(expected a finite number)");
  EXPECT_EQ(error_of("", "x.json"),
            "x.json:1:1: syntax error: the file is empty (expected a JSON object)");
  EXPECT_EQ(error_of("{\"sketch\": {}", "x.json"),
            "x.json:1:14: syntax error: unexpected end of file in an object (expected ',' or "
            "'}')");
  EXPECT_EQ(error_of(std::string(1000, '['), "x.json"),
            "x.json:1:65: syntax error: nesting deeper than 64 levels");
  EXPECT_EQ(error_of(std::string(flowsculpt::io::kMaxSceneFileBytes + 1, ' '), "x.json"),
            "x.json: file too large: 16777217 bytes (expected at most 16 MiB)");
}

TEST(SketchScene, UnknownAndDuplicateKeys) {
  EXPECT_EQ(line_col(replaced(kFull, "\"cell_size\"", "\"cell_sise\""), "\"cell_sise\""), "5:5");
  flowsculpt::test::expect_edit_errors(
      kFull,
      {{"\"cell_size\"", "\"cell_sise\"", "\"cell_sise\"",
        "sketch.cell_sise: unknown key (did you mean \"cell_size\"?)"},
       {"\"fov\"", "\"FOV\"", "\"FOV\"", "view.FOV: unknown key (did you mean \"fov\"?)"},
       {"\"orbit\"", "\"turntable_speed\"", "\"turntable_speed\"",
        "view.turntable_speed: unknown key (expected one of \"target\", \"yaw\", \"pitch\", "
        "\"distance\", \"fov\", \"orbit\", \"size\", \"fps\", \"background\", \"exposure\", "
        "\"diameter\", \"style\", \"compositing\", \"fog\", \"ground\")"},
       {"\"duration\"", "\"durations\"", "\"durations\"",
        "durations: unknown key (did you mean \"duration\"?)"},
       {"\"max\": [2, 3, 1.25]", "\"max\": [2, 3, 1.25], \"mid\": 1", "\"mid\"",
        "sketch.volume.mid: unknown key (did you mean \"min\"?)"},
       {"\"seed\": 9007199254740992,", "\"seed\": 9007199254740992, \"seed\": 2,", "\"seed\": 2",
        "sketch.seed: duplicate key (each key may appear only once)"},
       {"\"duration\": 12.5", "\"duration\": 12.5, \"name\": \"x\"", "\"name\": \"x\"",
        "name: duplicate key (each key may appear only once)"}},
      "scenes/s.json", error_of);

  // A 2D scene is not a sketch scene: its first key is unknown here.
  EXPECT_EQ(error_of("{\n  \"container\": {\"min\": [0, 0], \"max\": [1, 1]}\n}"),
            "scenes/s.json:2:3: container: unknown key (expected one of \"name\", \"sketch\", "
            "\"view\", \"duration\")");
}

TEST(SketchScene, WrongTypes) {
  const std::vector<flowsculpt::test::Edit> cases = {
      {"\"cell_size\": 0.05", "\"cell_size\": \"0.05\"", "\"0.05\"",
       "sketch.cell_size: wrong type: got a string (expected a number in (0, 10] m)"},
      {"\"name\": \"swirl of coloured strokes settling\"", "\"name\": 7", "7",
       "name: wrong type: got a number (expected a string)"},
      {"\"capacity\": 123456", "\"capacity\": [1]", "[1]",
       "sketch.capacity: wrong type: got an array (expected a whole number in [1, 50000000])"},
      {"\"seed\": 9007199254740992", "\"seed\": \"1\"", "\"1\"",
       "sketch.seed: wrong type: got a string (expected a whole number in [0, "
       "9007199254740992])"},
      {"\"preset\": \"ink-2_b\"", "\"preset\": 3", "3,\n    \"commands\"",
       "sketch.preset: wrong type: got a number (expected a preset name such as \"ink\", or "
       "null for the defaults)"},
      {"\"commands\": \"strokes/sketch-swirl.jsonl\"", "\"commands\": false", "false",
       "sketch.commands: wrong type: got a boolean (expected the path of a command stream "
       "(.jsonl), relative to the scene file, or null for none)"},
      {"\"style\": \"lit\"", "\"style\": true", "true",
       "view.style: wrong type: got a boolean (expected the string \"glow\", \"paint\" or "
       "\"lit\")"},
      {"\"style\": \"lit\"", "\"compositing\": 1", "1,\n    \"fog\"",
       "view.compositing: wrong type: got a number (expected the string \"additive\" or "
       "\"paint\")"},
      {"\"density\": 0.75", "\"density\": \"thick\"", "\"thick\"",
       "view.fog.density: wrong type: got a string (expected a number in [0, 100] per metre)"},
      {"\"grid\": false", "\"grid\": 1", "1, \"spacing\"",
       "view.ground.grid: wrong type: got a number (expected true or false)"},
      {"\"ground\": {\"on\": true, \"grid\": false, \"spacing\": 0.5, \"shadow\": 0.25}",
       "\"ground\": true", "true\n",
       "view.ground: wrong type: got a boolean (expected an object {\"grid\": true, "
       "\"spacing\": metres, \"shadow\": 0..1})"},
      {"\"background\": \"#10203040\"", "\"background\": 5", "5,\n    \"exposure\"",
       "view.background: wrong type: got a number (expected a colour, {\"top\": colour, "
       "\"bottom\": colour} or {\"image\": \"file.png\"})"},
      {"\"target\": [0.25, 1.5, -0.5]", "\"target\": [0.25, 1.5]", "[0.25, 1.5]",
       "view.target: must have 3 numbers, got 2 (expected a point in metres [x, y, z])"},
      {"\"target\": [0.25, 1.5, -0.5]", "\"target\": {\"x\": 1}", "{\"x\": 1}",
       "view.target: wrong type: got an object (expected a point in metres [x, y, z])"},
      {"\"min\": [-2, -0.5, -1.5]", "\"min\": [-2, null, -1.5]", "null",
       "sketch.volume.min[1]: wrong type: got null (expected a number in [-10000, 10000])"},
      {"\"size\": [640, 480]", "\"size\": [640]", "[640]",
       "view.size: must have 2 numbers, got 1 (expected [width, height] in pixels)"},
      {"\"volume\": {\"min\": [-2, -0.5, -1.5], \"max\": [2, 3, 1.25]}", "\"volume\": [0, 1]",
       "[0, 1]",
       "sketch.volume: wrong type: got an array (expected {\"min\": [x, y, z], \"max\": [x, y, "
       "z]} in metres)"},
      {"\"volume\": {\"min\": [-2, -0.5, -1.5], \"max\": [2, 3, 1.25]}",
       "\"volume\": {\"min\": [-2, -0.5, -1.5]}", "{\"min\"",
       "sketch.volume.max: missing required key (expected [x, y, z] in metres)"},
  };
  flowsculpt::test::expect_edit_errors(kFull, cases, "scenes/s.json", error_of);
  EXPECT_EQ(error_of("{\"sketch\": []}"),
            "scenes/s.json:1:12: sketch: wrong type: got an array (expected an object "
            "{\"volume\": ..., \"cell_size\": ..., \"preset\": ..., ...})");
  EXPECT_EQ(error_of("{\"sketch\": {}, \"view\": 1}"),
            "scenes/s.json:1:24: view: wrong type: got a number (expected an object {\"target\": "
            "[x, y, z], \"yaw\": degrees, \"distance\": metres, ...})");
  EXPECT_EQ(error_of("{\"name\": \"no sketch\"}"),
            "scenes/s.json:1:1: sketch: missing required key (expected an object {\"volume\": "
            "..., \"cell_size\": ..., ...})");
  EXPECT_EQ(error_of("[1]"),
            "scenes/s.json:1:1: top level: wrong type: got an array (expected an object with "
            "the sketch scene: {\"sketch\": {...}, \"view\": {...}, ...})");
}

TEST(SketchScene, OutOfRangeValuesPointAtTheValue) {
  const std::vector<flowsculpt::test::Edit> cases = {
      {"\"cell_size\": 0.05", "\"cell_size\": 0", "0,\n    \"capacity\"",
       "sketch.cell_size: must be in (0, 10] m, got 0"},
      {"\"cell_size\": 0.05", "\"cell_size\": 10.5", "10.5",
       "sketch.cell_size: must be in (0, 10] m, got 10.5"},
      {"\"capacity\": 123456", "\"capacity\": 0", "0,\n    \"seed\"",
       "sketch.capacity: must be in [1, 50000000], got 0"},
      {"\"capacity\": 123456", "\"capacity\": 50000001", "50000001",
       "sketch.capacity: must be in [1, 50000000], got 50000001"},
      {"\"capacity\": 123456", "\"capacity\": 2.5", "2.5",
       "sketch.capacity: must be a whole number, got 2.5"},
      {"\"seed\": 9007199254740992", "\"seed\": 9007199254740993", "9007199254740993",
       "sketch.seed: must be in [0, 9007199254740992], got 9007199254740993"},
      {"\"seed\": 9007199254740992", "\"seed\": -1", "-1,\n",
       "sketch.seed: must be in [0, 9007199254740992], got -1"},
      {"\"seed\": 9007199254740992", "\"seed\": 1e30", "1e30",
       "sketch.seed: must be in [0, 9007199254740992], got 1e30"},
      {"\"seed\": 9007199254740992", "\"seed\": 0.5", "0.5,\n    \"preset\"",
       "sketch.seed: must be a whole number, got 0.5"},
      {"\"seed\": 9007199254740992", "\"seed\": 9007199254740991.5", "9007199254740991.5",
       "sketch.seed: must be a whole number, got 9007199254740991.5"},
      {"\"seed\": 9007199254740992", "\"seed\": 1e999", "1e999",
       "sketch.seed: number 1e999 is too large (expected a whole number in [0, "
       "9007199254740992])"},
      {"\"min\": [-2, -0.5, -1.5]", "\"min\": [-2e4, -0.5, -1.5]", "-2e4",
       "sketch.volume.min[0]: must be in [-10000, 10000], got -2e4"},
      {"\"max\": [2, 3, 1.25]", "\"max\": [2, 3, 10000.5]", "10000.5",
       "sketch.volume.max[2]: must be in [-10000, 10000], got 10000.5"},
      {"\"target\": [0.25, 1.5, -0.5]", "\"target\": [0.25, 1e5, -0.5]", "1e5",
       "view.target[1]: must be in [-10000, 10000], got 1e5"},
      {"\"yaw\": -30", "\"yaw\": 361", "361", "view.yaw: must be in [-360, 360] degrees, got 361"},
      {"\"pitch\": 45.5", "\"pitch\": 90", "90,\n",
       "view.pitch: must be in [-89, 89] degrees, got 90"},
      {"\"distance\": 3.25", "\"distance\": 0", "0,\n    \"fov\"",
       "view.distance: must be in (0, 10000] m, got 0"},
      {"\"fov\": 60", "\"fov\": 4", "4,\n", "view.fov: must be in [5, 150] degrees, got 4"},
      {"\"orbit\": -12.5", "\"orbit\": -400", "-400",
       "view.orbit: must be in [-360, 360] degrees/s, got -400"},
      {"\"size\": [640, 480]", "\"size\": [8, 480]", "8, 480",
       "view.size[0]: must be in [16, 8192], got 8"},
      {"\"size\": [640, 480]", "\"size\": [640, 480.5]", "480.5",
       "view.size[1]: must be a whole number, got 480.5"},
      {"\"fps\": 24", "\"fps\": 0.5", "0.5,\n    \"background\"",
       "view.fps: must be in [1, 240], got 0.5"},
      {"\"background\": \"#10203040\"", "\"background\": \"#1020\"", "\"#1020\"",
       "view.background: invalid colour \"#1020\" (expected \"#rrggbb\" or \"#rrggbbaa\" in hex)"},
      {"\"background\": \"#10203040\"", "\"background\": [1, 2, 256]", "256",
       "view.background[2]: must be in [0, 255], got 256"},
      {"\"exposure\": 1.75", "\"exposure\": 0", "0,\n    \"diameter\"",
       "view.exposure: must be in (0, 1000], got 0"},
      {"\"diameter\": 0.02", "\"diameter\": -0.02", "-0.02",
       "view.diameter: must be in (0, 10] m, got -0.02"},
      {"\"duration\": 12.5", "\"duration\": 0", "0\n", "duration: must be in (0, 3600] s, got 0"},
      {"\"duration\": 12.5", "\"duration\": 3601", "3601",
       "duration: must be in (0, 3600] s, got 3601"},
  };
  flowsculpt::test::expect_edit_errors(kFull, cases, "scenes/s.json", error_of);
}

TEST(SketchScene, VolumeMinMustBeBelowMaxOnEveryAxis) {
  for (const char* max : {"[-2, 3, 1.25]", "[2, -0.5, 1.25]", "[2, 3, -1.5]", "[2, 3, -5]"}) {
    const std::string t = replaced(kFull, "\"max\": [2, 3, 1.25]", std::string("\"max\": ") + max);
    EXPECT_EQ(error_of(t), "scenes/s.json:" + line_col(t, max) +
                               ": sketch.volume.max: must be greater than min in x, y and z, got "
                               "min [-2, -0.5, -1.5], max " +
                               max)
        << max;
  }
  EXPECT_EQ(line_col(replaced(kFull, "\"max\": [2, 3, 1.25]", "\"max\": [2, 3, -5]"), "[2, 3, -5]"),
            "4:48");
}

TEST(SketchScene, PresetNames) {
  for (const char* good : {"ink", "_", "a", "water_2", "ink-dark", "z9-_", "_x"}) {
    auto r =
        parse_sketch_scene(std::string("{\"sketch\": {\"preset\": \"") + good + "\"}}", "p.json");
    ASSERT_TRUE(r.ok()) << good << ": " << r.error().message;
    EXPECT_EQ(r.value().preset, good);
  }
  const std::string longest(64, 'a');
  auto r64 = parse_sketch_scene("{\"sketch\": {\"preset\": \"" + longest + "\"}}", "p.json");
  ASSERT_TRUE(r64.ok()) << r64.error().message;
  EXPECT_EQ(r64.value().preset, longest);

  const std::string expected_tail = "\" (expected [a-z_][a-z0-9_-]*, at most 64 characters)";
  for (const char* bad :
       {"Ink", "1ink", "-ink", "", "ink.json", "ink/dark", "ink dark", "\\u00e9t\\u00e9"}) {
    const std::string t = replaced(kFull, "\"ink-2_b\"", std::string("\"") + bad + "\"");
    std::string shown = bad;
    if (shown == "\\u00e9t\\u00e9") {
      shown = "\xC3\xA9t\xC3\xA9";
    }
    EXPECT_EQ(error_of(t), "scenes/s.json:" + line_col(t, std::string("\"") + bad + "\"") +
                               ": sketch.preset: invalid preset name \"" + shown + expected_tail)
        << bad;
  }
  // Too long: 65 characters (the message shortens what it echoes).
  const std::string t = replaced(kFull, "\"ink-2_b\"", "\"" + std::string(65, 'a') + "\"");
  EXPECT_EQ(error_of(t), "scenes/s.json:8:15: sketch.preset: invalid preset name \"" +
                             std::string(40, 'a') + "..." + expected_tail);
}

TEST(SketchScene, CommandsPaths) {
  const std::string where_at = "scenes/s.json:9:17: sketch.commands: ";
  EXPECT_EQ(line_col(kFull, "\"strokes/"), "9:17");
  EXPECT_EQ(error_of(replaced(kFull, "\"strokes/sketch-swirl.jsonl\"", "\"\"")),
            where_at +
                "must not be empty (expected the path of a command stream (.jsonl), "
                "relative to the scene file, or null for none)");
  EXPECT_EQ(error_of(replaced(kFull, "\"strokes/sketch-swirl.jsonl\"", "\"a\\u0000b\"")),
            where_at + "a path must not contain a NUL character (\\u0000)");
  EXPECT_EQ(error_of(replaced(kFull, "\"strokes/sketch-swirl.jsonl\"",
                              "\"" + std::string(4097, 'x') + "\"")),
            where_at + "path too long: 4097 bytes (expected at most 4096)");
  auto longest = parse_sketch_scene(
      replaced(kFull, "\"strokes/sketch-swirl.jsonl\"", "\"" + std::string(4096, 'x') + "\""),
      "p.json");
  ASSERT_TRUE(longest.ok()) << longest.error().message;
  EXPECT_EQ(longest.value().commands, std::string(4096, 'x'));
  auto abs = parse_sketch_scene(
      replaced(kFull, "\"strokes/sketch-swirl.jsonl\"", "\"/tmp/../x y/\\u00e9.jsonl\""), "p.json");
  ASSERT_TRUE(abs.ok()) << abs.error().message;
  EXPECT_EQ(abs.value().commands, "/tmp/../x y/\xC3\xA9.jsonl");
}

// "style" names the look; an unknown one is one line naming the file, the place and the field.
TEST(SketchScene, StylesAndTheOlderCompositingKey) {
  flowsculpt::test::expect_edit_errors(
      kFull,
      {{"\"style\": \"lit\"", "\"style\": \"neon\"", "\"neon\"",
        "view.style: unknown style \"neon\" (expected \"glow\", \"paint\" or \"lit\")"},
       {"\"style\": \"lit\"", "\"style\": \"Lit\"", "\"Lit\"",
        "view.style: unknown style \"Lit\" (expected \"glow\", \"paint\" or \"lit\")"},
       {"\"style\": \"lit\"", "\"compositing\": \"multiply\"", "\"multiply\"",
        "view.compositing: unknown compositing \"multiply\" (expected \"additive\" or \"paint\"; "
        "\"style\" also has \"lit\")"},
       {"\"style\": \"lit\"", "\"style\": \"lit\", \"compositing\": \"paint\"", "\"paint\"",
        "view.compositing: give \"style\" or its older name \"compositing\", not both"}},
      "scenes/s.json", error_of);
  for (const auto& [name, want] : {std::pair{"glow", flowsculpt::core::SketchStyle::kGlow},
                                   std::pair{"paint", flowsculpt::core::SketchStyle::kPaint},
                                   std::pair{"lit", flowsculpt::core::SketchStyle::kLit}}) {
    auto r = parse_sketch_scene(
        replaced(kFull, "\"style\": \"lit\"", "\"style\": \"" + std::string(name) + "\""),
        "c.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().view.style, want) << name;
  }
  // The older key: "additive" is glow, "paint" is paint; written back as "style".
  for (const auto& [name, want] : {std::pair{"additive", flowsculpt::core::SketchStyle::kGlow},
                                   std::pair{"paint", flowsculpt::core::SketchStyle::kPaint}}) {
    auto r = parse_sketch_scene(
        replaced(kFull, "\"style\": \"lit\"", "\"compositing\": \"" + std::string(name) + "\""),
        "c.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().view.style, want) << name;
    EXPECT_NE(to_json(r.value()).find(std::string("\"style\": \"") +
                                      flowsculpt::core::style_name(want) + "\""),
              std::string::npos);
  }
}

TEST(SketchScene, FogAndGround) {
  // An empty ground object turns the floor on with the defaults; "on": false keeps it off.
  auto on =
      parse_sketch_scene("{\"sketch\": {}, \"view\": {\"ground\": {}, \"fog\": {}}}", "g.json");
  ASSERT_TRUE(on.ok()) << on.error().message;
  EXPECT_TRUE(on.value().view.ground.on);
  EXPECT_EQ(on.value().view.ground.spacing, flowsculpt::core::Ground3D{}.spacing);
  EXPECT_EQ(on.value().view.fog.density, 0.0f);
  auto off =
      parse_sketch_scene("{\"sketch\": {}, \"view\": {\"ground\": {\"on\": false}}}", "g.json");
  ASSERT_TRUE(off.ok()) << off.error().message;
  EXPECT_FALSE(off.value().view.ground.on);
  auto null_color = parse_sketch_scene(
      "{\"sketch\": {}, \"view\": {\"fog\": {\"density\": 2, \"color\": null}}}", "g.json");
  ASSERT_TRUE(null_color.ok()) << null_color.error().message;
  EXPECT_FALSE(null_color.value().view.fog.has_color);
  EXPECT_EQ(null_color.value().view.fog.density, 2.0f);
  struct Case {
    std::string from, to, needle, expected;
  };
  const std::vector<Case> cases = {
      {"\"density\": 0.75", "\"density\": -1", "-1, \"start\"",
       "view.fog.density: must be in [0, 100] per metre, got -1"},
      {"\"density\": 0.75", "\"density\": 101", "101",
       "view.fog.density: must be in [0, 100] per metre, got 101"},
      {"\"start\": -0.5", "\"start\": 2e4", "2e4",
       "view.fog.start: must be in [-10000, 10000] m, got 2e4"},
      {"\"color\": \"#0a0b0c\"", "\"color\": \"grey\"", "\"grey\"",
       "view.fog.color: invalid colour \"grey\" (expected \"#rrggbb\" or \"#rrggbbaa\" in hex)"},
      {"\"spacing\": 0.5", "\"spacing\": 0", "0, \"shadow\"",
       "view.ground.spacing: must be in (0, 1000] m, got 0"},
      {"\"shadow\": 0.25", "\"shadow\": 1.5", "1.5}",
       "view.ground.shadow: must be in [0, 1], got 1.5"},
      {"\"shadow\": 0.25", "\"shade\": 0.25", "\"shade\"",
       "view.ground.shade: unknown key (did you mean \"shadow\"?)"},
      {"\"start\": -0.5", "\"begin\": -0.5", "\"begin\"",
       "view.fog.begin: unknown key (expected one of \"density\", \"start\", \"color\")"},
  };
  for (const Case& c : cases) {
    const std::string t = replaced(kFull, c.from, c.to);
    EXPECT_EQ(error_of(t), "scenes/s.json:" + line_col(t, c.needle) + ": " + c.expected) << c.to;
  }
}

TEST(SketchScene, ColumnsCountCodePointsAndSkipTheByteOrderMark) {
  EXPECT_EQ(error_of("{\"name\": \"\xC3\xA9\xC3\xA9\", \"sketch\": {\"seed\": -2}}", "x.json"),
            "x.json:1:35: sketch.seed: must be in [0, 9007199254740992], got -2");
  auto bom = parse_sketch_scene("\xEF\xBB\xBF{\"sketch\": {}}", "bom.json");
  EXPECT_TRUE(bom.ok()) << bom.error().message;
  EXPECT_EQ(error_of("\xEF\xBB\xBF{\"sketch\": 1}", "x.json"),
            "x.json:1:12: sketch: wrong type: got a number (expected an object {\"volume\": ..., "
            "\"cell_size\": ..., \"preset\": ..., ...})");
  // Names are made printable in messages, as by the 2D reader.
  auto named = parse_sketch_scene("", "bad\nname.json");
  ASSERT_FALSE(named.ok());
  EXPECT_EQ(named.error().message,
            "bad\\nname.json:1:1: syntax error: the file is empty (expected a JSON object)");
}

TEST(SketchScene, TellsSketchScenesFromOtherText) {
  EXPECT_TRUE(is_sketch_scene_text(kFull));
  EXPECT_TRUE(is_sketch_scene_text("{\"sketch\": {}}"));
  EXPECT_TRUE(is_sketch_scene_text("\xEF\xBB\xBF {\"name\": \"x\", \"sketch\": {}}\n"));
  // A "sketch" key of the wrong kind still picks this reader, which then names the problem.
  EXPECT_TRUE(is_sketch_scene_text("{\"sketch\": 5}"));

  EXPECT_FALSE(is_sketch_scene_text(""));
  EXPECT_FALSE(is_sketch_scene_text("garbage \x01\xFF{{{"));
  EXPECT_FALSE(is_sketch_scene_text("not json at all"));
  EXPECT_FALSE(is_sketch_scene_text("[{\"sketch\": {}}]"));
  EXPECT_FALSE(is_sketch_scene_text("{\"view\": {\"sketch\": {}}}"));  // not at the top level
  EXPECT_FALSE(is_sketch_scene_text("{\"Sketch\": {}}"));
  EXPECT_FALSE(is_sketch_scene_text("{\"sketch\": {}"));         // malformed
  EXPECT_FALSE(is_sketch_scene_text("{\"sketch\": {}} x"));      // malformed
  EXPECT_FALSE(is_sketch_scene_text("{\"sketch\": {}, }"));      // malformed
  EXPECT_FALSE(is_sketch_scene_text(std::string(100000, '[')));  // too deep
  EXPECT_FALSE(is_sketch_scene_text("{\"sketch\": {}}" +
                                    std::string(flowsculpt::io::kMaxSceneFileBytes, ' ')));
#ifdef FLOWSCULPT_SOURCE_DIR
  const std::string heart = read_text(fs::path(FLOWSCULPT_SOURCE_DIR) / "scenes" / "heart.json");
  ASSERT_FALSE(heart.empty());
  ASSERT_TRUE(flowsculpt::io::parse_scene(heart, "heart.json").ok());  // a valid 2D scene
  EXPECT_FALSE(is_sketch_scene_text(heart));
  // Every shipped scene is told apart by its name: sketch-*.json are the 3D sketches, and each
  // loads with the reader it is told to.
  for (const auto& e : fs::directory_iterator(fs::path(FLOWSCULPT_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = read_text(e.path());
    const bool sketch = e.path().filename().string().rfind("sketch-", 0) == 0;
    EXPECT_EQ(is_sketch_scene_text(text), sketch) << e.path();
    if (sketch)
      EXPECT_TRUE(parse_sketch_scene(text, e.path().string()).ok()) << e.path();
    else
      EXPECT_TRUE(flowsculpt::io::parse_scene(text, e.path().string()).ok()) << e.path();
  }
#endif
}

// Random damage to a valid file: every result is a scene or one line naming the file, and
// what parses also writes and reads back.
TEST(SketchScene, MutatedInputNeverCrashes) {
  const std::string base = kFull;
  std::mt19937 rng(777);
  const std::vector<std::string> tokens = {
      "{",    "}",   "[",       "]",    ",",      ":",   "\"",
      "\\",   "\\u", "1e999",   "-",    "0",      "NaN", "null",
      "\xFF", "\n",  "\\u0000", "9e15", "\"x\":", "-0",  std::string(1, '\0')};
  int ok = 0;
  int failed = 0;
  for (int run = 0; run < 5000; ++run) {
    const std::string t = flowsculpt::test::damaged(
        base, rng, tokens, {.max_edits = 3, .flip_bits = false, .max_erase = 6});
    auto r = parse_sketch_scene(t, "fuzz.json");
    if (r.ok()) {
      ++ok;
      auto again = parse_sketch_scene(to_json(r.value()), "fuzz.json");
      ASSERT_TRUE(again.ok()) << again.error().message;
      expect_same(r.value(), again.value());
      EXPECT_TRUE(is_sketch_scene_text(t));
    } else {
      ++failed;
      const std::string& m = r.error().message;
      ASSERT_EQ(m.find('\n'), std::string::npos) << m;
      ASSERT_EQ(m.rfind("fuzz.json:", 0), 0u) << m;
    }
  }
  EXPECT_GT(failed, 500);
  EXPECT_GT(ok, 10);
}

// ---------------------------------------------------------------------------------------------
// "view.background": a colour, a gradient or an image, as in the 2D scene files and by the same
// reader and writer (io/background_json); an image is read relative to the scene file.

namespace {

/// kFull with another "background".
std::string with_background(const std::string& background) {
  return replaced(kFull, "\"background\": \"#10203040\"", "\"background\": " + background);
}

/// A 2D scene with that "background", for comparing the two readers.
std::string scene2d_with(const std::string& background) {
  return R"({"container": {"min": [0, 0], "max": [1, 1]}, "spacing": 0.05,
  "fluid": [{"box": {"min": [0.1, 0.1], "max": [0.4, 0.4]}}],
  "view": {"background": )" +
         background + "}}";
}

/// The message after "NAME:LINE:COL: ".
std::string after_position(const std::string& m) {
  std::size_t at = 0;
  for (int colons = 0; colons < 3 && at != std::string::npos; ++colons) at = m.find(':', at + 1);
  return at == std::string::npos ? m : m.substr(at + 2);
}

}  // namespace

TEST(SketchScene, BackgroundTakesEveryFormOfTheSceneFilesAndRoundTrips) {
  struct Case {
    const char* background;
    Backdrop::Kind kind;
    Rgba8 color;
  };
  for (const Case& c : {Case{R"("#102030")", Backdrop::Kind::kColor, {0x10, 0x20, 0x30, 255}},
                        Case{R"({"top": "#ff0000", "bottom": [0, 0, 255, 128]})",
                             Backdrop::Kind::kGradient, {255, 0, 0, 255}},
                        Case{R"({"image": "img/sky.jpg", "color": "#000000"})",
                             Backdrop::Kind::kImage, {0, 0, 0, 255}},
                        Case{R"({"image": "/abs/sky.png"})", Backdrop::Kind::kImage,
                             {192, 192, 192, 255}}}) {
    SCOPED_TRACE(c.background);
    auto r = parse_sketch_scene(with_background(c.background), "s.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    const SketchSceneFile& f = r.value();
    EXPECT_EQ(f.view.backdrop.kind, c.kind);
    EXPECT_EQ(f.view.background, c.color);
    EXPECT_EQ(f.background_image, nullptr) << "parse_sketch_scene reads no file";
    auto again = parse_sketch_scene(to_json(f), f.path);
    ASSERT_TRUE(again.ok()) << again.error().message << "\n" << to_json(f);
    expect_same(again.value(), f);
    // The 2D reader reads the same value alike (its colour default differs: paper, not grey).
    if (c.color != Rgba8{192, 192, 192, 255}) {
      auto flat = parse_scene(scene2d_with(c.background), "flat.json");
      ASSERT_TRUE(flat.ok()) << flat.error().message;
      EXPECT_EQ(flat.value().view.backdrop, f.view.backdrop);
      EXPECT_EQ(flat.value().view.background, f.view.background);
    }
  }
  EXPECT_EQ(parse_sketch_scene(with_background(R"({"top": "#ff0000", "bottom": "#0000ff"})"),
                               "g.json")
                .value()
                .view.backdrop.bottom,
            (Rgba8{0, 0, 255, 255}));
}

TEST(SketchScene, BadBackgroundsAreOneLineNamingTheFieldAsIn2DScenes) {
  for (const char* bad : {R"({"top": "#ff0000"})", R"({"top": "#ff0000", "bottom": "blue"})",
                          R"({"image": 3})", R"({"image": "a.png", "top": "#000000"})",
                          R"({"color": "#000000"})", R"({"imgae": "a.png"})", R"({"image": ""})",
                          "true"}) {
    SCOPED_TRACE(bad);
    const std::string text = with_background(bad);
    const std::string m = error_of(text, "b.json");
    EXPECT_NE(m.find("view.background"), std::string::npos) << m;
    const auto flat = parse_scene(scene2d_with(bad), "flat.json");
    ASSERT_FALSE(flat.ok());
    EXPECT_EQ(after_position(m), after_position(flat.error().message)) << "one reader for both";
  }
  const std::string text = with_background(R"({"top": "#ff0000"})");
  EXPECT_EQ(error_of(text, "b.json"),
            "b.json:" + line_col(text, "{\"top\"") +
                ": view.background.bottom: missing required key (expected a colour)");
}

TEST(SketchScene, LoadReadsTheBackgroundImageBesideTheSceneOrNamesIt) {
  const ScratchDir dir("sketch_scene_image");
  fs::create_directories(dir.path() / "img");
  const std::vector<std::uint8_t> px{10, 20, 30, 255, 40, 50, 60, 128};
  ASSERT_TRUE(write_png((dir.path() / "img" / "bg.png").string(), 2, 1, px).ok());
  const fs::path scene = dir.path() / "s.json";
  std::ofstream(scene) << with_background(R"({"image": "img/bg.png", "color": "#ffffff"})");
  auto ok = load_sketch_scene(scene.string());
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  ASSERT_NE(ok.value().background_image, nullptr);
  EXPECT_EQ(ok.value().background_image->w, 2);
  EXPECT_EQ(ok.value().background_image->h, 1);
  EXPECT_EQ(ok.value().background_image->rgba, px);
  EXPECT_EQ(ok.value().view.backdrop.image, "img/bg.png") << "written as it was given";

  std::ofstream(dir.path() / "p.json")
      << with_background(R"({"top": "#000000", "bottom": "#ffffff"})");
  auto plain = load_sketch_scene((dir.path() / "p.json").string());
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  EXPECT_EQ(plain.value().background_image, nullptr) << "a gradient reads no file";

  const fs::path missing = dir.path() / "m.json";
  const std::string text = with_background(R"({"image": "img/nope.png"})");
  std::ofstream(missing) << text;
  const auto before = dir.entries();
  auto no = load_sketch_scene(missing.string());
  const std::string m = one_line_error(no, text, missing.string());
  EXPECT_EQ(m.rfind(missing.string() + ":" + line_col(text, "\"img/nope.png\"") +
                        ": view.background.image: cannot read image \"img/nope.png\": ",
                    0),
            0u)
      << m;
  EXPECT_NE(m.find("No such file"), std::string::npos) << m;
  EXPECT_EQ(dir.entries(), before) << "nothing written";
}
