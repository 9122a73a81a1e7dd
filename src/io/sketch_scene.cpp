#include "io/sketch_scene.hpp"

#include <filesystem>
#include <string>

#include "core/json_reader.hpp"
#include "io/background_json.hpp"
#include "io/preset_json.hpp"
#include "io/scene_json.hpp"

// The same strict JSON reader, schema helpers and one-line errors as the 2D scene files
// (core/json_reader.hpp); the format is documented in docs/scene-format.md, "Sketch scenes".

namespace flowsculpt::io {
namespace json = core::json;
namespace {

using core::Box3;
using core::Vec3;
using json::fail;
using json::fail_type;
using json::fmt;
using json::Kind;
using json::Lo;
using json::Node;
using json::num;
using json::number_in;
using json::Obj;
using json::printable;
using json::put_string;
using json::vec;

constexpr json::Limits kLimits{kMaxSceneFileBytes, kMaxSceneJsonDepth, kMaxSceneJsonValues};

// ------------------------------------------------------------------------------------------
// Reading.

constexpr const char* kVolumeExpected = "{\"min\": [x, y, z], \"max\": [x, y, z]} in metres";

Vec3 point3(const Node& n, const std::string& field) {
  return json::vec3(n, field, kMaxSketchCoordinate, "a point in metres");
}

Box3 volume(const Node& n, const std::string& field) {
  const Obj o(n, field, {"min", "max"}, kVolumeExpected);
  Box3 b;
  b.lo = point3(o.require("min", "[x, y, z] in metres"), o.child("min"));
  const Node& max_node = o.require("max", "[x, y, z] in metres");
  b.hi = point3(max_node, o.child("max"));
  if (!(b.hi.x > b.lo.x && b.hi.y > b.lo.y && b.hi.z > b.lo.z)) {
    fail(max_node.pos, o.child("max"),
         "must be greater than min in x, y and z, got min " + fmt(b.lo) + ", max " + fmt(b.hi));
  }
  return b;
}

/// [a-z_][a-z0-9_-]*, 1..kMaxSketchPresetName bytes.
bool is_preset_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxSketchPresetName) {
    return false;
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool ok =
        (c >= 'a' && c <= 'z') || c == '_' || (i > 0 && ((c >= '0' && c <= '9') || c == '-'));
    if (!ok) {
      return false;
    }
  }
  return true;
}

constexpr const char* kPresetExpected = "a preset name such as \"ink\", or null for the defaults";

std::string preset(const Node& n, const std::string& field) {
  if (n.kind == Kind::kNull) {
    return "";
  }
  if (n.kind != Kind::kString) {
    fail_type(n, field, kPresetExpected);
  }
  if (!is_preset_name(n.str)) {
    fail(n.pos, field,
         "invalid preset name \"" + printable(n.str, 40) +
             "\" (expected [a-z_][a-z0-9_-]*, at most " + std::to_string(kMaxSketchPresetName) +
             " characters)");
  }
  return n.str;
}

constexpr const char* kCommandsExpected =
    "the path of a command stream (.jsonl), relative to the scene file, or null for none";

std::string commands(const Node& n, const std::string& field) {
  if (n.kind == Kind::kNull) {
    return "";
  }
  if (n.kind != Kind::kString) {
    fail_type(n, field, kCommandsExpected);
  }
  const std::string& s = n.str;
  if (s.empty()) {
    fail(n.pos, field, std::string("must not be empty (expected ") + kCommandsExpected + ")");
  }
  if (s.size() > kMaxSketchCommandsPath) {
    fail(n.pos, field,
         "path too long: " + std::to_string(s.size()) + " bytes (expected at most " +
             std::to_string(kMaxSketchCommandsPath) + ")");
  }
  if (s.find('\0') != std::string::npos) {
    fail(n.pos, field, "a path must not contain a NUL character (\\u0000)");
  }
  return s;
}

constexpr const char* kStyleExpected = "the string \"glow\", \"paint\" or \"lit\"";

core::SketchStyle style(const Node& n, const std::string& field) {
  if (n.kind != Kind::kString) {
    fail_type(n, field, kStyleExpected);
  }
  core::SketchStyle s{};
  if (!core::style_from_name(n.str, s)) {
    fail(
        n.pos, field,
        "unknown style \"" + printable(n.str, 40) + "\" (expected \"glow\", \"paint\" or \"lit\")");
  }
  return s;
}

