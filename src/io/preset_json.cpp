#include "io/preset_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "io/nlohmann_text.hpp"

// nlohmann::json (3.11) checks the syntax and builds the tree; it records no positions for
// keys or values. Once the text is known to be valid JSON, a small scanner below walks it
// again and records the line of every key and array element under its path
// ("brush.modulations[1].weight"), and finds keys given twice (nlohmann keeps the last one
// silently). The schema check then reports each problem at the line of the field it names.
// Internally a failure is thrown as `Failure` and caught in parse_preset(); nothing thrown
// leaves this file.

namespace flowsculpt::io {
namespace json = core::json;
namespace {

using Json = nlohmann::json;
using core::Rgba8;
using sketch3d::FloatParam;
using sketch3d::ModSource;
using sketch3d::ModTarget;
using sketch3d::Modulation;
using sketch3d::Preset;

struct Failure {
  std::uint32_t line = 0;  ///< 0: no position (file-level problem)
  std::string text;        ///< "FIELD: what" or "syntax error: what"
};

// ------------------------------------------------------------------------------------------
// Text for messages: whatever echoes input is printable and short, so a message stays one line.

/// core/json_reader's escaping (\n, \r, \t, \xNN), cut after max_len bytes of input.
std::string printable(std::string_view s, std::size_t max_len = 80) {
  return json::printable(s, max_len);
}

std::string in_quotes(std::string_view s) {
  std::string out(1, '"');
  out += printable(s);
  out += '"';
  return out;
}

std::string fmt(double v) {
  std::array<char, 40> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("?");
}

std::string fmt(float v) {
  std::array<char, 40> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("null");
}


const char* type_of(const Json& j) { return json_type_name(j).data(); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// ------------------------------------------------------------------------------------------
// Positions: the line of every key and array element of an already valid JSON text.

std::string join(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}
std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

class PositionScan {
 public:
  /// `text` must be valid JSON (checked by nlohmann before).
  explicit PositionScan(std::string_view text) : s_(text) {
    skip_ws();
    lines_[""] = line_;
    value("");
    while (!stack_.empty()) {
      skip_ws();
      const char c = s_[i_];
      if (c == ',') {
        ++i_;
        continue;
      }
      if (c == '}' || c == ']') {
        ++i_;
        stack_.pop_back();
        continue;
      }
      Frame& f = stack_.back();
      if (f.object) {
        const std::uint32_t key_line = line_;
        const std::string key = string();
        const std::string path = join(f.path, key);
        if (!f.keys.insert(key).second && duplicate_.empty()) {
          duplicate_ = path;
          duplicate_line_ = key_line;
        }
        lines_.try_emplace(path, key_line);
        skip_ws();
        ++i_;  // ':'
        skip_ws();
        value(path);  // may push: f is not used after this
      } else {
        const std::string path = index_path(f.path, f.count++);
        lines_.try_emplace(path, line_);
        value(path);
      }
    }
  }

  /// Line of the key (or array element) at `path`; the closest enclosing one if unknown.
  std::uint32_t line(std::string path) const {
    for (;;) {
      if (const auto it = lines_.find(path); it != lines_.end()) {
        return it->second;
      }
      const std::size_t cut = path.find_last_of(".[");
      if (cut == std::string::npos) {
        return lines_.at("");
      }
      path.resize(cut);
    }
  }
  const std::string& duplicate() const { return duplicate_; }
  std::uint32_t duplicate_line() const { return duplicate_line_; }
  int max_depth() const { return max_depth_; }
  std::uint32_t too_deep_line() const { return too_deep_line_; }

 private:
  struct Frame {
    bool object = false;
    std::string path;
    std::size_t count = 0;
    std::set<std::string> keys;
  };

  void skip_ws() {
    while (i_ < s_.size() &&
           (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      line_ += s_[i_] == '\n';
      ++i_;
    }
  }

  void value(const std::string& path) {
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      ++i_;
      stack_.push_back(Frame{c == '{', path, 0, {}});
      if (int(stack_.size()) > max_depth_) {
        max_depth_ = int(stack_.size());
        if (max_depth_ > kMaxPresetJsonDepth && too_deep_line_ == 0) {
          too_deep_line_ = line_;
        }
      }
    } else if (c == '"') {
      (void)string();
    } else {
      while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '}' && s_[i_] != ']' && s_[i_] != ' ' &&
             s_[i_] != '\t' && s_[i_] != '\n' && s_[i_] != '\r') {
        ++i_;
      }
    }
  }

  static unsigned hex4(std::string_view h) {
    unsigned v = 0;
    for (char c : h) {
      v = v * 16 + unsigned(c >= 'a' ? c - 'a' + 10 : c >= 'A' ? c - 'A' + 10 : c - '0');
    }
    return v;
  }

  static void put_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  /// Reads a string at i_ (valid JSON), decoding escapes as nlohmann does.
  std::string string() {
    std::string out;
    ++i_;  // opening quote
    while (s_[i_] != '"') {
      if (s_[i_] != '\\') {
        out += s_[i_++];
        continue;
      }
      const char e = s_[i_ + 1];
      i_ += 2;
      switch (e) {
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = hex4(s_.substr(i_, 4));
          i_ += 4;
          if (cp >= 0xD800 && cp <= 0xDBFF) {  // valid JSON: a low surrogate follows
            const std::uint32_t lo = hex4(s_.substr(i_ + 2, 4));
            i_ += 6;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          put_utf8(out, cp);
          break;
        }
        default:  // '"', '\\', '/'
          out += e;
      }
    }
    ++i_;  // closing quote
    return out;
  }

  std::string_view s_;
  std::size_t i_ = 0;
  std::uint32_t line_ = 1;
  std::vector<Frame> stack_;
  std::unordered_map<std::string, std::uint32_t> lines_;
  std::string duplicate_;
  std::uint32_t duplicate_line_ = 0;
  int max_depth_ = 0;
  std::uint32_t too_deep_line_ = 0;
};

// ------------------------------------------------------------------------------------------
// The schema.

constexpr std::array<std::string_view, 5> kTopKeys = {"version", "description", "brush", "fluid",
                                                      "tools"};
constexpr std::array<std::string_view, 5> kModKeys = {"source", "target", "weight", "offset",
                                                      "color"};

class Reader {
 public:
  explicit Reader(const PositionScan& pos) : pos_(pos) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Failure{pos_.line(path), printable(path, 200) + ": " + what};
  }

