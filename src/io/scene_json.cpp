#include "io/scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "core/param_json.hpp"
#include "io/background_json.hpp"

// The strict JSON parser, the schema helpers (Obj, number_in, color, ...) and the one-line
// error format are shared with the sketch scene reader: core/json_reader.hpp. Internally a
// failure is thrown as json::Failure and caught in json::read_document(); no exception leaves
// this file.

namespace flowsculpt::io {
namespace json = core::json;
namespace {

using core::Box2;
using core::Rgba8;
using core::Vec2;
using json::color;
using json::color_text;
using json::fail;
using json::fail_type;
using json::fmt;
using json::index_path;
using json::Kind;
using json::Lo;
using json::Node;
using json::Num;
using json::num;
using json::number_in;
using json::number_value_in;
using json::Obj;
using json::printable;
using json::put_string;
using json::vec;
using json::vec2;

constexpr json::Limits kLimits{kMaxSceneFileBytes, kMaxSceneJsonDepth, kMaxSceneJsonValues};

// ------------------------------------------------------------------------------------------
// Reading the schema from the tree. Every check names the field by its path in the file
// ("fluid[2].box.min[0]") and points at the value (or, for key errors, at the key).

/// Positions are bounded so that float arithmetic on them stays meaningful.
constexpr double kMaxCoordinate = 1.0e6;  // [m]

Vec2 point(const Node& n, const std::string& field) {
  return vec2(n, field, kMaxCoordinate, "a point in metres");
}

constexpr const char* kBoxExpected = "{\"min\": [x, y], \"max\": [x, y]} in metres";

Box2 box(const Node& n, const std::string& field) {
  const Obj o(n, field, {"min", "max"}, kBoxExpected);
  Box2 b;
  b.lo = point(o.require("min", "[x, y] in metres"), o.child("min"));
  const Node& max_node = o.require("max", "[x, y] in metres");
  b.hi = point(max_node, o.child("max"));
  if (!(b.hi.x > b.lo.x && b.hi.y > b.lo.y)) {
    fail(max_node.pos, o.child("max"),
         "must be greater than min in both x and y, got min " + fmt(b.lo) + ", max " + fmt(b.hi));
  }
  return b;
}

constexpr const char* kPolygonExpected = "an array of at least 3 points [[x, y], ...] in metres";

std::vector<Vec2> polygon(const Node& n, const std::string& field) {
  if (n.kind != Kind::kArray) {
    fail_type(n, field, kPolygonExpected);
  }
  if (n.items.size() < 3) {
    fail(n.pos, field,
         "must have at least 3 points, got " + std::to_string(n.items.size()) + " (expected " +
             kPolygonExpected + ")");
  }
  std::vector<Vec2> pts;
  pts.reserve(n.items.size());
  for (std::size_t k = 0; k < n.items.size(); ++k) {
    pts.push_back(point(n.items[k], index_path(field, k)));
  }
  return pts;
}

std::string box_text(const Box2& b) { return fmt(b.lo) + ".." + fmt(b.hi); }

constexpr double kMaxContainerSize = 1000.0;      // [m] per axis
constexpr double kMaxParticlesPerAxis = 20000.0;  // container size / spacing

/// "container" and "spacing": the box, and a spacing that gives 4 to kMaxParticlesPerAxis
/// particles along each side.
void read_container_and_spacing(const Obj& top, sph2d::SceneDesc& sc) {
  const Node& n = top.require("container", kBoxExpected);
  sc.container = box(n, "container");
  const float w = sc.container.width();
  const float h = sc.container.height();
  if (double(w) > kMaxContainerSize || double(h) > kMaxContainerSize) {
    fail(n.pos, "container",
         "must be at most " + fmt(kMaxContainerSize) + " m on each side, got " + fmt(w) +
             " m x " + fmt(h) + " m");
  }
  const Node& sn = top.require("spacing", "a particle spacing in metres in [0.0001, 1]");
  const Num spacing = number_value_in(sn, "spacing", 1e-4, 1.0, Lo::kClosed, " m");
  sc.spacing = spacing.f;
  // The text's own value, with a little slack for the float rounding of the container.
  const double side = double(std::max(w, h));
  const double per_axis = side / spacing.d;
  if (per_axis > kMaxParticlesPerAxis * (1.0 + 1e-6)) {
    fail(sn.pos, "spacing",
         "too small for the container: " + fmt(std::max(w, h)) + " m / " + printable(sn.raw, 32) +
             " m = " + fmt(std::round(per_axis)) + " particles along an axis (expected at most " +
             fmt(kMaxParticlesPerAxis) + ")");
  }
  if (double(std::min(w, h)) < 4.0 * double(sc.spacing)) {
    fail(sn.pos, "spacing",
         "too large for the container: " + fmt(std::min(w, h)) + " m / " + printable(sn.raw, 32) +
             " m is less than 4 spacings (expected at most " + fmt(std::min(w, h) / 4.0f) +
             " m)");
  }
}

/// "physics": every key optional.
void read_physics(const Node& node, sph2d::Physics& ph) {
  const Obj o(node, "physics",
              {"rest_density", "gravity", "viscosity", "expected_speed", "artificial_viscosity",
               "wall_friction", "solver"},
              "an object {\"rest_density\": ..., \"gravity\": [gx, gy], ...}");
  if (const Node* v = o.get("rest_density")) {
    ph.rest_density = number_in(*v, o.child("rest_density"), 1.0, 1e5, Lo::kClosed, " kg/m^3");
  }
  // Gravity and viscosity are live parameters: rows of sph2d::shape_params() (with their
  // file_field "physics.gravity[0]", "physics.viscosity").
  sph2d::ShapeParams unused;
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    if (r.name == "viscosity") {
      if (const Node* v = o.get("viscosity")) r.ref(unused, ph) = json::param_value(*v, std::string(r.file_field), r);
    } else if (r.physics) {
      const Node* g = o.get("gravity");
      if (g == nullptr) continue;
      if (g->kind != Kind::kArray || g->items.size() != 2) fail_type(*g, o.child("gravity"), "[gx, gy] in m/s^2");
      const Node& item = g->items[r.name == "gravity_x" ? 0 : 1];
      r.ref(unused, ph) = json::param_value(item, std::string(r.file_field), r);
    }
  }
  if (const Node* v = o.get("expected_speed")) {
    ph.expected_speed =
        number_in(*v, o.child("expected_speed"), 0.0, 1000.0, Lo::kClosed, " m/s");
  }
  if (const Node* v = o.get("artificial_viscosity")) {
    ph.artificial_viscosity = number_in(*v, o.child("artificial_viscosity"), 0.0, 1.0);
  }
  if (const Node* v = o.get("wall_friction")) {
    ph.wall_friction = number_in(*v, o.child("wall_friction"), 0.0, 1.0);
  }
  if (const Node* v = o.get("solver")) {
    if (v->kind != Kind::kString) {
      fail_type(*v, o.child("solver"), std::string("one of the strings ") + sph2d::kSolverNames);
    }
    if (!sph2d::solver_from_name(v->str, ph.solver)) {
      fail(v->pos, o.child("solver"),
           "unknown solver \"" + printable(v->str, 40) + "\" (expected " + sph2d::kSolverNames + ")");
    }
  }
}

/// "shape": the shape-design operators' parameters, every key optional: the ShapeParams rows of
/// sph2d::shape_params(), each in its row's range.
void read_shape(const Node& node, sph2d::ShapeParams& params) {
  std::vector<std::string_view> keys;
  for (const sph2d::ShapeParam& r : sph2d::shape_params())
    if (!r.physics) keys.push_back(r.name);
  const Obj o(node, "shape", keys, "an object {\"attraction\": ..., \"scale_rate\": ..., ...}");
  sph2d::Physics unused;
  for (const sph2d::ShapeParam& r : sph2d::shape_params())
    if (!r.physics)
      if (const Node* v = o.get(r.name)) r.ref(params, unused) = json::param_value(*v, o.child(r.name), r);
}

std::string shape_json(const sph2d::ShapeParams& params) {
  // Only what differs from the defaults, so that scenes without a "shape" write none.
  std::string s;
  const sph2d::Physics unused;
  for (const sph2d::ShapeParam& r : sph2d::shape_params()) {
    if (r.physics || sph2d::param_value(r, params, unused) == r.def) continue;
    s += (s.empty() ? "\n    \"" : ",\n    \"") + std::string(r.name) + "\": " + num(sph2d::param_value(r, params, unused));
  }
  return s.empty() ? s : ",\n  \"shape\": {" + s + "\n  }";
}

/// "fluid": at least one box or polygon, each inside the container.
void read_fluid(const Obj& top, sph2d::SceneDesc& sc) {
  const char* expected =
      "an array of {\"box\": {...}, \"color\": ...} or {\"polygon\": [[x, y], ...], "
      "\"color\": ...}";
  const Node& n = top.require("fluid", expected);
  if (n.kind != Kind::kArray) {
    fail_type(n, "fluid", expected);
  }
  if (n.items.empty()) {
    fail(n.pos, "fluid",
         "must hold at least one fluid box or polygon (expected " + std::string(expected) + ")");
  }
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    const std::string path = index_path("fluid", i);
    const Obj o(n.items[i], path, {"box", "polygon", "color"},
                "an object {\"box\": {...}} or {\"polygon\": [...]} with an optional "
                "\"color\"");
    const Node* bn = o.get("box");
    const Node* pn = o.get("polygon");
    if (bn == nullptr && pn == nullptr) {
      fail(o.node().pos, path,
           "missing required key \"box\" or \"polygon\" (expected one of them)");
    }
    if (bn != nullptr && pn != nullptr) {
      fail(pn->pos, o.child("polygon"),
           "a fluid entry has either \"box\" or \"polygon\", not both");
    }
    Rgba8 col = sph2d::FluidBlock{}.color;
    if (const Node* cn = o.get("color")) {
      col = color(*cn, o.child("color"));
    }
    if (bn != nullptr) {
      const Box2 b = box(*bn, o.child("box"));
      if (!(sc.container.contains(b.lo) && sc.container.contains(b.hi))) {
        fail(bn->pos, o.child("box"),
             "must lie inside the container " + box_text(sc.container) + ", got " + box_text(b));
      }
      sc.blocks.push_back(sph2d::FluidBlock{b, col});
    } else {
      const std::string pp = o.child("polygon");
      std::vector<Vec2> pts = polygon(*pn, pp);
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (!sc.container.contains(pts[k])) {
          fail(
              pn->items[k].pos, index_path(pp, k),
              "must lie inside the container " + box_text(sc.container) + ", got " + fmt(pts[k]));
        }
      }
      sc.polygons.push_back(sph2d::FluidPolygon{std::move(pts), col});
    }
  }
}

