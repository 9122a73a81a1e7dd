// Scene files (io/scene_json): every field read, exact round trips, atomic saves, and one-line
// errors that point at the right file, line, column and field — also under random mutation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/scene_json.hpp"
#include "support/files.hpp"
#include "support/text.hpp"

namespace fs = std::filesystem;
using flowsculpt::core::Box2;
using flowsculpt::core::Rgba8;
using flowsculpt::core::Vec2;
using namespace flowsculpt::io;
using flowsculpt::test::line_col;
using flowsculpt::test::replaced;

namespace {

// A scene that uses every key of the format (docs/scene-format.md).
constexpr const char* kFull = R"({
  "name": "dam break",
  "container": {"min": [0, 0], "max": [2, 1]},
  "spacing": 0.01,
  "physics": {
    "rest_density": 998.5,
    "gravity": [0.5, -9.81],
    "viscosity": 1e-6,
    "expected_speed": 2.5,
    "artificial_viscosity": 0.05,
    "solver": "wcsph"
  },
  "fluid": [
    {"box": {"min": [0, 0], "max": [0.5, 0.8]}, "color": "#286ec8"},
    {"polygon": [[1, 0], [1.5, 0], [1.25, 0.5]], "color": [200, 40, 30, 128]},
    {"box": {"min": [1.6, 0.1], "max": [1.9, 0.3]}}
  ],
  "obstacles": [
    {"polygon": [[0.8, 0], [0.9, 0], [0.85, 0.2]]}
  ],
  "stripes": {"width": 0.04, "colors": ["#ffffff", "#10203040", [1, 2, 3]]},
  "view": {
    "center": [1, 0.5],
    "width": 2.4,
    "size": [640, 480],
    "background": "#F6F4F0",
    "fps": 30,
    "splat_scale": 2,
    "look": "water"
  },
  "max_particles": 50000,
  "duration": 4.5
}
)";

// The smallest valid scene: the required keys only.
constexpr const char* kMinimal = R"({
  "container": {"min": [0, 0], "max": [2, 1]},
  "spacing": 0.02,
  "fluid": [{"box": {"min": [0, 0], "max": [1, 0.5]}}]
})";

// Parses text that must fail; returns the message after checking it is one non-empty line
// that starts with the file name.
std::string error_of(const std::string& text, const std::string& name = "scenes/x.json") {
  return flowsculpt::test::one_line_error(parse_scene(text, name), text, name);
}

void expect_same(const SceneFile& a, const SceneFile& b) {
  const auto& x = a.scene;
  const auto& y = b.scene;
  EXPECT_EQ(x.name, y.name);
  EXPECT_EQ(x.container, y.container);
  EXPECT_EQ(x.spacing, y.spacing);
  EXPECT_EQ(x.physics.rest_density, y.physics.rest_density);
  EXPECT_EQ(x.physics.gravity, y.physics.gravity);
  EXPECT_EQ(x.physics.viscosity, y.physics.viscosity);
  EXPECT_EQ(x.physics.expected_speed, y.physics.expected_speed);
  EXPECT_EQ(x.physics.artificial_viscosity, y.physics.artificial_viscosity);
  EXPECT_EQ(x.physics.solver, y.physics.solver);
  ASSERT_EQ(x.blocks.size(), y.blocks.size());
  for (std::size_t i = 0; i < x.blocks.size(); ++i) {
    EXPECT_EQ(x.blocks[i].box, y.blocks[i].box) << i;
    EXPECT_EQ(x.blocks[i].color, y.blocks[i].color) << i;
  }
  ASSERT_EQ(x.polygons.size(), y.polygons.size());
  for (std::size_t i = 0; i < x.polygons.size(); ++i) {
    EXPECT_EQ(x.polygons[i].points, y.polygons[i].points) << i;
    EXPECT_EQ(x.polygons[i].color, y.polygons[i].color) << i;
  }
  ASSERT_EQ(x.obstacles.size(), y.obstacles.size());
  for (std::size_t i = 0; i < x.obstacles.size(); ++i) {
    EXPECT_EQ(x.obstacles[i].points, y.obstacles[i].points) << i;
  }
  EXPECT_EQ(x.stripes.enabled, y.stripes.enabled);
  if (x.stripes.enabled && y.stripes.enabled) {
    EXPECT_EQ(x.stripes.width, y.stripes.width);
    EXPECT_EQ(x.stripes.colors, y.stripes.colors);
  }
  EXPECT_TRUE(a.view == b.view);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(x.max_particles, y.max_particles);
  EXPECT_EQ(a.path, b.path);
}

}  // namespace

