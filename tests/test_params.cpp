// The one parameter description per engine (core/param_table.hpp): each test walks a table
// and checks one consumer against every row — the engine struct's defaults, the file readers,
// the "set" Command (through the command stream), validate(), --set, and the studio panel's
// sliders. A consumer that keeps its own range, default or name fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "core/json_reader.hpp"
#include "core/param_table.hpp"
#include "io/command_stream.hpp"
#include "io/preset_json.hpp"
#include "io/scene_json.hpp"
#include "param_panel.hpp"
#include "session/param_set.hpp"
#include "sketch3d/preset.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/params.hpp"
#include "sph2d/shape.hpp"

namespace {

using flowsculpt::core::ParamInfo;
using flowsculpt::core::ParamKind;
namespace core = flowsculpt::core;
namespace io = flowsculpt::io;
namespace session = flowsculpt::session;
namespace sketch3d = flowsculpt::sketch3d;
namespace sph2d = flowsculpt::sph2d;
namespace studio = flowsculpt::studio;

std::string fmt(float v) { return core::json::fmt(v); }

/// A value just outside the row's range (above it; a toggle: 2).
float outside(const ParamInfo& p) {
  return p.kind == ParamKind::kToggle ? 2.0f : p.hi + std::max(1.0f, std::abs(p.hi));
}

/// A small 2D scene with `physics` and `shape` objects' contents put in.
std::string scene_text(const std::string& physics, const std::string& shape) {
  return R"({"container": {"min": [0, 0], "max": [1, 1]}, "spacing": 0.05,
"physics": {)" + physics + R"(},
"shape": {)" + shape + R"(},
"fluid": [{"box": {"min": [0.2, 0.2], "max": [0.5, 0.5]}}]})";
}

/// The scene file's text for row `r` at `value` ("gravity": [v, 0] for gravity_x).
std::string scene_with(const sph2d::ShapeParam& r, const std::string& value) {
  if (!r.physics) return scene_text("", "\"" + std::string(r.name) + "\": " + value);
  if (r.name == "viscosity") return scene_text("\"viscosity\": " + value, "");
  return scene_text(r.name == "gravity_x" ? "\"gravity\": [" + value + ", 0]"
                                          : "\"gravity\": [0, " + value + "]",
                    "");
}

sph2d::SceneDesc small_scene() {
  auto f = io::parse_scene(scene_text("", ""), "small");
  EXPECT_TRUE(f.ok());
  return f.value().scene;
}

TEST(ShapeTable, DefaultsAreTheEngineStructsInitializersAndLabelsAreWords) {
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    EXPECT_EQ(r.def, sph2d::param_value(r, sph2d::ShapeParams{}, sph2d::Physics{})) << r.name;
    EXPECT_TRUE(core::in_range(r, r.def)) << r.name;
    EXPECT_EQ(r.label.find('_'), std::string_view::npos) << r.name << ": " << r.label;
    EXPECT_GT(r.tooltip.size(), 20u) << r.name;
    EXPECT_FALSE(r.group.empty()) << r.name;
  }
}

TEST(ShapeTable, SceneFileAcceptsEveryDefaultAndRefusesOutOfRangeNamingTheField) {
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    auto ok = io::parse_scene(scene_with(r, fmt(r.def)), "x.json");
    ASSERT_TRUE(ok.ok()) << r.name << ": " << ok.error().message;
    EXPECT_EQ(sph2d::param_value(r, ok.value().shape, ok.value().scene.physics), r.def) << r.name;
    auto bad = io::parse_scene(scene_with(r, fmt(outside(r))), "x.json");
    ASSERT_FALSE(bad.ok()) << r.name;
    const std::string want = std::string(r.file_field) + ": must be in " + core::range_text(r) +
                             ", got " + fmt(outside(r));
    EXPECT_NE(bad.error().message.find(want), std::string::npos) << bad.error().message;
    EXPECT_EQ(bad.error().message.rfind("x.json:", 0), 0u) << bad.error().message;
  }
}

TEST(ShapeTable, SceneFileShapeSectionRoundTrips) {
  auto f = io::parse_scene(scene_text("", "\"attraction\": 55, \"scale_min\": 0.5"), "x.json");
  ASSERT_TRUE(f.ok()) << f.error().message;
  auto again = io::parse_scene(io::to_json(f.value()), "again");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again.value().shape.attraction, 55.0f);
  EXPECT_EQ(again.value().shape.scale_min, 0.5f);
  EXPECT_EQ(again.value().shape.blow_range, sph2d::ShapeParams{}.blow_range);
}

TEST(ShapeTable, SetCommandFromAStreamTakesTheRangeEndsAndRefusesOutside) {
  const sph2d::SceneDesc scene = small_scene();
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    sph2d::ShapeEngine e(scene);
    for (float v : {r.lo, r.hi, r.def}) {
      auto c = io::parse_command(R"({"t": 0, "cmd": "set", "name": ")" + std::string(r.name) +
                                 R"(", "value": )" + fmt(v) + "}");
      ASSERT_TRUE(c.ok()) << c.error().message;
      EXPECT_TRUE(e.apply(c.value()).ok()) << r.name << " = " << v;
    }
    const core::Command bad{.kind = core::CommandKind::kSetParam, .value = outside(r),
                            .name = std::string(r.name)};
    const auto st = e.apply(bad);
    ASSERT_FALSE(st.ok()) << r.name;
    EXPECT_EQ(st.error().message, std::string(r.name) + ": must be in " + core::range_text(r) +
                                      ", got " + fmt(outside(r)));
  }
}