/// "obstacles": polygons.
void read_obstacles(const Node& n, sph2d::SceneDesc& sc) {
  const char* expected = "an array of {\"polygon\": [[x, y], ...]}";
  if (n.kind != Kind::kArray) {
    fail_type(n, "obstacles", expected);
  }
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    const std::string path = index_path("obstacles", i);
    const Obj o(n.items[i], path, {"polygon"}, "an object {\"polygon\": [[x, y], ...]}");
    const Node& pn = o.require("polygon", kPolygonExpected);
    sc.obstacles.push_back(sph2d::Obstacle{polygon(pn, o.child("polygon"))});
  }
}

/// "stripes": the width and at least one colour.
void read_stripes(const Node& n, sph2d::SceneDesc& sc) {
  const Obj o(n, "stripes", {"width", "colors"},
              "an object {\"width\": metres, \"colors\": [colour, ...]}");
  sc.stripes.enabled = true;
  if (const Node* v = o.get("width")) {
    sc.stripes.width = number_in(*v, o.child("width"), 0.0, kMaxContainerSize, Lo::kOpen, " m");
  }
  const char* expected = "an array of at least one colour";
  const Node& cn = o.require("colors", expected);
  if (cn.kind != Kind::kArray) {
    fail_type(cn, o.child("colors"), expected);
  }
  if (cn.items.empty()) {
    fail(cn.pos, o.child("colors"), "must hold at least one colour");
  }
  for (std::size_t k = 0; k < cn.items.size(); ++k) {
    sc.stripes.colors.push_back(color(cn.items[k], index_path(o.child("colors"), k)));
  }
}