TEST(SceneJson, GoodFileParsesEveryField) {
  auto r = parse_scene(kFull, "scenes/full.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SceneFile& f = r.value();
  const auto& s = f.scene;
  EXPECT_EQ(f.path, "scenes/full.json");
  EXPECT_EQ(s.name, "dam break");
  EXPECT_EQ(s.container, (Box2{{0, 0}, {2, 1}}));
  EXPECT_EQ(s.spacing, 0.01f);
  EXPECT_EQ(s.physics.rest_density, 998.5f);
  EXPECT_EQ(s.physics.gravity, (Vec2{0.5f, -9.81f}));
  EXPECT_EQ(s.physics.viscosity, 1e-6f);
  EXPECT_EQ(s.physics.expected_speed, 2.5f);
  EXPECT_EQ(s.physics.artificial_viscosity, 0.05f);
  EXPECT_EQ(s.physics.solver, flowsculpt::sph2d::PressureSolver::kWcsph);
  ASSERT_EQ(s.blocks.size(), 2u);
  EXPECT_EQ(s.blocks[0].box, (Box2{{0, 0}, {0.5f, 0.8f}}));
  EXPECT_EQ(s.blocks[0].color, (Rgba8{0x28, 0x6e, 0xc8, 255}));
  EXPECT_EQ(s.blocks[1].box, (Box2{{1.6f, 0.1f}, {1.9f, 0.3f}}));
  EXPECT_EQ(s.blocks[1].color, flowsculpt::sph2d::FluidBlock{}.color);  // default colour
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].points, (std::vector<Vec2>{{1, 0}, {1.5f, 0}, {1.25f, 0.5f}}));
  EXPECT_EQ(s.polygons[0].color, (Rgba8{200, 40, 30, 128}));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].points, (std::vector<Vec2>{{0.8f, 0}, {0.9f, 0}, {0.85f, 0.2f}}));
  EXPECT_TRUE(s.stripes.enabled);
  EXPECT_EQ(s.stripes.width, 0.04f);
  EXPECT_EQ(s.stripes.colors,
            (std::vector<Rgba8>{{255, 255, 255, 255}, {0x10, 0x20, 0x30, 0x40}, {1, 2, 3, 255}}));
  EXPECT_EQ(f.view.center, (Vec2{1, 0.5f}));
  EXPECT_EQ(f.view.width, 2.4f);
  EXPECT_EQ(f.view.pixels_w, 640);
  EXPECT_EQ(f.view.pixels_h, 480);
  EXPECT_EQ(f.view.background, (Rgba8{0xf6, 0xf4, 0xf0, 255}));
  EXPECT_EQ(f.view.fps, 30.0f);
  EXPECT_EQ(f.view.splat_scale, 2.0f);
  EXPECT_EQ(f.view.look, flowsculpt::core::Look2D::kWater);
  EXPECT_EQ(f.duration, 4.5f);
  EXPECT_EQ(s.max_particles, 50000u);
}