TEST(ShapeTable, ValidateAndTheSceneCheckUseTheTableRanges) {
  // Attraction: the panel's old ±200 and validate's ±1000 are now one range.
  const sph2d::ShapeParam& a = *core::find(sph2d::shape_params(), "attraction");
  sph2d::ShapeParams p;
  p.attraction = a.hi;
  EXPECT_TRUE(sph2d::validate(p).ok());
  p.attraction = std::nextafter(a.hi, 2.0f * a.hi);
  EXPECT_FALSE(sph2d::validate(p).ok());
  // Viscosity: the scene check, the scene file and "set" all read its row ([0, 1] m^2/s).
  sph2d::SceneDesc scene = small_scene();
  scene.physics.viscosity = 2.0f;
  const auto st = sph2d::validate(scene);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "physics.viscosity: must be in [0, 1] m^2/s, got 2");
}

TEST(ShapeTable, PanelSlidersSpanTheTableRange) {
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    const studio::SliderSpec s = studio::slider_spec(r);
    EXPECT_EQ(s.lo, r.lo) << r.name;  // no 2D row has an open lower bound
    EXPECT_EQ(s.hi, r.hi) << r.name;
    EXPECT_EQ(s.log, r.log) << r.name;
    const std::string tip = studio::tooltip_text(r);
    EXPECT_NE(tip.find(std::string(r.tooltip)), std::string::npos) << r.name;
    EXPECT_NE(tip.find(core::range_text(r)), std::string::npos) << r.name;
  }
}

/// --set NAME=DEFAULT of row `r`, which must parse as a set for `engine`.
std::vector<session::ParamSet> set_default(const ParamInfo& r, session::Engine engine) {
  const std::vector<std::string> text{std::string(r.name) + "=" + fmt(r.def)};
  auto sets = session::parse_param_sets(text);
  EXPECT_TRUE(sets.ok()) << sets.error().message;
  if (!sets.ok()) return {};
  EXPECT_EQ(sets.value()[0].engine, engine) << r.name;
  EXPECT_EQ(sets.value()[0].command.value, r.def) << r.name;
  EXPECT_EQ(sets.value()[0].command.name, r.name);
  return sets.value();
}

TEST(ShapeTable, CommandLineSetTakesEveryRowAndNamesTheOptionOtherwise) {
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    set_default(r, session::Engine::kShape);
    const std::vector<std::string> bad{std::string(r.name) + "=" + fmt(outside(r))};
    auto refused = session::parse_param_sets(bad);
    ASSERT_FALSE(refused.ok()) << r.name;
    EXPECT_EQ(refused.error().message, "--set " + bad[0] + ": " + std::string(r.name) +
                                           ": must be in " + core::range_text(r) + ", got " +
                                           fmt(outside(r)));
  }
  const std::vector<std::string> unknown{"atraction=5"};
  auto u = session::parse_param_sets(unknown);
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().message.rfind("--set atraction=5: unknown parameter \"atraction\"", 0), 0u)
      << u.error().message;
  for (const char* text : {"attraction", "=5", "attraction=", "attraction=5x", "attraction=nan"}) {
    const std::vector<std::string> t{text};
    auto r = session::parse_param_sets(t);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().message.rfind(std::string("--set ") + text + ": ", 0), 0u) << r.error().message;
  }
}

// ------------------------------------------------------------------------------------------

/// A preset file with row `p` at `value` (JSON text).
std::string preset_with(const sketch3d::FloatParam& p, const std::string& value) {
  return "{\"" + std::string(p.section) + "\": {\"" + std::string(p.key()) + "\": " + value + "}}";
}

std::string json_value(const sketch3d::FloatParam& p, float v) {
  if (p.kind == ParamKind::kToggle) return v != 0.0f ? "true" : "false";
  return fmt(v);
}

TEST(SketchTable, DefaultsAreThePresetsInitializersAndLabelsAreWords) {
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    EXPECT_EQ(p.def, p.get(sketch3d::Preset{})) << p.name;
    EXPECT_EQ(p.name, std::string(p.section) + "_" + std::string(p.key()));
    EXPECT_EQ(p.label.find('_'), std::string_view::npos) << p.name << ": " << p.label;
    EXPECT_GT(p.tooltip.size(), 20u) << p.name;
  }
}