/// "view": every key optional; the default frames the container with a 5% margin per side.
void read_view(const Obj& top, const sph2d::SceneDesc& sc, core::View2D& v,
               const BackgroundFiles* ctx) {
  const Node* center = nullptr;
  const Node* width = nullptr;
  if (const Node* n = top.get("view")) {
    const Obj o(*n, "view",
                {"center", "width", "size", "background", "fps", "splat_scale", "look"},
                "an object {\"center\": [x, y], \"width\": metres, \"size\": [w, h], ...}");
    center = o.get("center");
    width = o.get("width");
    if (center != nullptr) {
      v.center = point(*center, o.child("center"));
    }
    if (width != nullptr) {
      v.width = number_in(*width, o.child("width"), 0.0, kMaxCoordinate, Lo::kOpen, " m");
    }
    if (const Node* s = o.get("size")) {
      const json::PixelSize px = json::pixel_size(*s, o.child("size"));
      v.pixels_w = px.w;
      v.pixels_h = px.h;
    }
    if (const Node* b = o.get("background")) {
      read_background(*b, o.child("background"), v.background, v.backdrop, ctx);
    }
    if (const Node* f = o.get("fps")) {
      v.fps = number_in(*f, o.child("fps"), 1.0, 240.0);
    }
    if (const Node* s = o.get("splat_scale")) {
      v.splat_scale = number_in(*s, o.child("splat_scale"), 0.5, 6.0);
    }
    if (const Node* l = o.get("look")) {
      const std::string expected = std::string("one of the strings ") + core::kLook2DList;
      if (l->kind != Kind::kString) fail_type(*l, o.child("look"), expected);
      if (!core::look_from_name(l->str, v.look)) {
        fail(l->pos, o.child("look"),
             "unknown look \"" + printable(l->str, 40) + "\" (expected " + core::kLook2DList + ")");
      }
    }
  }
  const Box2& c = sc.container;
  if (center == nullptr) {
    v.center = (c.lo + c.hi) * 0.5f;
  }
  if (width == nullptr) {
    const float aspect = float(v.pixels_w) / float(v.pixels_h);
    v.width = 1.1f * std::max(c.width(), c.height() * aspect);
  }
}