TEST(SceneJson, OptionalKeysTakeTheirDefaults) {
  auto r = parse_scene(kMinimal, "min.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SceneFile& f = r.value();
  const flowsculpt::sph2d::Physics ph;
  EXPECT_EQ(f.scene.name, "");
  EXPECT_EQ(f.scene.physics.rest_density, ph.rest_density);
  EXPECT_EQ(f.scene.physics.gravity, ph.gravity);
  EXPECT_EQ(f.scene.physics.viscosity, ph.viscosity);
  EXPECT_EQ(f.scene.physics.expected_speed, ph.expected_speed);
  EXPECT_EQ(f.scene.physics.artificial_viscosity, ph.artificial_viscosity);
  EXPECT_TRUE(f.scene.obstacles.empty());
  EXPECT_FALSE(f.scene.stripes.enabled);
  EXPECT_EQ(f.duration, 3.0f);
  EXPECT_EQ(f.scene.max_particles, 0u) << "0: the engine's default cap for emitters";
  EXPECT_EQ(to_json(f).find("max_particles"), std::string::npos) << "written only when set";
  // The default view frames the 2 m x 1 m container with 5% margin on each side at 1280x720:
  // the width binds (2 > 1 * 16/9), so 2.2 m across, centred on the container.
  EXPECT_EQ(f.view.pixels_w, 1280);
  EXPECT_EQ(f.view.pixels_h, 720);
  EXPECT_EQ(f.view.fps, 60.0f);
  EXPECT_EQ(f.view.center, (Vec2{1.0f, 0.5f}));
  EXPECT_FLOAT_EQ(f.view.width, 2.2f);
  EXPECT_EQ(f.view.background, flowsculpt::core::View2D{}.background);
  EXPECT_EQ(f.view.splat_scale, flowsculpt::core::View2D{}.splat_scale);
  EXPECT_EQ(f.view.look, flowsculpt::core::Look2D::kStripes) << "the look scenes had before";

  // A tall container with a square image: the height binds.
  auto tall = parse_scene(replaced(replaced(kMinimal, "[2, 1]", "[1, 4]"), "\"spacing\"",
                                   "\"view\": {\"size\": [100, 100]}, \"spacing\""),
                          "tall.json");
  ASSERT_TRUE(tall.ok()) << tall.error().message;
  EXPECT_FLOAT_EQ(tall.value().view.width, 4.4f);
  EXPECT_EQ(tall.value().view.center, (Vec2{0.5f, 2.0f}));
}

TEST(SceneJson, RoundTripOfAParsedFile) {
  auto a = parse_scene(kFull, "rt.json");
  ASSERT_TRUE(a.ok()) << a.error().message;
  const std::string text = to_json(a.value());
  auto b = parse_scene(text, "rt.json");
  ASSERT_TRUE(b.ok()) << b.error().message << "\n" << text;
  expect_same(a.value(), b.value());
  EXPECT_EQ(to_json(b.value()), text);  // writing is a fixed point
}

TEST(SceneJson, RoundTripIsExactForAwkwardValues) {
  SceneFile f;
  f.path = "code.json";
  f.scene.name = "quote \" backslash \\ tab \t newline \n nul " + std::string(1, '\0') +
                 " unicode \xC3\xA9\xF0\x9F\x8C\x8A";
  f.scene.container = {{-0.1f, 1.0f / 3.0f}, {2.7182817f, 3.1415927f}};
  f.scene.spacing = 0.0123456789f;
  f.scene.physics.gravity = {1e-7f, -9.80665f};
  f.scene.physics.viscosity = 1.0e-6f;
  f.scene.physics.artificial_viscosity = 0.1f;
  f.scene.physics.expected_speed = 7.25f;
  f.scene.blocks.push_back({{{0.0f, 0.5f}, {0.3f, 0.7f}}, {1, 2, 3, 4}});
  std::vector<Vec2> ring;
  for (int k = 0; k < 40; ++k) {  // long enough to be written one point per line
    const float t = float(k) * 0.157f;
    ring.push_back({1.3f + 0.4f * std::cos(t), 1.8f + 0.4f * std::sin(t)});
  }
  f.scene.polygons.push_back({ring, {9, 8, 7, 255}});
  f.scene.obstacles.push_back({{{5, 5}, {6, 5}, {5.5f, 7}}});  // obstacles may leave the box
  f.scene.stripes.enabled = true;
  f.scene.stripes.width = 0.0333f;
  f.scene.stripes.colors = {{0, 0, 0, 0}, {255, 255, 255, 255}};
  f.view.center = {0.123456f, -7.5f};
  f.view.width = 3.3333333f;
  f.view.pixels_w = 8192;
  f.view.pixels_h = 16;
  f.view.background = {0, 0, 0, 255};
  f.view.fps = 23.976f;
  f.view.splat_scale = 0.5f;
  f.duration = 3600.0f;
  const std::string text = to_json(f);
  auto r = parse_scene(text, "code.json");
  ASSERT_TRUE(r.ok()) << r.error().message << "\n" << text;
  expect_same(f, r.value());

  // Random floats: the shortest text written must read back to the same float.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 200; ++i) {
    SceneFile g;
    g.path = "rand.json";
    g.scene.container = {{0, 0}, {1, 1}};
    g.scene.spacing = 0.001f + 0.2f * u(rng);
    g.scene.physics.viscosity = u(rng);
    g.scene.physics.gravity = {u(rng) * 100.0f - 50.0f, -u(rng) * 20.0f};
    g.scene.blocks.push_back({{{0.1f * u(rng), 0.1f * u(rng)}, {0.5f + 0.5f * u(rng), 0.9f}}});
    g.view.width = 0.01f + u(rng);
    g.duration = 0.001f + u(rng);
    auto back = parse_scene(to_json(g), "rand.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    expect_same(g, back.value());
  }
}

TEST(SceneJson, SaveIsAtomicAndLoadsBack) {
  const fs::path dir = flowsculpt::test::fresh_temp_dir("scene_json_save");
  const std::string path = (dir / "scene.json").string();
  auto a = parse_scene(kFull, path);
  ASSERT_TRUE(a.ok()) << a.error().message;
  { std::ofstream(path) << "old contents"; }
  ASSERT_TRUE(save_scene(path, a.value()).ok());
  auto b = load_scene(path);
  ASSERT_TRUE(b.ok()) << b.error().message;
  expect_same(a.value(), b.value());
  // Only the scene is left in the folder: no temporary file.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"scene.json"});

  // A folder that does not exist: an error, and nothing is written.
  const std::string bad = (dir / "missing" / "scene.json").string();
  const auto st = save_scene(bad, a.value());
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind(bad + ": cannot write file:", 0), 0u) << st.error().message;
  EXPECT_EQ(st.error().message.find('\n'), std::string::npos);
  fs::remove_all(dir);
}

