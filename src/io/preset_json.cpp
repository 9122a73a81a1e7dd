#include "io/preset_json.hpp"

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "core/param_json.hpp"

// The strict positioned reader of every file a person writes (core/json_reader.hpp): the text
// is parsed once into a tree that knows the line and column of every key and value, and the
// schema below walks it. Every problem is one line "FILE:LINE:COL: FIELD: what", at the value
// (or, for key errors, at the key); no exception leaves json::read_document().

namespace flowsculpt::io {
namespace json = core::json;
namespace {

using json::fail;
using json::fail_type;
using json::Kind;
using json::Node;
using json::Obj;
using json::printable;
using sketch3d::FloatParam;
using sketch3d::ModTarget;
using sketch3d::Modulation;
using sketch3d::Preset;

constexpr json::Limits kLimits{kMaxPresetFileBytes, kMaxPresetJsonDepth, kMaxPresetJsonValues};

/// The keys of a section in file order: its scalar parameters (sketch3d::float_params(), the
/// one description of them) with the other keys in their places. Read and written alike.
std::vector<std::string_view> section_keys(std::string_view section) {
  std::vector<std::string_view> keys;
  for (const FloatParam& fp : sketch3d::float_params()) {
    if (fp.section == section) {
      keys.push_back(fp.key());
    }
  }
  if (section == "brush") {
    keys.insert(keys.begin() + 1, "color");
    keys.push_back("modulations");
  }
  return keys;
}

/// The scalar parameter `key` of `section`, or nullptr for the section's other keys.
const FloatParam* param_of(std::string_view section, std::string_view key) {
  for (const FloatParam& fp : sketch3d::float_params()) {
    if (fp.section == section && fp.key() == key) {
      return &fp;
    }
  }
  return nullptr;
}

// ------------------------------------------------------------------------------------------
// Reading.

Modulation modulation(const Node& n, const std::string& path) {
  const Obj o(n, path, {"source", "target", "weight", "offset", "color"},
              "an object {\"source\": ..., \"target\": ..., \"weight\": ..., \"offset\" or "
              "\"color\": ...}");
  Modulation mod;
  const auto named = [&](const char* key, const auto& table) {
    return json::named(o.require(key, "one of " + core::name_list(table)), o.child(key), table);
  };
  mod.source = named("source", sketch3d::kModSourceNames);
  mod.target = named("target", sketch3d::kModTargetNames);
  const std::string target(sketch3d::to_string(mod.target));
  if (const Node* w = o.get("weight")) {
    mod.weight = json::number_in(*w, o.child("weight"), 0.0, 1.0);
  }
  const Node* off = o.get("offset");
  const Node* col = o.get("color");
  if (mod.target == ModTarget::kColor) {
    if (off != nullptr) {
      fail(off->pos, o.child("offset"),
           "not used by the \"color\" target (it takes a target \"color\")");
    }
    if (col == nullptr) {
      fail(n.pos, o.child("color"),
           std::string("missing required key for the \"color\" target (expected ") +
               json::kColorExpected + ")");
    }
    mod.color = json::color(*col, o.child("color"));
    return mod;
  }
  if (col != nullptr) {
    fail(col->pos, o.child("color"),
         "only the \"color\" target takes a colour (\"" + target + "\" takes an \"offset\")");
  }
  if (off == nullptr) {
    fail(n.pos, o.child("offset"),
         "missing required key for the \"" + target +
             "\" target (expected the offset A_m of eq. 5)");
  }
  const double lim = sketch3d::max_offset(mod.target);
  const std::string_view u = sketch3d::offset_unit(mod.target);
  std::string unit;  // appended, not " " + ...: g++ 12 warns wrongly (-Wrestrict)
  if (!u.empty()) unit.append(" ").append(u);
  mod.offset = json::number_in(*off, o.child("offset"), -lim, lim, json::Lo::kClosed, unit.c_str());
  return mod;
}

std::vector<Modulation> modulations(const Node& n, const std::string& path) {
  if (n.kind != Kind::kArray) {
    fail_type(n, path, "an array of {\"source\": ..., \"target\": ..., ...}");
  }
  if (n.items.size() > sketch3d::kMaxModulations) {
    fail(n.pos, path,
         "at most " + std::to_string(sketch3d::kMaxModulations) + " modulations, got " +
             std::to_string(n.items.size()));
  }
  std::vector<Modulation> out;
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    out.push_back(modulation(n.items[i], json::index_path(path, i)));
  }
  return out;
}

void read_section(const Node& n, std::string_view section, Preset& p) {
  const std::vector<std::string_view> keys = section_keys(section);
  const Obj o(n, std::string(section), keys,
              "an object {\"" + std::string(keys.front()) + "\": ..., ...}");
  for (std::string_view key : keys) {
    const Node* v = o.get(key);
    if (v == nullptr) {
      continue;
    }
    const std::string field = o.child(key);
    if (key == "color") {
      p.brush.color = json::color(*v, field);
    } else if (key == "modulations") {
      p.brush.modulations = modulations(*v, field);
    } else {
      const FloatParam& fp = *param_of(section, key);
      fp.set(p, json::param_value(*v, field, fp));
    }
  }
}

Preset read_preset(const Node& root) {
  const Obj top(
      root, "", {"version", "description", "brush", "fluid", "tools"},
      "an object {\"description\": ..., \"brush\": {...}, \"fluid\": {...}, \"tools\": {...}}");
  Preset p;
  if (const Node* v = top.get("version")) {
    // An integer as written (1.0 or 1e0 is not a version number).
    const std::string version = std::to_string(kPresetFormatVersion);
    if (v->kind != Kind::kNumber || v->raw.find_first_of(".eE") != std::string_view::npos) {
      fail_type(*v, "version", "the integer " + version);
    }
    if (v->raw != version) {
      fail(v->pos, "version",
           "unsupported format version " + printable(v->raw, 32) + " (this program reads " +
               version + ")");
    }
  }
  if (const Node* d = top.get("description")) {
    p.description = json::string_value(*d, "description", "one line of text");
    if (p.description.size() > sketch3d::kMaxDescriptionBytes) {
      fail(d->pos, "description",
           "longer than " + std::to_string(sketch3d::kMaxDescriptionBytes) +
               " bytes (expected one line of text)");
    }
    for (char c : p.description) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
        fail(d->pos, "description", "must be one line of text (no control characters)");
      }
    }
  }
  for (const char* section : {"brush", "fluid", "tools"}) {
    if (const Node* s = top.get(section)) {
      read_section(*s, section, p);
    }
  }
  return p;
}