TEST(SketchTable, PresetFileAcceptsEveryDefaultAndRefusesOutOfRangeNamingTheField) {
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    auto ok = io::parse_preset(preset_with(p, json_value(p, p.def)), "p.json");
    ASSERT_TRUE(ok.ok()) << p.name << ": " << ok.error().message;
    EXPECT_EQ(p.get(ok.value()), p.def);
    const std::string field = std::string(p.section) + "." + std::string(p.key());
    auto bad = io::parse_preset(preset_with(p, fmt(outside(p))), "p.json");
    ASSERT_FALSE(bad.ok()) << p.name;
    const std::string want = p.kind == ParamKind::kToggle
                                 ? field + ": wrong type: got a number (expected true or false)"
                                 : field + ": must be in " + core::range_text(p) + ", got " +
                                       fmt(outside(p));
    EXPECT_NE(bad.error().message.find(want), std::string::npos) << bad.error().message;
  }
}

TEST(SketchTable, SetCommandFromAStreamTakesTheRangeAndRefusesOutside) {
  auto created = sketch3d::Sketch::create({});
  ASSERT_TRUE(created.ok());
  sketch3d::Sketch sketch = std::move(created).value();
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    for (float v : {p.hi, p.def}) {
      auto c = io::parse_command(R"({"t": 0, "cmd": "set", "name": ")" + std::string(p.name) +
                                 R"(", "value": )" + fmt(v) + "}");
      ASSERT_TRUE(c.ok()) << c.error().message;
      ASSERT_TRUE(sketch.apply(c.value()).ok()) << p.name << " = " << v;
      EXPECT_EQ(p.get(sketch.settings()), v) << p.name;
    }
    const core::Command bad{.kind = core::CommandKind::kSetParam, .value = outside(p),
                            .name = std::string(p.name)};
    const auto st = sketch.apply(bad);
    ASSERT_FALSE(st.ok()) << p.name;
    EXPECT_NE(st.error().message.find(std::string(p.name) + ": must be "), std::string::npos)
        << st.error().message;
    EXPECT_EQ(p.get(sketch.settings()), p.def) << "a refused set changes nothing";
  }
}

TEST(SketchTable, PanelSlidersSpanTheTableRangeAndSettlingIsACheckbox) {
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    const studio::SliderSpec s = studio::slider_spec(p);
    if (p.lo_open) {
      EXPECT_GT(s.lo, p.lo) << p.name;  // just inside "(lo, hi]"
      EXPECT_LE(s.lo, p.lo + 1e-4f * (p.hi - p.lo) * 1.0001f) << p.name;
    } else {
      EXPECT_EQ(s.lo, p.lo) << p.name;
    }
    EXPECT_EQ(s.hi, p.hi) << p.name;
  }
  const sketch3d::FloatParam* settling = core::find(sketch3d::float_params(), "fluid_settling");
  ASSERT_NE(settling, nullptr);
  EXPECT_EQ(settling->kind, ParamKind::kToggle);
  EXPECT_EQ(settling->label, "Settling");
}

TEST(SketchTable, CommandLineSetTakesEveryRowForTheSketch) {
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    const std::vector<session::ParamSet> sets = set_default(p, session::Engine::kSketch);
    ASSERT_EQ(sets.size(), 1u);
    auto for_2d = session::param_commands(sets, session::Engine::kShape);
    ASSERT_FALSE(for_2d.ok());
    EXPECT_EQ(for_2d.error().message,
              "--set " + std::string(p.name) + ": a 3D sketch parameter; this is a 2D scene");
    EXPECT_TRUE(session::param_commands(sets, session::Engine::kSketch).ok());
  }
}

TEST(SketchTable, DiffusionSpeedSaysWhatItDoes) {
  // [seed001 §4.3] calls it the speed of the particle simulation; here it scales the noise
  // drift only, and its label and tooltip say so.
  const sketch3d::FloatParam* d = core::find(sketch3d::float_params(), "fluid_diffusion_speed");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->label, "Noise drift speed");
  EXPECT_NE(d->tooltip.find("Only the drift"), std::string_view::npos);
}

// ------------------------------------------------------------------------------------------

/// The markdown table docs/parameters.md shows for `rows`, one line per row.
template <class Row>
std::string markdown(std::span<const Row> rows) {
  std::string s = "| name | label | range | default | group | what it does |\n|---|---|---|---|---|---|\n";
  for (const ParamInfo& r : rows) {
    const std::string def = r.kind == ParamKind::kToggle ? (r.def != 0.0f ? "on" : "off") : fmt(r.def);
    s += "| `" + std::string(r.name) + "` | " + std::string(r.label) + " | " + core::range_text(r) + " | " + def +
         " | " + std::string(r.group) + " | " + std::string(r.tooltip) + " |\n";
  }
  return s;
}

/// The text of docs/parameters.md between "<!-- table NAME -->\n" and "<!-- end -->".
std::string doc_table(const std::string& name) {
  std::ifstream in(std::string(FLOWSCULPT_SOURCE_DIR) + "/docs/parameters.md");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open = "<!-- table " + name + " -->\n";
  const auto a = text.find(open);
  if (a == std::string::npos) return {};
  const auto b = text.find("<!-- end -->", a);
  return text.substr(a + open.size(), b - a - open.size());
}

TEST(ParamDocs, DocsListEveryRowAsTheTablesSay) {
  EXPECT_EQ(doc_table("shape"), markdown(sph2d::shape_params()));
  EXPECT_EQ(doc_table("sketch"), markdown(sketch3d::float_params()));
}

}  // namespace