TEST(SceneJson, MissingFileAndDirectory) {
  flowsculpt::test::expect_missing_file_and_folder_refused(load_scene, "scene_json_missing");
}

TEST(SceneJson, SyntaxErrorNamesTheRightLine) {
  // A missing comma after the "spacing" line: reported where the next key starts.
  const std::string text = replaced(kFull, "\"spacing\": 0.01,", "\"spacing\": 0.01");
  const std::string m = error_of(text);
  EXPECT_EQ(m, "scenes/x.json:" + line_col(text, "\"physics\"") +
                   ": syntax error: unexpected '\"' in an object (expected ',' or '}')");
  EXPECT_EQ(line_col(text, "\"physics\""), "5:3");

  // A string left open on its line is reported where the line breaks.
  const std::string open = replaced(kFull, "\"dam break\"", "\"dam break");
  EXPECT_EQ(error_of(open).rfind("scenes/x.json:2:22: syntax error: line break inside a string", 0),
            0u)
      << error_of(open);
}

TEST(SceneJson, EachClassOfSyntaxError) {
  struct Case {
    std::string text;
    std::string expected;  // the whole message after "x.json:"
  };
  const std::vector<Case> cases = {
      {"", "1:1: syntax error: the file is empty (expected a JSON object)"},
      {"  \n\t\n", "3:1: syntax error: the file is empty (expected a JSON object)"},
      {"{\"a\": 1,}", "1:9: syntax error: trailing comma before '}' (expected another key)"},
      {"[1, 2, ]", "1:8: syntax error: trailing comma before ']' (expected another value)"},
      {"{\n  // note\n}", "2:3: syntax error: comments are not allowed in JSON"},
      {"{'a': 1}", "1:2: syntax error: keys must be in double quotes, not single quotes"},
      {"[01]", "1:2: syntax error: invalid number: leading zeros are not allowed"},
      {"[1.]", "1:2: syntax error: invalid number (expected a digit after '.')"},
      {"[.5]", "1:2: syntax error: invalid number (expected a digit before '.')"},
      {"[+1]", "1:2: syntax error: invalid number: a leading '+' is not allowed"},
      {"[1e]", "1:2: syntax error: invalid number (expected a digit in the exponent)"},
      {"[NaN]",
       "1:2: syntax error: invalid token 'NaN': JSON has no NaN or Infinity (expected "
       "a finite number)"},
      {"[\n -Infinity]",
       "2:2: syntax error: invalid token '-Infinity': JSON has no NaN or "
       "Infinity (expected a finite number)"},
      {"[infinity]",
       "1:2: syntax error: invalid token 'infinity': JSON has no NaN or Infinity "
       "(expected a finite number)"},
      {"[tru]",
       "1:2: syntax error: invalid token 'tru' (expected a number, a string, true, "
       "false, null, an array or an object)"},
      {"[\"\\x\"]",
       "1:3: syntax error: invalid escape \\x (expected one of \\\" \\\\ \\/ \\b "
       "\\f \\n \\r \\t \\uXXXX)"},
      {"[\"\\u12\"]", "1:3: syntax error: invalid \\u escape (expected 4 hex digits)"},
      {"[\"\\ud83d\"]",
       "1:3: syntax error: unpaired high surrogate in \\u escape (expected a "
       "low surrogate \\uDC00..\\uDFFF after it)"},
      {"[\"\\udc00\"]",
       "1:3: syntax error: unpaired low surrogate in \\u escape (expected a "
       "high surrogate \\uD800..\\uDBFF before it)"},
      {"[\"a\tb\"]",
       "1:4: syntax error: control character \\t inside a string (expected it "
       "escaped as \\u00XX)"},
      {"[\"\xC3\x28\"]", "1:3: syntax error: invalid UTF-8 byte in a string (expected UTF-8 text)"},
      {"[\"\xED\xA0\x80\"]",
       "1:3: syntax error: invalid UTF-8 byte in a string (expected UTF-8 "
       "text)"},
      {"{} {}",
       "1:4: syntax error: unexpected '{' after the end of the JSON document (expected "
       "end of file)"},
      {"{\"a\" 1}", "1:6: syntax error: unexpected '1' after a key (expected ':')"},
      {"[1 2]", "1:4: syntax error: unexpected '2' in an array (expected ',' or ']')"},
      {"{\"a\": ", "1:7: syntax error: unexpected end of file (expected a value)"},
      {"\"abc", "1:1: syntax error: unterminated string (expected a closing '\"')"},
      {"[\x01]", "1:2: syntax error: unexpected byte \\x01 (expected a value)"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(error_of(c.text, "x.json"), "x.json:" + c.expected) << c.text;
  }
}

TEST(SceneJson, ColumnsCountCodePointsAndSkipTheByteOrderMark) {
  // "é" is two bytes but one column; the error is at the 1 after the name string.
  EXPECT_EQ(error_of("{\"name\": \"\xC3\xA9\xC3\xA9\" 1}", "x.json"),
            "x.json:1:15: syntax error: unexpected '1' in an object (expected ',' or '}')");
  auto bom = parse_scene("\xEF\xBB\xBF" + std::string(kMinimal), "bom.json");
  EXPECT_TRUE(bom.ok()) << bom.error().message;
  EXPECT_EQ(error_of("\xEF\xBB\xBF[1 2]", "x.json"),
            "x.json:1:4: syntax error: unexpected '2' in an array (expected ',' or ']')");
}

TEST(SceneJson, StringEscapesAreDecoded) {
  const std::string text =
      replaced(kMinimal, "\"spacing\"",
               R"("name": "a\"b\\c\/d\b\f\n\r\t\u00e9\u6C34\uD83C\uDF0A\u0000z", "spacing")");
  auto r = parse_scene(text, "esc.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().scene.name, std::string("a\"b\\c/d\b\f\n\r\t\xC3\xA9\xE6\xB0\xB4"
                                              "\xF0\x9F\x8C\x8A") +
                                      std::string(1, '\0') + "z");
}