/// The older spelling of "style": "additive" is "glow", "paint" is "paint".
core::SketchStyle compositing(const Node& n, const std::string& field) {
  if (n.kind != Kind::kString) {
    fail_type(n, field, "the string \"additive\" or \"paint\"");
  }
  if (n.str == "additive") {
    return core::SketchStyle::kGlow;
  }
  if (n.str == "paint") {
    return core::SketchStyle::kPaint;
  }
  fail(n.pos, field,
       "unknown compositing \"" + printable(n.str, 40) +
           "\" (expected \"additive\" or \"paint\"; \"style\" also has \"lit\")");
}

core::Fog3D fog(const Node& n, const std::string& field) {
  const Obj o(n, field, {"density", "start", "color"},
              "an object {\"density\": per metre, \"start\": metres, \"color\": ...}");
  core::Fog3D f;
  if (const Node* x = o.get("density")) {
    f.density = number_in(*x, o.child("density"), 0.0, 100.0, Lo::kClosed, " per metre");
  }
  if (const Node* x = o.get("start")) {
    f.start = number_in(*x, o.child("start"), -kMaxSketchCoordinate, kMaxSketchCoordinate,
                        Lo::kClosed, " m");
  }
  if (const Node* x = o.get("color"); x != nullptr && x->kind != Kind::kNull) {
    f.has_color = true;
    f.color = json::color(*x, o.child("color"));
  }
  return f;
}

core::Ground3D ground(const Node& n, const std::string& field) {
  const Obj o(n, field, {"on", "grid", "spacing", "shadow"},
              "an object {\"grid\": true, \"spacing\": metres, \"shadow\": 0..1}");
  core::Ground3D g;
  g.on = true;
  if (const Node* x = o.get("on")) {
    g.on = json::boolean(*x, o.child("on"));
  }
  if (const Node* x = o.get("grid")) {
    g.grid = json::boolean(*x, o.child("grid"));
  }
  if (const Node* x = o.get("spacing")) {
    g.spacing = number_in(*x, o.child("spacing"), 0.0, 1000.0, Lo::kOpen, " m");
  }
  if (const Node* x = o.get("shadow")) {
    g.shadow = number_in(*x, o.child("shadow"), 0.0, 1.0);
  }
  return g;
}

void read_view(const Node& n, core::View3D& v, const BackgroundFiles* files) {
  const Obj o(n, "view",
              {"target", "yaw", "pitch", "distance", "fov", "orbit", "size", "fps", "background",
               "exposure", "diameter", "style", "compositing", "fog", "ground"},
              "an object {\"target\": [x, y, z], \"yaw\": degrees, \"distance\": metres, ...}");
  if (const Node* x = o.get("target")) {
    v.target = point3(*x, o.child("target"));
  }
  if (const Node* x = o.get("yaw")) {
    v.yaw_deg = number_in(*x, o.child("yaw"), -360.0, 360.0, Lo::kClosed, " degrees");
  }
  if (const Node* x = o.get("pitch")) {
    v.pitch_deg = number_in(*x, o.child("pitch"), -89.0, 89.0, Lo::kClosed, " degrees");
  }
  if (const Node* x = o.get("distance")) {
    v.distance = number_in(*x, o.child("distance"), 0.0, kMaxSketchCoordinate, Lo::kOpen, " m");
  }
  if (const Node* x = o.get("fov")) {
    v.fov_deg = number_in(*x, o.child("fov"), 5.0, 150.0, Lo::kClosed, " degrees");
  }
  if (const Node* x = o.get("orbit")) {
    v.orbit_deg_per_s = number_in(*x, o.child("orbit"), -360.0, 360.0, Lo::kClosed, " degrees/s");
  }
  if (const Node* x = o.get("size")) {
    const json::PixelSize px = json::pixel_size(*x, o.child("size"));
    v.pixels_w = px.w;
    v.pixels_h = px.h;
  }
  if (const Node* x = o.get("fps")) {
    v.fps = number_in(*x, o.child("fps"), 1.0, 240.0);
  }
  if (const Node* x = o.get("background")) {
    read_background(*x, o.child("background"), v.background, v.backdrop, files);
  }
  if (const Node* x = o.get("exposure")) {
    v.exposure = number_in(*x, o.child("exposure"), 0.0, 1000.0, Lo::kOpen);
  }
  if (const Node* x = o.get("diameter")) {
    v.diameter = number_in(*x, o.child("diameter"), 0.0, 10.0, Lo::kOpen, " m");
  }
  const Node* st = o.get("style");
  if (st != nullptr) {
    v.style = style(*st, o.child("style"));
  }
  if (const Node* x = o.get("compositing")) {
    if (st != nullptr) {
      fail(x->pos, o.child("compositing"),
           "give \"style\" or its older name \"compositing\", not both");
    }
    v.style = compositing(*x, o.child("compositing"));
  }
  if (const Node* x = o.get("fog")) {
    v.fog = fog(*x, o.child("fog"));
  }
  if (const Node* x = o.get("ground")) {
    v.ground = ground(*x, o.child("ground"));
  }
}

