// studio.json (settings.hpp): read with core::json's positioned reader, written atomically.
#include "settings.hpp"

#include <filesystem>
#include <span>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "io/xdg.hpp"

namespace flowsculpt::studio {

namespace json = core::json;
using json::Node;
using json::Obj;

namespace {

constexpr std::size_t kMaxBytes = 64 * 1024;
constexpr json::Limits kLimits{kMaxBytes, 8, 4096};

Settings::Window read_window(const Node& n) {
  const Obj w(n, "window", {"position", "size"}, "an object {\"position\": [x, y], \"size\": [w, h]}");
  Settings::Window out;
  if (const Node* p = w.get("position")) {
    const core::Vec2 v = json::vec2(*p, w.child("position"), 1e5, "a screen position in pixels");
    out.x = int(v.x), out.y = int(v.y);
  }
  const Node& size = w.require("size", "[width, height] in screen pixels");
  if (size.kind != json::Kind::kArray || size.items.size() != 2)
    json::fail_type(size, w.child("size"), "[width, height] in screen pixels");
  out.width = json::integer_in(size.items[0], json::index_path(w.child("size"), 0), 320, 8192);
  out.height = json::integer_in(size.items[1], json::index_path(w.child("size"), 1), 240, 8192);
  return out;
}

Settings::SketchLook read_sketch_look(const Node& n) {
  const Obj s(n, "sketch", {"style", "exposure", "fog", "floor"},
              "an object {\"style\": ..., \"exposure\": ..., \"fog\": ..., \"floor\": ...}");
  Settings::SketchLook out;
  if (const Node* v = s.get("style")) {
    const char* expected = "glow, paint or lit";
    if (!core::style_from_name(json::string_value(*v, s.child("style"), expected), out.style))
      json::fail_unknown(*v, s.child("style"), "style", expected);
  }
  if (const Node* v = s.get("exposure")) out.exposure = json::number_in(*v, s.child("exposure"), 0.0, 1000.0, json::Lo::kOpen);
  if (const Node* v = s.get("fog")) out.fog = json::number_in(*v, s.child("fog"), 0.0, 100.0, json::Lo::kClosed, " per metre");
  if (const Node* v = s.get("floor")) out.floor = json::boolean(*v, s.child("floor"));
  return out;
}

Settings read_settings(const Node& root) {
  const Obj top(root, "", {"window", "mode", "panel", "shape", "sketch"},
                "an object {\"window\": ..., \"mode\": ..., \"panel\": ..., \"shape\": ..., \"sketch\": ...}");
  Settings s;
  if (const Node* v = top.get("window")) s.window = read_window(*v);
  if (const Node* v = top.get("mode")) {
    const std::string& mode = json::string_value(*v, "mode", "\"shape\" or \"sketch\"");
    if (mode != "shape" && mode != "sketch") json::fail_unknown(*v, "mode", "mode", "\"shape\" or \"sketch\"");
    s.mode = mode;
  }
  if (const Node* v = top.get("panel")) s.panel = json::boolean(*v, "panel");
  if (const Node* v = top.get("shape")) {
    const Obj shape(*v, "shape", {"look"}, "an object {\"look\": ...}");
    if (const Node* l = shape.get("look")) {
      core::Look2D look{};
      if (!core::look_from_name(json::string_value(*l, "shape.look", core::kLook2DList), look))
        json::fail_unknown(*l, "shape.look", "look", core::kLook2DList);
      s.shape_look = look;
    }
  }
  if (const Node* v = top.get("sketch")) s.sketch_look = read_sketch_look(*v);
  return s;
}

}  // namespace

std::string settings_path() {
  const std::string dir = io::xdg_app_dir("XDG_CONFIG_HOME", ".config");
  return dir.empty() ? dir : dir + "/studio.json";
}

core::Result<Settings> load_settings(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return Settings{};
  return json::load_file(path, kMaxBytes, [](std::string_view text, const std::string& name) {
    return json::read_document<Settings>(text, name, kLimits, "the studio settings",
                                         [](const Node& root, const std::string&) -> core::Result<Settings> {
                                           return read_settings(root);
                                         });
  });
}

std::string settings_json(const Settings& s) {
  std::string out = "{";
  const char* sep = "\n  ";
  auto key = [&](const char* k) {
    out.append(sep).append("\"").append(k).append("\": ");
    sep = ",\n  ";
  };
  if (s.window) {
    key("window");
    const Settings::Window& w = *s.window;
    out += "{\"position\": [" + std::to_string(w.x) + ", " + std::to_string(w.y) + "], \"size\": [" +
           std::to_string(w.width) + ", " + std::to_string(w.height) + "]}";
  }
  if (s.mode) key("mode"), json::put_string(out, *s.mode);
  if (s.panel) key("panel"), out += *s.panel ? "true" : "false";
  if (s.shape_look) key("shape"), out += "{\"look\": \"" + std::string(core::look_name(*s.shape_look)) + "\"}";
  if (s.sketch_look) {
    key("sketch");
    const Settings::SketchLook& l = *s.sketch_look;
    out += "{\"style\": \"" + std::string(core::style_name(l.style)) + "\", \"exposure\": " + json::num(l.exposure) +
           ", \"fog\": " + json::num(l.fog) + ", \"floor\": " + (l.floor ? "true" : "false") + "}";
  }
  return out + "\n}\n";
}

core::Status save_settings(const std::string& path, const Settings& s) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) return core::Error{path + ": cannot create its folder: " + ec.message()};
  const std::string text = settings_json(s);
  return core::write_file_atomic(path, std::span<const char>(text.data(), text.size()));
}

}  // namespace flowsculpt::studio