TEST(SceneJson, UnknownKeysAreErrorsWithASuggestion) {
  const std::string text = replaced(kFull, "\"color\": \"#286ec8\"", "\"colr\": \"#286ec8\"");
  EXPECT_EQ(error_of(text), "scenes/x.json:" + line_col(text, "\"colr\"") +
                                ": fluid[0].colr: unknown key (did you mean \"color\"?)");

  const std::string top = replaced(kMinimal, "\"spacing\"", "\"Spacing\": 1, \"spacing\"");
  EXPECT_EQ(error_of(top), "scenes/x.json:" + line_col(top, "\"Spacing\"") +
                               ": Spacing: unknown key (did you mean \"spacing\"?)");

  const std::string far = replaced(kFull, "\"fps\": 30", "\"framerate_hz\": 30");
  EXPECT_EQ(error_of(far),
            "scenes/x.json:" + line_col(far, "\"framerate_hz\"") +
                ": view.framerate_hz: unknown key (expected one of \"center\", \"width\", "
                "\"size\", \"background\", \"fps\", \"splat_scale\", \"look\")");

  // A key with a line break in it still gives a one-line message.
  const std::string nl = replaced(kMinimal, "\"spacing\"", "\"bad\\nkey\": 1, \"spacing\"");
  EXPECT_NE(error_of(nl).find(": bad\\nkey: unknown key"), std::string::npos) << error_of(nl);

  const std::string dup =
      replaced(kMinimal, "\"spacing\": 0.02", "\"spacing\": 0.02, \"spacing\": 0.03");
  EXPECT_EQ(error_of(dup), "scenes/x.json:" + line_col(dup, "\"spacing\": 0.03") +
                               ": spacing: duplicate key (each key may appear only once)");
}