SceneFile read_scene(const Node& root, const BackgroundFiles* ctx) {
  const Obj top(root, "",
                {"name", "container", "spacing", "physics", "shape", "fluid", "obstacles", "stripes",
                 "view", "duration", "settle", "max_particles"},
                "an object with the scene: {\"container\": ..., \"spacing\": ..., \"fluid\": "
                "[...], ...}");
  SceneFile file;
  sph2d::SceneDesc& sc = file.scene;

  if (const Node* n = top.get("name")) {
    if (n->kind != Kind::kString) {
      fail_type(*n, "name", "a string");
    }
    sc.name = n->str;
  }

  read_container_and_spacing(top, sc);
  if (const Node* n = top.get("physics")) read_physics(*n, sc.physics);
  if (const Node* n = top.get("shape")) read_shape(*n, file.shape);
  read_fluid(top, sc);
  if (const Node* n = top.get("obstacles")) read_obstacles(*n, sc);
  if (const Node* n = top.get("stripes")) read_stripes(*n, sc);
  read_view(top, sc, file.view, ctx);
  if (ctx != nullptr) file.background_image = *ctx->image;

  if (const Node* n = top.get("settle")) {
    sc.settle = number_in(*n, "settle", 0.0, 60.0, Lo::kClosed, " s");
  }
  if (const Node* n = top.get("duration")) {
    file.duration = number_in(*n, "duration", 0.0, 3600.0, Lo::kOpen, " s");
  }
  if (const Node* n = top.get("max_particles")) {
    sc.max_particles =
        std::uint32_t(json::integer_in(*n, "max_particles", 1, int(sph2d::kMaxParticlesLimit)));
  }
  return file;
}

// ------------------------------------------------------------------------------------------
// Writing.

std::string box_json(const Box2& b) {
  return "{\"min\": " + vec(b.lo) + ", \"max\": " + vec(b.hi) + "}";
}

/// Short polygons on one line, long ones one point per line.
std::string polygon_json(const std::vector<Vec2>& pts, const std::string& indent) {
  std::string s = "[";
  const bool wrap = pts.size() > 6;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k > 0) {
      s += ",";
    }
    if (wrap) {
      s += "\n" + indent + "  ";
    } else if (k > 0) {
      s += " ";
    }
    s += vec(pts[k]);
  }
  if (wrap) {
    s += "\n" + indent;
  }
  return s + "]";
}

}  // namespace

// ------------------------------------------------------------------------------------------

namespace {

core::Result<SceneFile> parse_scene_in(std::string_view text, const std::string& name_for_errors,
                                       const BackgroundFiles* ctx) {
  return json::read_document<SceneFile>(
      text, name_for_errors, kLimits, "the scene",
      [&](const Node& root, const std::string& name) -> core::Result<SceneFile> {
        SceneFile file = read_scene(root, ctx);
        file.path = name_for_errors;
        const core::Status valid = sph2d::validate(file.scene);
        if (!valid.ok()) {
          return core::Error{name + ": " + printable(valid.error().message, 400)};
        }
        return file;
      });
}

}  // namespace