SketchSceneFile read_sketch_scene(const Node& root, const BackgroundFiles* files) {
  const Obj top(root, "", {"name", "sketch", "view", "duration"},
                "an object with the sketch scene: {\"sketch\": {...}, \"view\": {...}, ...}");
  SketchSceneFile file;

  if (const Node* n = top.get("name")) {
    file.name = json::string_value(*n, "name", "a string");
  }

  {
    const Obj o(top.require("sketch", "an object {\"volume\": ..., \"cell_size\": ..., ...}"),
                "sketch", {"volume", "cell_size", "capacity", "seed", "preset", "commands"},
                "an object {\"volume\": ..., \"cell_size\": ..., \"preset\": ..., ...}");
    if (const Node* v = o.get("volume")) {
      file.volume = volume(*v, o.child("volume"));
    }
    if (const Node* v = o.get("cell_size")) {
      file.cell_size =
          number_in(*v, o.child("cell_size"), 0.0, kMaxSketchCellSize, Lo::kOpen, " m");
    }
    if (const Node* v = o.get("capacity")) {
      file.capacity = static_cast<std::uint32_t>(
          json::integer_in(*v, o.child("capacity"), 1, int(kMaxSketchCapacity)));
    }
    if (const Node* v = o.get("seed")) {
      file.seed = json::uinteger_in(*v, o.child("seed"), 0, kMaxSketchSeed);
    }
    if (const Node* v = o.get("preset")) {
      file.preset = preset(*v, o.child("preset"));
    }
    if (const Node* v = o.get("commands")) {
      file.commands = commands(*v, o.child("commands"));
    }
  }

  if (const Node* n = top.get("view")) {
    read_view(*n, file.view, files);
    if (files != nullptr) file.background_image = *files->image;
  }

  if (const Node* n = top.get("duration")) {
    file.duration = number_in(*n, "duration", 0.0, 3600.0, Lo::kOpen, " s");
  }
  return file;
}