  [[noreturn]] void wrong_type(const std::string& path, const Json& j,
                               const std::string& expected) const {
    fail(path, std::string("wrong type: got ") + type_of(j) + " (expected " + expected + ")");
  }

  /// Checks that `j` is an object whose keys are all in `allowed`.
  void object(const Json& j, const std::string& path, std::span<const std::string_view> allowed,
              const std::string& expected) const {
    if (!j.is_object()) {
      wrong_type(path.empty() ? "top level" : path, j, expected);
    }
    for (const auto& [key, value] : j.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) {
        continue;
      }
      std::string list;
      std::string_view best;
      std::size_t best_d = 3;  // suggest a key at most 2 edits away
      for (std::string_view a : allowed) {
        list += (list.empty() ? "" : ", ") + std::string(a);
        if (const std::size_t d = edit_distance(key, a); d < best_d) {
          best_d = d;
          best = a;
        }
      }
      std::string what = "unknown key (";
      if (!best.empty()) {
        what += "did you mean \"" + std::string(best) + "\"?; ";
      }
      fail(join(path, key), what + "expected one of " + list + ")");
    }
  }

  float number(const Json& j, const std::string& path, const FloatParam& p) const {
    if (!j.is_number()) {
      wrong_type(path, j, "a number in " + sketch3d::range_text(p));
    }
    const double v = j.get<double>();
    const bool ok = (p.lo_open ? v > double(p.lo) : v >= double(p.lo)) && v <= double(p.hi);
    if (!ok) {
      fail(path, "must be in " + sketch3d::range_text(p) + ", got " + fmt(v));
    }
    const float f = float(v);  // e.g. 1e-50 is > 0 but rounds to 0 in single precision
    if (!(p.lo_open ? f > p.lo : f >= p.lo) || !(f <= p.hi)) {
      fail(path, "must be in " + sketch3d::range_text(p) + ", got " + fmt(v) + " (" + fmt(f) +
                     " in single precision)");
    }
    return f;
  }