core::Result<SceneFile> parse_scene(std::string_view text, const std::string& name_for_errors) {
  return parse_scene_in(text, name_for_errors, nullptr);
}

core::Result<SceneFile> load_scene(const std::string& path) {
  core::Result<std::string> text = json::read_file(path, kMaxSceneFileBytes);
  if (!text.ok()) {
    return text.error();
  }
  std::shared_ptr<const Image> image;
  const BackgroundFiles ctx{std::filesystem::path(path).parent_path(), &image};
  return parse_scene_in(text.value(), path, &ctx);
}

std::string to_json(const SceneFile& file) {
  const sph2d::SceneDesc& sc = file.scene;
  const sph2d::Physics& ph = sc.physics;
  const core::View2D& v = file.view;
  std::string s = "{\n  \"name\": ";
  put_string(s, sc.name);
  s += ",\n  \"container\": " + box_json(sc.container);
  s += ",\n  \"spacing\": " + num(sc.spacing);
  s += ",\n  \"physics\": {";
  s += "\n    \"rest_density\": " + num(ph.rest_density);
  s += ",\n    \"gravity\": " + vec(ph.gravity);
  s += ",\n    \"viscosity\": " + num(ph.viscosity);
  s += ",\n    \"expected_speed\": " + num(ph.expected_speed);
  s += ",\n    \"artificial_viscosity\": " + num(ph.artificial_viscosity);
  s += ",\n    \"wall_friction\": " + num(ph.wall_friction);
  s += std::string(",\n    \"solver\": \"") + sph2d::solver_name(ph.solver) + "\"";
  s += "\n  }" + shape_json(file.shape) + ",\n  \"fluid\": [";
  bool first = true;
  for (const sph2d::FluidBlock& b : sc.blocks) {
    s += first ? "\n    " : ",\n    ";
    first = false;
    s += "{\"box\": " + box_json(b.box) + ", \"color\": " + color_text(b.color) + "}";
  }
  for (const sph2d::FluidPolygon& p : sc.polygons) {
    s += first ? "\n    " : ",\n    ";
    first = false;
    s += "{\"polygon\": " + polygon_json(p.points, "    ") + ", \"color\": " + color_text(p.color) +
         "}";
  }
  s += first ? "]" : "\n  ]";
  s += ",\n  \"obstacles\": [";
  first = true;
  for (const sph2d::Obstacle& o : sc.obstacles) {
    s += first ? "\n    " : ",\n    ";
    first = false;
    s += "{\"polygon\": " + polygon_json(o.points, "    ") + "}";
  }
  s += first ? "]" : "\n  ]";
  if (sc.stripes.enabled) {
    s += ",\n  \"stripes\": {\"width\": " + num(sc.stripes.width) + ", \"colors\": [";
    for (std::size_t k = 0; k < sc.stripes.colors.size(); ++k) {
      if (k > 0) {
        s += ", ";
      }
      s += color_text(sc.stripes.colors[k]);
    }
    s += "]}";
  }
  s += ",\n  \"view\": {";
  s += "\n    \"center\": " + vec(v.center);
  s += ",\n    \"width\": " + num(v.width);
  s += ",\n    \"size\": [" + std::to_string(v.pixels_w) + ", " + std::to_string(v.pixels_h) + "]";
  s += ",\n    \"background\": " + background_json(v.background, v.backdrop);
  s += ",\n    \"fps\": " + num(v.fps);
  s += ",\n    \"splat_scale\": " + num(v.splat_scale);
  s += ",\n    \"look\": \"" + std::string(core::look_name(v.look)) + "\"";
  s += "\n  },\n  \"duration\": " + num(file.duration);
  s += ",\n  \"settle\": " + num(sc.settle);
  if (sc.max_particles != 0) {
    s += ",\n  \"max_particles\": " + std::to_string(sc.max_particles);
  }
  s += "\n}\n";
  return s;
}

core::Status save_scene(const std::string& path, const SceneFile& file) {
  const std::string text = to_json(file);
  const core::Status st = core::write_file_atomic(path, text);
  if (!st.ok()) {
    // The message starts with the raw path; name the file printably, like the other errors here.
    const std::string msg = st.error().message;
    if (msg.compare(0, path.size(), path) == 0) {
      return core::Error{printable(path) + printable(std::string_view(msg).substr(path.size()))};
    }
    return core::Error{printable(msg)};
  }
  return {};
}

}  // namespace flowsculpt::io