// ------------------------------------------------------------------------------------------
// Writing.

std::string modulations_text(const std::vector<Modulation>& mods) {
  std::string s = "[";
  for (std::size_t i = 0; i < mods.size(); ++i) {
    const Modulation& m = mods[i];
    s += i == 0 ? "\n      " : ",\n      ";
    s += "{\"source\": \"" + std::string(sketch3d::to_string(m.source)) + "\", \"target\": \"" +
         std::string(sketch3d::to_string(m.target)) + "\", \"weight\": " + json::num(m.weight);
    s += m.target == ModTarget::kColor ? ", \"color\": " + json::color_text(m.color)
                                       : ", \"offset\": " + json::num(m.offset);
    s += "}";
  }
  return s + (mods.empty() ? "]" : "\n    ]");
}

}  // namespace

// ------------------------------------------------------------------------------------------

core::Result<Preset> parse_preset(std::string_view text, const std::string& name_for_errors) {
  return json::read_document<Preset>(
      text, name_for_errors, kLimits, "the preset",
      [](const Node& root, const std::string& name) -> core::Result<Preset> {
        Preset p = read_preset(root);
        if (const core::Status st = sketch3d::validate(p); !st.ok()) {
          return core::Error{name + ": " + st.error().message};  // not reachable for parsed input
        }
        return p;
      });
}

core::Result<Preset> load_preset(const std::string& path) {
  return json::load_file(path, kMaxPresetFileBytes, parse_preset);
}

std::string preset_to_json(const Preset& p) {
  std::string s = "{\n  \"version\": " + std::to_string(kPresetFormatVersion);
  s += ",\n  \"description\": ";
  json::put_string(s, p.description);
  for (std::string_view section : {"brush", "fluid", "tools"}) {
    s += ",\n  \"" + std::string(section) + "\": {";
    const char* sep = "\n    \"";
    for (std::string_view key : section_keys(section)) {
      (s += sep) += key;
      s += "\": ";
      sep = ",\n    \"";
      if (key == "color") {
        s += json::color_text(p.brush.color);
      } else if (key == "modulations") {
        s += modulations_text(p.brush.modulations);
      } else {
        const FloatParam& fp = *param_of(section, key);
        s += fp.kind == core::ParamKind::kToggle ? (fp.get(p) != 0.0f ? "true" : "false")
                                                 : json::num(fp.get(p));
      }
    }
    s += "\n  }";
  }
  s += "\n}\n";
  return s;
}

core::Status save_preset(const std::string& path, const Preset& preset) {
  if (const core::Status st = sketch3d::validate(preset); !st.ok()) {
    return core::Error{printable(path) + ": cannot save preset: " + st.error().message};
  }
  return core::write_file_atomic(path, preset_to_json(preset));
}

}  // namespace flowsculpt::io