  float number_in(const Json& j, const std::string& path, float lo, float hi,
                  const std::string& unit) const {
    std::string range(1, '[');  // built in steps: g++ 12 warns falsely (-Wrestrict) on "[" + …
    range += fmt(lo);
    range += ", ";
    range += fmt(hi);
    range += ']';
    if (!unit.empty()) (range += ' ') += unit;
    if (!j.is_number()) {
      wrong_type(path, j, "a number in " + range);
    }
    const double v = j.get<double>();
    if (!(v >= double(lo) && v <= double(hi))) {
      fail(path, "must be in " + range + ", got " + fmt(v));
    }
    return float(v);
  }

  bool boolean(const Json& j, const std::string& path) const {
    if (!j.is_boolean()) {
      wrong_type(path, j, "true or false");
    }
    return j.get<bool>();
  }

  static constexpr const char* kColorExpected =
      "a colour \"#rrggbb\", \"#rrggbbaa\", [r, g, b] or [r, g, b, a] with 0-255 channels";

  Rgba8 color(const Json& j, const std::string& path) const {
    if (j.is_string()) {
      const std::string& s = j.get_ref<const std::string&>();
      const auto hex = [](char c) -> int {
        return c >= '0' && c <= '9'   ? c - '0'
               : c >= 'a' && c <= 'f' ? c - 'a' + 10
               : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                      : -1;
      };
      bool ok = (s.size() == 7 || s.size() == 9) && s[0] == '#';
      std::array<std::uint8_t, 4> ch = {0, 0, 0, 255};
      for (std::size_t k = 0; ok && k + 1 < s.size(); k += 2) {
        const int hi = hex(s[k + 1]);
        const int lo = k + 2 < s.size() ? hex(s[k + 2]) : -1;
        ok = hi >= 0 && lo >= 0;
        if (ok) {
          ch[k / 2] = std::uint8_t(hi * 16 + lo);
        }
      }
      if (!ok) {
        fail(path, "invalid colour " + in_quotes(s) + " (expected \"#rrggbb\" or \"#rrggbbaa\")");
      }
      return {ch[0], ch[1], ch[2], ch[3]};
    }
    if (j.is_array()) {
      if (j.size() != 3 && j.size() != 4) {
        fail(path, "must have 3 or 4 channels, got " + std::to_string(j.size()) + " (expected " +
                       kColorExpected + ")");
      }
      std::array<std::uint8_t, 4> ch = {0, 0, 0, 255};
      for (std::size_t k = 0; k < j.size(); ++k) {
        const Json& c = j[k];
        const std::string cp = index_path(path, k);
        if (!c.is_number_integer() && !c.is_number_unsigned()) {
          if (c.is_number()) {
            fail(cp, "must be an integer in [0, 255], got " + fmt(c.get<double>()));
          }
          wrong_type(cp, c, "an integer in [0, 255]");
        }
        const auto v = c.get<std::int64_t>();
        if (c.is_number_unsigned() ? c.get<std::uint64_t>() > 255u : (v < 0 || v > 255)) {
          fail(cp, "must be an integer in [0, 255], got " + c.dump());
        }
        ch[k] = std::uint8_t(v);
      }
      return {ch[0], ch[1], ch[2], ch[3]};
    }
    wrong_type(path, j, kColorExpected);
  }

  template <class E, std::size_t N>
  E name(const Json& j, const std::string& path, const std::array<E, N>& all) const {
    std::string list;
    for (E e : all) {
      list += (list.empty() ? "" : ", ") + std::string(sketch3d::to_string(e));
    }
    if (!j.is_string()) {
      wrong_type(path, j, "one of " + list);
    }
    const std::string& s = j.get_ref<const std::string&>();
    for (E e : all) {
      if (sketch3d::to_string(e) == s) {
        return e;
      }
    }
    fail(path, "unknown value " + in_quotes(s) + " (expected one of " + list + ")");
  }