/// A string value, or null for "none".
void put_optional_string(std::string& out, const std::string& s) {
  if (s.empty()) {
    out += "null";
  } else {
    put_string(out, s);
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------

bool is_sketch_scene_text(std::string_view text) {
  if (text.size() > kLimits.max_bytes) {
    return false;
  }
  try {
    const Node root = json::parse_document(text, kLimits);
    if (root.kind != Kind::kObject) {
      return false;
    }
    for (const json::Member& m : root.members) {
      if (m.key == "sketch") {
        return true;
      }
    }
    return false;
  } catch (...) {  // json::Failure (malformed text) or std::bad_alloc: not for this reader
    return false;
  }
}

namespace {

core::Result<SketchSceneFile> parse_sketch_scene_in(std::string_view text,
                                                    const std::string& name_for_errors,
                                                    const BackgroundFiles* files) {
  return json::read_document<SketchSceneFile>(
      text, name_for_errors, kLimits, "the sketch scene",
      [&](const Node& root, const std::string&) -> core::Result<SketchSceneFile> {
        SketchSceneFile file = read_sketch_scene(root, files);
        file.path = name_for_errors;
        return file;
      });
}

}  // namespace

core::Result<SketchSceneFile> parse_sketch_scene(std::string_view text,
                                                 const std::string& name_for_errors) {
  return parse_sketch_scene_in(text, name_for_errors, nullptr);
}

core::Result<SketchSceneFile> load_sketch_scene(const std::string& path) {
  std::shared_ptr<const Image> image;
  const BackgroundFiles files{std::filesystem::path(path).parent_path(), &image};
  return json::load_file(path, kMaxSceneFileBytes,
                         [&](std::string_view text, const std::string& p) {
                           return parse_sketch_scene_in(text, p, &files);
                         });
}

std::string to_json(const SketchSceneFile& file) {
  const core::View3D& v = file.view;
  std::string s = "{\n  \"name\": ";
  put_string(s, file.name);
  s += ",\n  \"sketch\": {";
  s += "\n    \"volume\": {\"min\": " + vec(file.volume.lo) + ", \"max\": " + vec(file.volume.hi) +
       "}";
  s += ",\n    \"cell_size\": " + num(file.cell_size);
  s += ",\n    \"capacity\": " + std::to_string(file.capacity);
  s += ",\n    \"seed\": " + std::to_string(file.seed);
  s += ",\n    \"preset\": ";
  put_optional_string(s, file.preset);
  s += ",\n    \"commands\": ";
  put_optional_string(s, file.commands);
  s += "\n  },\n  \"view\": {";
  s += "\n    \"target\": " + vec(v.target);
  s += ",\n    \"yaw\": " + num(v.yaw_deg);
  s += ",\n    \"pitch\": " + num(v.pitch_deg);
  s += ",\n    \"distance\": " + num(v.distance);
  s += ",\n    \"fov\": " + num(v.fov_deg);
  s += ",\n    \"orbit\": " + num(v.orbit_deg_per_s);
  s += ",\n    \"size\": [" + std::to_string(v.pixels_w) + ", " + std::to_string(v.pixels_h) + "]";
  s += ",\n    \"fps\": " + num(v.fps);
  s += ",\n    \"background\": " + background_json(v.background, v.backdrop);
  s += ",\n    \"exposure\": " + num(v.exposure);
  s += ",\n    \"diameter\": " + num(v.diameter);
  s += ",\n    \"style\": \"" + std::string(core::style_name(v.style)) + "\"";
  s += ",\n    \"fog\": {\"density\": " + num(v.fog.density) + ", \"start\": " + num(v.fog.start) +
       ", \"color\": " + (v.fog.has_color ? json::color_text(v.fog.color) : "null") + "}";
  s += ",\n    \"ground\": {\"on\": " + std::string(v.ground.on ? "true" : "false") +
       ", \"grid\": " + (v.ground.grid ? "true" : "false") +
       ", \"spacing\": " + num(v.ground.spacing) + ", \"shadow\": " + num(v.ground.shadow) + "}";
  s += "\n  },\n  \"duration\": " + num(file.duration);
  s += "\n}\n";
  return s;
}

sketch3d::PresetLoader preset_loader(std::vector<std::string> dirs) {
  return [dirs = std::move(dirs)](const std::string& name) -> core::Result<sketch3d::Preset> {
    std::string searched;
    for (const std::string& dir : dirs) {
      const std::filesystem::path p = std::filesystem::path(dir) / (name + ".json");
      std::error_code ec;
      if (std::filesystem::exists(p, ec)) return load_preset(p.string());
      searched += (searched.empty() ? "" : " or ") + dir;
    }
    return core::Error{"no preset \"" + json::printable(name, 64) + "\" in " + searched};
  };
}

core::Result<sketch3d::Sketch> create_sketch(const SketchSceneFile& file,
                                             const sketch3d::PresetLoader& loader) {
  sketch3d::Preset preset;
  if (!file.preset.empty()) {
    auto p = loader(file.preset);
    if (!p) return core::Error{"preset: " + p.error().message};
    preset = std::move(p).value();
  }
  sketch3d::EngineParams engine;
  engine.volume = file.volume;
  engine.cell_size = file.cell_size;
  engine.capacity = file.capacity;
  auto created = sketch3d::Sketch::create(engine, preset, file.seed);
  if (!created) return created.error();
  created.value().set_preset_loader(loader);
  return created;
}

}  // namespace flowsculpt::io