TEST(SceneJson, OutOfRangeValuesPointAtTheValue) {
  const std::string text = replaced(kFull, "\"viscosity\": 1e-6", "\"viscosity\": 3");
  EXPECT_EQ(line_col(text, "3,\n    \"expected"), "8:18");
  EXPECT_EQ(error_of(text),
            "scenes/x.json:8:18: physics.viscosity: must be in [0, 1] m^2/s, got 3");

  const std::vector<flowsculpt::test::Edit> cases = {
      {"\"spacing\": 0.01", "\"spacing\": 0", "0,\n", "spacing: must be in [0.0001, 1] m, got 0"},
      {"\"max\": [2, 1]", "\"max\": [1000, 1]", "0.01",
       "spacing: too small for the container: 1000 m / 0.01 m = 100000 particles along an "
       "axis (expected at most 20000)"},
      {"\"rest_density\": 998.5", "\"rest_density\": 1e6", "1e6",
       "physics.rest_density: must be in [1, 100000] kg/m^3, got 1e6"},
      {"[0.5, -9.81]", "[0.5, -1e4]", "-1e4",
       "physics.gravity[1]: must be in [-1000, 1000] m/s^2, got -1e4"},
      {"\"expected_speed\": 2.5", "\"expected_speed\": -1", "-1",
       "physics.expected_speed: must be in [0, 1000] m/s, got -1"},
      {"\"artificial_viscosity\": 0.05", "\"artificial_viscosity\": 1.5", "1.5",
       "physics.artificial_viscosity: must be in [0, 1], got 1.5"},
      {"\"fps\": 30", "\"fps\": 0.5", "0.5,\n    \"splat",
       "view.fps: must be in [1, 240], got 0.5"},
      {"\"splat_scale\": 2", "\"splat_scale\": 7", "7",
       "view.splat_scale: must be in [0.5, 6], got 7"},
      {"\"spacing\": 0.01", "\"spacing\": 0.5", "0.5",
       "spacing: too large for the container: 1 m / 0.5 m is less than 4 spacings (expected "
       "at most 0.25 m)"},
      {"[640, 480]", "[640, 10000]", "10000", "view.size[1]: must be in [16, 8192], got 10000"},
      {"[640, 480]", "[640.5, 480]", "640.5", "view.size[0]: must be a whole number, got 640.5"},
      {"\"width\": 2.4", "\"width\": 0", "0,\n", "view.width: must be in (0, 1000000] m, got 0"},
      {"\"duration\": 4.5", "\"duration\": 0", "0\n", "duration: must be in (0, 3600] s, got 0"},
      {"\"max_particles\": 50000", "\"max_particles\": 0", "0,\n  \"duration",
       "max_particles: must be in [1, 10000000], got 0"},
      {"\"max_particles\": 50000", "\"max_particles\": 2.5", "2.5,\n  \"duration",
       "max_particles: must be a whole number, got 2.5"},
      {"\"duration\": 4.5", "\"duration\": 1e999", "1e999",
       "duration: number 1e999 is too large (expected a number in (0, 3600] s)"},
      {"\"width\": 0.04", "\"width\": -0.04", "-0.04",
       "stripes.width: must be in (0, 1000] m, got -0.04"},
      {"[200, 40, 30, 128]", "[200, 40, 300, 128]", "300",
       "fluid[1].color[2]: must be in [0, 255], got 300"},
      {"\"#286ec8\"", "\"#286ec\"", "\"#286ec\"",
       "fluid[0].color: invalid colour \"#286ec\" (expected \"#rrggbb\" or \"#rrggbbaa\" in hex)"},
      {"\"wcsph\"", "\"pbf\"", "\"pbf\"",
       "physics.solver: unknown solver \"pbf\" (expected \"wcsph\", \"dfsph\" or \"iisph\")"},
      {"\"max\": [2, 1]", "\"max\": [2000, 1]", "{\"min\": [0, 0], \"max\": [2000",
       "container: must be at most 1000 m on each side, got 2000 m x 1 m"},
      {"\"max\": [2, 1]", "\"max\": [0, 1]", "[0, 1]",
       "container.max: must be greater than min in both x and y, got min [0, 0], max [0, 1]"},
      {"\"max\": [0.5, 0.8]", "\"max\": [2.5, 0.8]", "{\"min\": [0, 0], \"max\": [2.5",
       "fluid[0].box: must lie inside the container [0, 0]..[2, 1], got [0, 0]..[2.5, 0.8]"},
      {"[1.25, 0.5]", "[1.25, 1.5]", "[1.25, 1.5]",
       "fluid[1].polygon[2]: must lie inside the container [0, 0]..[2, 1], got [1.25, 1.5]"},
      {"\"center\": [1, 0.5]", "\"center\": [1e30, 0.5]", "1e30",
       "view.center[0]: must be in [-1000000, 1000000], got 1e30"},
  };
  flowsculpt::test::expect_edit_errors(kFull, cases, "scenes/x.json", error_of);
}