  Preset read(const Json& root) const {
    object(
        root, "", kTopKeys,
        "an object {\"description\": ..., \"brush\": {...}, \"fluid\": {...}, \"tools\": {...}}");
    Preset p;
    if (const auto it = root.find("version"); it != root.end()) {
      if (!it->is_number_integer() && !it->is_number_unsigned()) {
        wrong_type("version", *it, "the integer " + std::to_string(kPresetFormatVersion));
      }
      if (it->get<std::int64_t>() != kPresetFormatVersion) {
        fail("version", "unsupported format version " + it->dump() + " (this program reads " +
                            std::to_string(kPresetFormatVersion) + ")");
      }
    }
    if (const auto it = root.find("description"); it != root.end()) {
      if (!it->is_string()) {
        wrong_type("description", *it, "one line of text");
      }
      p.description = it->get<std::string>();
      if (p.description.size() > sketch3d::kMaxDescriptionBytes) {
        fail("description", "longer than " + std::to_string(sketch3d::kMaxDescriptionBytes) +
                                " bytes (expected one line of text)");
      }
      for (char c : p.description) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
          fail("description", "must be one line of text (no control characters)");
        }
      }
    }
    for (std::string_view section : {"brush", "fluid", "tools"}) {
      const auto it = root.find(std::string(section));
      if (it == root.end()) {
        continue;
      }
      read_section(*it, std::string(section), p);
    }
    return p;
  }

 private:
  void read_section(const Json& j, const std::string& section, Preset& p) const {
    // Allowed keys: the section's scalar parameters plus its non-scalar ones.
    std::vector<std::string_view> allowed;
    for (const FloatParam& fp : sketch3d::float_params()) {
      if (fp.section == section) {
        allowed.push_back(fp.key);
      }
    }
    if (section == "brush") {
      allowed.insert(allowed.begin() + 1, "color");
      allowed.push_back("modulations");
    } else if (section == "fluid") {
      allowed.insert(allowed.begin() + 3, "settling");
    }
    object(j, section, allowed, "an object {\"" + std::string(allowed.front()) + "\": ..., ...}");
    for (const FloatParam& fp : sketch3d::float_params()) {
      if (fp.section != section) {
        continue;
      }
      if (const auto it = j.find(std::string(fp.key)); it != j.end()) {
        fp.ref(p) = number(*it, join(section, fp.key), fp);
      }
    }
    if (section == "brush") {
      if (const auto it = j.find("color"); it != j.end()) {
        p.brush.color = color(*it, "brush.color");
      }
      if (const auto it = j.find("modulations"); it != j.end()) {
        p.brush.modulations = modulations(*it, "brush.modulations");
      }
    } else if (section == "fluid") {
      if (const auto it = j.find("settling"); it != j.end()) {
        p.fluid.settling = boolean(*it, "fluid.settling");
      }
    }
  }

  std::vector<Modulation> modulations(const Json& j, const std::string& path) const {
    if (!j.is_array()) {
      wrong_type(path, j, "an array of {\"source\": ..., \"target\": ..., ...}");
    }
    if (j.size() > sketch3d::kMaxModulations) {
      fail(path, "at most " + std::to_string(sketch3d::kMaxModulations) + " modulations, got " +
                     std::to_string(j.size()));
    }
    std::vector<Modulation> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string mp = index_path(path, i);
      const Json& m = j[i];
      object(m, mp, kModKeys,
             "an object {\"source\": ..., \"target\": ..., \"weight\": ..., \"offset\" or "
             "\"color\": ...}");
      Modulation mod;
      const auto src = m.find("source");
      if (src == m.end()) {
        fail(mp + ".source",
             "missing required key (expected one of joystick_x, joystick_y, "
             "velocity, pressure)");
      }
      mod.source = name(*src, mp + ".source", sketch3d::kAllModSources);
      const auto tgt = m.find("target");
      if (tgt == m.end()) {
        fail(mp + ".target",
             "missing required key (expected one of size, density, color, "
             "blow_strength)");
      }
      mod.target = name(*tgt, mp + ".target", sketch3d::kAllModTargets);
      if (const auto w = m.find("weight"); w != m.end()) {
        mod.weight = number_in(*w, mp + ".weight", 0.0f, 1.0f, "");
      }
      const auto off = m.find("offset");
      const auto col = m.find("color");
      if (mod.target == ModTarget::kColor) {
        if (off != m.end()) {
          fail(mp + ".offset", "not used by the \"color\" target (it takes a target \"color\")");
        }
        if (col == m.end()) {
          fail(mp + ".color", "missing required key for the \"color\" target (expected " +
                                  std::string(kColorExpected) + ")");
        }
        mod.color = color(*col, mp + ".color");
      } else {
        if (col != m.end()) {
          fail(mp + ".color", "only the \"color\" target takes a colour (\"" +
                                  std::string(sketch3d::to_string(mod.target)) +
                                  "\" takes an \"offset\")");
        }
        if (off == m.end()) {
          fail(mp + ".offset", "missing required key for the \"" +
                                   std::string(sketch3d::to_string(mod.target)) +
                                   "\" target (expected the offset A_m of eq. 5)");
        }
        float lim = sketch3d::kMaxBlowOffset;
        std::string unit;
        if (mod.target == ModTarget::kSize) {
          lim = sketch3d::kMaxSizeOffset;
          unit = "m";
        } else if (mod.target == ModTarget::kDensity) {
          lim = sketch3d::kMaxDensityOffset;
          unit = "(particles/m)^(1/3)";
        }
        mod.offset = number_in(*off, mp + ".offset", -lim, lim, unit);
      }
      out.push_back(mod);
    }
    return out;
  }

  const PositionScan& pos_;
};

/// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 4: syntax error
/// while parsing value - unexpected ']'; expected ..." → "unexpected ']'; expected ...".
std::string syntax_detail(std::string_view w) {
  if (const std::size_t col = w.find("column "); col != std::string_view::npos) {
    if (const std::size_t colon = w.find(": ", col); colon != std::string_view::npos) {
      w.remove_prefix(colon + 2);
    }
  }
  constexpr std::string_view kWhile = "syntax error while parsing ";
  if (w.substr(0, kWhile.size()) == kWhile) {
    if (const std::size_t dash = w.find(" - "); dash != std::string_view::npos) {
      w.remove_prefix(dash + 3);
    }
  }
  return printable(w, 200);
}

std::uint32_t line_at(std::string_view text, std::size_t off) {
  off = std::min(off, text.size());
  return 1 + std::uint32_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(off), '\n'));
}

// ------------------------------------------------------------------------------------------
// Writing.

std::string color_text(Rgba8 c) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "\"#";
  const std::uint8_t ch[4] = {c.r, c.g, c.b, c.a};
  for (int k = 0; k < (c.a == 255 ? 3 : 4); ++k) {
    s += kHex[ch[k] >> 4];
    s += kHex[ch[k] & 15];
  }
  return s + "\"";
}

void put_section_params(std::string& s, const Preset& p, std::string_view section, bool& first) {
  for (const FloatParam& fp : sketch3d::float_params()) {
    if (fp.section != section) {
      continue;
    }
    s += first ? "\n    " : ",\n    ";
    first = false;
    s += "\"" + std::string(fp.key) + "\": " + fmt(fp.get(p));
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------

core::Result<Preset> parse_preset(std::string_view text, const std::string& name_for_errors) {
  const std::string name = printable(name_for_errors, 4096);
  try {
    if (text.size() > kMaxPresetFileBytes) {
      return core::Error{name + ": file too large: " + std::to_string(text.size()) +
                         " bytes (expected at most 1 MiB)"};
    }
    if (text.substr(0, 3) == "\xEF\xBB\xBF") {
      text.remove_prefix(3);  // a UTF-8 byte order mark, as some editors write
    }
    Json root;
    try {
      root = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/true,
                         /*ignore_comments=*/false);
    } catch (const Json::parse_error& e) {
      const std::size_t off = e.byte == 0 ? 0 : e.byte - 1;
      if (off + 1 < text.size() && text[off] == '/' &&
          (text[off + 1] == '/' || text[off + 1] == '*')) {
        throw Failure{line_at(text, off), "syntax error: comments are not allowed in JSON"};
      }
      throw Failure{line_at(text, off), "syntax error: " + syntax_detail(e.what())};
    } catch (const Json::out_of_range& e) {
      // 406: "number overflow parsing '1e400'".
      const std::string_view w(e.what());
      const std::size_t open = w.find('\'');
      const std::size_t close = w.rfind('\'');
      const std::string_view token = open != std::string_view::npos && close > open
                                         ? w.substr(open + 1, close - open - 1)
                                         : std::string_view();
      const std::size_t at = token.empty() ? std::string_view::npos : text.find(token);
      throw Failure{at == std::string_view::npos ? 0u : line_at(text, at),
                    "syntax error: number " + printable(token, 60) +
                        " is too large (expected a finite number)"};
    }
    const PositionScan pos(text);
    if (pos.too_deep_line() != 0) {
      throw Failure{pos.too_deep_line(), "syntax error: nesting deeper than " +
                                             std::to_string(kMaxPresetJsonDepth) + " levels"};
    }
    if (!pos.duplicate().empty()) {
      throw Failure{pos.duplicate_line(),
                    printable(pos.duplicate(), 200) + ": duplicate key (each key once)"};
    }
    Preset p = Reader(pos).read(root);
    if (const core::Status st = sketch3d::validate(p); !st.ok()) {
      return core::Error{name + ": " + st.error().message};  // not reachable for parsed input
    }
    return p;
  } catch (const Failure& f) {
    return core::Error{name + (f.line != 0 ? ":" + std::to_string(f.line) : std::string()) + ": " +
                       f.text};
  } catch (const std::bad_alloc&) {
    return core::Error{name + ": out of memory while reading the preset"};
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot read the preset: " + printable(e.what(), 200)};
  }
}

core::Result<Preset> load_preset(const std::string& path) {
  auto text = json::read_file(path, kMaxPresetFileBytes);  // the scene files' reader
  if (!text) return text.error();
  return parse_preset(text.value(), path);
}

std::string preset_to_json(const Preset& p) {
  std::string s = "{\n  \"version\": " + std::to_string(kPresetFormatVersion);
  s += ",\n  \"description\": " +
       Json(p.description).dump(-1, ' ', false, Json::error_handler_t::replace);
  s += ",\n  \"brush\": {";
  // size first, then the colour, then the other scalars and the modulations.
  s += "\n    \"size\": " + fmt(p.brush.size);
  s += ",\n    \"color\": " + color_text(p.brush.color);
  for (const FloatParam& fp : sketch3d::float_params()) {
    if (fp.section == "brush" && fp.key != "size") {
      s += ",\n    \"" + std::string(fp.key) + "\": " + fmt(fp.get(p));
    }
  }
  s += ",\n    \"modulations\": [";
  for (std::size_t i = 0; i < p.brush.modulations.size(); ++i) {
    const Modulation& m = p.brush.modulations[i];
    s += i == 0 ? "\n      " : ",\n      ";
    s += "{\"source\": \"" + std::string(sketch3d::to_string(m.source)) + "\", \"target\": \"" +
         std::string(sketch3d::to_string(m.target)) + "\", \"weight\": " + fmt(m.weight);
    s += m.target == ModTarget::kColor ? ", \"color\": " + color_text(m.color)
                                       : ", \"offset\": " + fmt(m.offset);
    s += "}";
  }
  s += p.brush.modulations.empty() ? "]" : "\n    ]";
  s += "\n  },\n  \"fluid\": {";
  bool first = true;
  for (const FloatParam& fp : sketch3d::float_params()) {
    if (fp.section != "fluid") {
      continue;
    }
    if (fp.key == "diffusion_time") {
      s += ",\n    \"settling\": " + std::string(p.fluid.settling ? "true" : "false");
    }
    s += first ? "\n    " : ",\n    ";
    first = false;
    s += "\"" + std::string(fp.key) + "\": " + fmt(fp.get(p));
  }
  s += "\n  },\n  \"tools\": {";
  first = true;
  put_section_params(s, p, "tools", first);
  s += "\n  }\n}\n";
  return s;
}

core::Status save_preset(const std::string& path, const Preset& preset) {
  if (const core::Status st = sketch3d::validate(preset); !st.ok()) {
    return core::Error{printable(path, 4096) + ": cannot save preset: " + st.error().message};
  }
  const std::string text = preset_to_json(preset);
  return core::write_file_atomic(path, text);
}

}  // namespace flowsculpt::io