TEST(SceneJson, WrongTypes) {
  const std::vector<flowsculpt::test::Edit> cases = {
      {"\"spacing\": 0.01", "\"spacing\": \"0.01\"", "\"0.01\"",
       "spacing: wrong type: got a string (expected a number in [0.0001, 1] m)"},
      {"\"name\": \"dam break\"", "\"name\": 7", "7",
       "name: wrong type: got a number (expected a string)"},
      {"\"color\": \"#286ec8\"", "\"color\": true", "true",
       "fluid[0].color: wrong type: got a boolean (expected \"#rrggbb\", \"#rrggbbaa\" or [r, "
       "g, b] / [r, g, b, a] in 0..255)"},
      {"\"center\": [1, 0.5]", "\"center\": [1, null]", "null",
       "view.center[1]: wrong type: got null (expected a number in [-1000000, 1000000])"},
      {"\"center\": [1, 0.5]", "\"center\": [1, 0.5, 2]", "[1, 0.5, 2]",
       "view.center: must have 2 numbers, got 3 (expected a point in metres [x, y])"},
      {"[[0.8, 0], [0.9, 0], [0.85, 0.2]]", "[[0.8, 0], [0.9, 0]]", "[[0.8",
       "obstacles[0].polygon: must have at least 3 points, got 2 (expected an array of at "
       "least 3 points [[x, y], ...] in metres)"},
      {"{\"box\": {\"min\": [1.6, 0.1], \"max\": [1.9, 0.3]}}", "{\"color\": \"#000000\"}",
       "{\"color\": \"#000000\"}",
       "fluid[2]: missing required key \"box\" or \"polygon\" (expected one of them)"},
      {"\"colors\": [\"#ffffff\", \"#10203040\", [1, 2, 3]]", "\"colors\": []", "[]}",
       "stripes.colors: must hold at least one colour"},
      {"\"look\": \"water\"", "\"look\": 2", "2\n",
       "view.look: wrong type: got a number (expected one of the strings stripes, dye or water)"},
      {"\"look\": \"water\"", "\"look\": \"Water \"", "\"Water \"",
       "view.look: unknown look \"Water \" (expected stripes, dye or water)"},
  };
  flowsculpt::test::expect_edit_errors(kFull, cases, "scenes/x.json", error_of);
  const std::string physics = replaced(kMinimal, "\"spacing\"", "\"physics\": [1], \"spacing\"");
  EXPECT_EQ(error_of(physics),
            "scenes/x.json:" + line_col(physics, "[1]") +
                ": physics: wrong type: got an array (expected an object {\"rest_density\": ..., "
                "\"gravity\": [gx, gy], ...})");
  const std::string fluid = replaced(kMinimal, "[{\"box\": {\"min\": [0, 0], \"max\": [1, 0.5]}}]",
                                     "{\"box\": {\"min\": [0, 0], \"max\": [1, 0.5]}}");
  EXPECT_EQ(error_of(fluid),
            "scenes/x.json:4:12: fluid: wrong type: got an object (expected an array of "
            "{\"box\": {...}, \"color\": ...} or {\"polygon\": [[x, y], ...], \"color\": ...})");
  EXPECT_EQ(error_of("[1]"),
            "scenes/x.json:1:1: top level: wrong type: got an array (expected "
            "an object with the scene: {\"container\": ..., \"spacing\": ..., "
            "\"fluid\": [...], ...})");
}

TEST(SceneJson, MissingRequiredKeys) {
  const std::string no_container =
      "{\n  \"spacing\": 0.02,\n  \"fluid\": [{\"box\": {\"min\": [0, 0], \"max\": [1, 1]}}]\n}";
  EXPECT_EQ(error_of(no_container),
            "scenes/x.json:1:1: container: missing required key (expected {\"min\": [x, y], "
            "\"max\": [x, y]} in metres)");
  const std::string no_spacing = replaced(kMinimal, "\"spacing\": 0.02,", "");
  EXPECT_EQ(error_of(no_spacing),
            "scenes/x.json:1:1: spacing: missing required key (expected a "
            "particle spacing in metres in [0.0001, 1])");
  const std::string no_fluid =
      replaced(kMinimal, ",\n  \"fluid\": [{\"box\": {\"min\": [0, 0], \"max\": [1, 0.5]}}]", "");
  EXPECT_EQ(error_of(no_fluid).rfind("scenes/x.json:1:1: fluid: missing required key", 0), 0u);
  const std::string empty_fluid =
      replaced(kMinimal, "[{\"box\": {\"min\": [0, 0], \"max\": [1, 0.5]}}]", "[]");
  EXPECT_EQ(error_of(empty_fluid).rfind("scenes/x.json:4:12: fluid: must hold at least one", 0), 0u)
      << error_of(empty_fluid);
  const std::string no_max = replaced(kMinimal, ", \"max\": [2, 1]", "");
  EXPECT_EQ(error_of(no_max),
            "scenes/x.json:2:16: container.max: missing required key "
            "(expected [x, y] in metres)");
}

TEST(SceneJson, LimitsOnDepthSizeAndCount) {
  // Deep nesting anywhere is refused at the 65th level, without recursing further.
  const std::string deep(1'000'000, '[');
  EXPECT_EQ(error_of(deep, "x.json"), "x.json:1:65: syntax error: nesting deeper than 64 levels");
  const std::string ok64 = std::string(63, '[') + std::string(63, ']');
  const std::string nested =
      replaced(kMinimal, "\"spacing\"", "\"name\": " + ok64 + ", \"spacing\"");
  EXPECT_NE(error_of(nested).find(": name: wrong type: got an array"), std::string::npos);

  std::string many = "[0";
  for (std::size_t i = 0; i < flowsculpt::io::kMaxSceneJsonValues; ++i) {
    many += ",0";
  }
  many += "]";
  EXPECT_NE(error_of(many, "x.json").find("syntax error: too many values (limit 1048576)"),
            std::string::npos);

  const std::string huge(flowsculpt::io::kMaxSceneFileBytes + 1, ' ');
  EXPECT_EQ(error_of(huge, "x.json"),
            "x.json: file too large: 16777217 bytes (expected at most 16 MiB)");
}

TEST(SceneJson, ExactlyTwentyThousandParticlesPerAxisIsAllowed) {
  const std::string t = replaced(kMinimal, "\"spacing\": 0.02", "\"spacing\": 0.0001");
  auto r = parse_scene(t, "fine.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().scene.spacing, 1e-4f);
}

TEST(SceneJson, TinyNumbersAreZeroNotErrors) {
  const std::string t =
      replaced(kMinimal, "\"spacing\": 0.02,",
               "\"spacing\": 0.02, \"physics\": {\"viscosity\": 1e-400, "
               "\"expected_speed\": 0.0000000000000000000000000000000000000000000001},");
  auto r = parse_scene(t, "tiny.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().scene.physics.viscosity, 0.0f);
  EXPECT_EQ(r.value().scene.physics.expected_speed, 0.0f);
}

// Random damage to a valid file: every result is a scene or one line naming the file.
TEST(SceneJson, MutatedInputNeverCrashes) {
  const std::string base = kFull;
  std::mt19937 rng(12345);
  std::vector<std::string> tokens = flowsculpt::test::json_damage_tokens();
  tokens.insert(tokens.end(), {"\xF0\x9F", "\n", " ", "#", "-1e-999", "[[[[", "\"x\":", "1.5e+",
                               "\"\\uDBFF\\uDFFF\"", std::string(1, '\0')});
  int ok = 0;
  int failed = 0;
  const auto check = [&](const std::string& text) {
    auto r = parse_scene(text, "fuzz.json");
    if (r.ok()) {
      ++ok;
      // Whatever parsed must also write and read back.
      auto again = parse_scene(to_json(r.value()), "fuzz.json");
      ASSERT_TRUE(again.ok()) << again.error().message;
      return;
    }
    ++failed;
    const std::string& m = r.error().message;
    ASSERT_EQ(m.find('\n'), std::string::npos) << m;
    ASSERT_EQ(m.find('\r'), std::string::npos) << m;
    ASSERT_EQ(m.rfind("fuzz.json:", 0), 0u) << m;
    ASSERT_GT(m.size(), std::string("fuzz.json: ").size()) << m;
  };
  int runs = 0;
  for (std::size_t n = 0; n <= base.size(); ++n, ++runs) {
    check(base.substr(0, n));
  }
  while (runs < 20000) {
    check(flowsculpt::test::damaged(base, rng, tokens));
    ++runs;
  }
  EXPECT_GT(failed, 1000);  // the mutations do break things
  EXPECT_GT(ok, 10);        // and some (e.g. a changed digit) still parse
}

#ifdef FLOWSCULPT_SOURCE_DIR
// The fuzz corpus doubles as a test: ok_*.json load, every other seed fails in one line.
TEST(SceneJson, FuzzCorpus) {
  EXPECT_GE(flowsculpt::test::expect_corpus_verdicts("corpus", load_scene, ".json"), 3);
}
#endif
