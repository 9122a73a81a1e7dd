#include "core/json_reader.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

// The strict JSON reader of the scene files (moved here from scene_json.cpp unchanged, so that
// the 2D and 3D scene readers share one parser and one spelling of every message).

namespace flowsculpt::core::json {
namespace {

using core::Rgba8;
using core::Vec2;
using core::Vec3;

/// Shortest round-trip text of a number for messages (see fmt()).
template <class T>
std::string fmt_number(T v) {
  std::array<char, 64> buf{};
  const T a = std::fabs(v);
  const bool plain = a == T(0) || (a >= T(1e-5) && a < T(1e15));
  auto [end, ec] =
      plain ? std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed)
            : std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("?");
}

}  // namespace

std::string printable(std::string_view s, std::size_t max_len) {
  bool cut = false;
  if (s.size() > max_len) {
    std::size_t n = max_len;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) {
      --n;
    }
    s = s.substr(0, n);
    cut = true;
  }
  std::string out;
  out.reserve(s.size() + 8);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  if (cut) {
    out += "...";
  }
  return out;
}

std::string fmt(double v) { return fmt_number(v); }
std::string fmt(float v) { return fmt_number(v); }
std::string fmt(Vec2 v) { return "[" + fmt(v.x) + ", " + fmt(v.y) + "]"; }
std::string fmt(Vec3 v) { return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]"; }

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

namespace {

/// A strict RFC 8259 parser: no comments, no trailing commas, no NaN or Infinity, no leading
/// zeros, valid UTF-8 only, escapes checked (surrogate pairs combined, lone surrogates refused).
/// Accepts and skips a leading UTF-8 byte order mark.
class JsonParser {
 public:
  JsonParser(std::string_view text, const Limits& limits) : s_(text), limits_(limits) {}

  Node parse_document() {
    if (s_.size() >= 3 && s_.substr(0, 3) == "\xEF\xBB\xBF") {
      i_ = 3;
      cached_off_ = 3;  // the mark is invisible in editors: column 1 starts after it
    }
    skip_ws();
    if (i_ >= s_.size()) {
      fail_at(i_, "the file is empty (expected a JSON object)");
    }
    Node root = parse_value(0);
    skip_ws();
    if (i_ < s_.size()) {
      fail_at(i_, "unexpected " + describe(i_) +
                      " after the end of the JSON document (expected end of file)");
    }
    return root;
  }

 private:
  [[noreturn]] void fail_at(std::size_t off, const std::string& what) {
    throw Failure{pos_of(off), true, "syntax error: " + what};
  }

  /// Line and column of byte `off`. Requests are almost always increasing, so the count
  /// continues from the last one (linear in the file size overall).
  Pos pos_of(std::size_t off) {
    off = std::min(off, s_.size());
    if (off < cached_off_) {
      cached_off_ = 0;
      cached_ = Pos{};
    }
    for (; cached_off_ < off; ++cached_off_) {
      const auto c = static_cast<unsigned char>(s_[cached_off_]);
      if (c == '\n') {
        ++cached_.line;
        cached_.col = 1;
      } else if ((c & 0xC0) != 0x80) {
        ++cached_.col;
      }
    }
    return cached_;
  }

  /// What stands at `off`, for "unexpected ..." messages.
  std::string describe(std::size_t off) const {
    if (off >= s_.size()) {
      return "end of file";
    }
    const auto c = static_cast<unsigned char>(s_[off]);
    if (c >= 0x20 && c < 0x7F) {
      return std::string("'") + char(c) + "'";
    }
    return "byte " + printable(std::string_view(&s_[off], 1));
  }

  bool at(char c) const { return i_ < s_.size() && s_[i_] == c; }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }
  static bool is_word(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_' ||
           c == '+' || c == '-' || c == '.';
  }

  void skip_ws() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') {
        break;
      }
      ++i_;
    }
  }

  /// Reports what stands at i_ where a value was expected.
  [[noreturn]] void fail_no_value(const char* after) {
    if (i_ >= s_.size()) {
      fail_at(i_, std::string("unexpected end of file (expected a value") + after + ")");
    }
    const char c = s_[i_];
    if (c == '/' && i_ + 1 < s_.size() && (s_[i_ + 1] == '/' || s_[i_ + 1] == '*')) {
      fail_at(i_, "comments are not allowed in JSON");
    }
    if (c == '\'') {
      fail_at(i_, "strings must be in double quotes, not single quotes");
    }
    if (c == '.') {
      fail_at(i_, "invalid number (expected a digit before '.')");
    }
    if (c == '+') {
      fail_at(i_, "invalid number: a leading '+' is not allowed");
    }
    if (is_word(c)) {
      fail_bad_token(i_);
    }
    fail_at(i_, "unexpected " + describe(i_) + " (expected a value" + after + ")");
  }

  /// A bare word that is not true, false or null (NaN, Infinity, undefined, ...).
  [[noreturn]] void fail_bad_token(std::size_t start) {
    std::size_t end = start;
    while (end < s_.size() && is_word(s_[end]) && end - start < 32) {
      ++end;
    }
    const std::string word(s_.substr(start, end - start));
    std::string lower;
    for (char c : word) {
      if (c != '-' && c != '+') {
        lower += char((c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c);
      }
    }
    if (lower == "nan" || lower == "inf" || lower == "infinity") {
      fail_at(start, "invalid token '" + word +
                         "': JSON has no NaN or Infinity (expected a finite number)");
    }
    fail_at(start, "invalid token '" + word +
                       "' (expected a number, a string, true, false, null, an array or an "
                       "object)");
  }

  Node parse_value(int depth) {
    if (++values_ > limits_.max_values) {
      fail_at(i_, "too many values (limit " + std::to_string(limits_.max_values) + ")");
    }
    if (i_ >= s_.size()) {
      fail_no_value("");
    }
    Node n;
    n.pos = pos_of(i_);
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      if (depth + 1 > limits_.max_depth) {
        fail_at(i_, "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
      }
      if (c == '{') {
        parse_object(n, depth + 1);
      } else {
        parse_array(n, depth + 1);
      }
    } else if (c == '"') {
      n.kind = Kind::kString;
      n.str = parse_string();
    } else if (c == '-' || is_digit(c)) {
      n.kind = Kind::kNumber;
      n.raw = parse_number();
    } else if (s_.substr(i_, 4) == "true" && !(i_ + 4 < s_.size() && is_word(s_[i_ + 4]))) {
      n.kind = Kind::kBool;
      n.boolean = true;
      i_ += 4;
    } else if (s_.substr(i_, 5) == "false" && !(i_ + 5 < s_.size() && is_word(s_[i_ + 5]))) {
      n.kind = Kind::kBool;
      i_ += 5;
    } else if (s_.substr(i_, 4) == "null" && !(i_ + 4 < s_.size() && is_word(s_[i_ + 4]))) {
      i_ += 4;
    } else {
      fail_no_value("");
    }
    return n;
  }

  void parse_object(Node& n, int depth) {
    n.kind = Kind::kObject;
    if (opens_empty('}')) {
      return;
    }
    for (;;) {
      if (!at('"')) {
        if (at('}')) {
          fail_at(i_, "trailing comma before '}' (expected another key)");
        }
        if (at('\'')) {
          fail_at(i_, "keys must be in double quotes, not single quotes");
        }
        if (i_ < s_.size() && s_[i_] == '/') {
          fail_no_value("");
        }
        fail_at(i_, "unexpected " + describe(i_) + " (expected a key in double quotes)");
      }
      Member m;
      m.pos = pos_of(i_);
      m.key = parse_string();
      skip_ws();
      if (!at(':')) {
        fail_at(i_, "unexpected " + describe(i_) + " after a key (expected ':')");
      }
      ++i_;
      skip_ws();
      m.value = parse_value(depth);
      n.members.push_back(std::move(m));
      if (!another_element('}', "an object")) {
        return;
      }
    }
  }

  void parse_array(Node& n, int depth) {
    n.kind = Kind::kArray;
    if (opens_empty(']')) {
      return;
    }
    for (;;) {
      if (at(']')) {
        fail_at(i_, "trailing comma before ']' (expected another value)");
      }
      n.items.push_back(parse_value(depth));
      if (!another_element(']', "an array")) {
        return;
      }
    }
  }

  /// Steps past the opening '{' or '['; true (and past `close` too) when the object or array is
  /// empty.
  bool opens_empty(char close) {
    ++i_;
    skip_ws();
    if (!at(close)) {
      return false;
    }
    ++i_;
    return true;
  }

  /// After a member or an item: true past a ',' (another follows), false past `close` (the
  /// object or array ends); anything else fails, naming `what` ("an object").
  bool another_element(char close, const char* what) {
    skip_ws();
    if (at(',')) {
      ++i_;
      skip_ws();
      return true;
    }
    if (at(close)) {
      ++i_;
      return false;
    }
    fail_at(i_,
            "unexpected " + describe(i_) + " in " + what + " (expected ',' or '" + close + "')");
  }

  /// Length of the valid UTF-8 sequence at `off` (RFC 3629: no overlongs, no surrogates,
  /// nothing above U+10FFFF), or 0.
  std::size_t utf8_length(std::size_t off) const {
    const auto b = [&](std::size_t k) -> unsigned {
      return off + k < s_.size() ? static_cast<unsigned char>(s_[off + k]) : 0u;
    };
    const auto cont = [&](std::size_t k) { return (b(k) & 0xC0) == 0x80; };
    const unsigned c0 = b(0);
    if (c0 < 0x80) {
      return 1;
    }
    if (c0 >= 0xC2 && c0 <= 0xDF) {
      return cont(1) ? 2 : 0;
    }
    if (c0 >= 0xE0 && c0 <= 0xEF) {
      const unsigned c1 = b(1);
      const bool ok1 = c0 == 0xE0   ? (c1 >= 0xA0 && c1 <= 0xBF)
                       : c0 == 0xED ? (c1 >= 0x80 && c1 <= 0x9F)
                                    : cont(1);
      return ok1 && cont(2) ? 3 : 0;
    }
    if (c0 >= 0xF0 && c0 <= 0xF4) {
      const unsigned c1 = b(1);
      const bool ok1 = c0 == 0xF0   ? (c1 >= 0x90 && c1 <= 0xBF)
                       : c0 == 0xF4 ? (c1 >= 0x80 && c1 <= 0x8F)
                                    : cont(1);
      return ok1 && cont(2) && cont(3) ? 4 : 0;
    }
    return 0;
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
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

  /// Four hex digits at i_ (after "\u"); `esc` is where the escape started, for errors.
  std::uint32_t hex4(std::size_t esc) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      if (i_ >= s_.size()) {
        fail_at(esc, "unterminated \\u escape (expected 4 hex digits)");
      }
      const char c = s_[i_];
      std::uint32_t d = 0;
      if (c >= '0' && c <= '9') {
        d = std::uint32_t(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        d = std::uint32_t(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        d = std::uint32_t(c - 'A' + 10);
      } else {
        fail_at(esc, "invalid \\u escape (expected 4 hex digits)");
      }
      v = v * 16 + d;
      ++i_;
    }
    return v;
  }

  std::string parse_string() {
    const std::size_t start = i_;
    ++i_;  // opening quote
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) {
        fail_at(start, "unterminated string (expected a closing '\"')");
      }
      const auto c = static_cast<unsigned char>(s_[i_]);
      if (c == '"') {
        ++i_;
        return out;
      }
      if (c == '\\') {
        const std::size_t esc = i_;
        ++i_;
        if (i_ >= s_.size()) {
          fail_at(start, "unterminated string (expected a closing '\"')");
        }
        const char e = s_[i_++];
        switch (e) {
          case '"':
            out += '"';
            break;
          case '\\':
            out += '\\';
            break;
          case '/':
            out += '/';
            break;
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
            std::uint32_t cp = hex4(esc);
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (!(i_ + 1 < s_.size() && s_[i_] == '\\' && s_[i_ + 1] == 'u')) {
                fail_at(esc,
                        "unpaired high surrogate in \\u escape (expected a low "
                        "surrogate \\uDC00..\\uDFFF after it)");
              }
              i_ += 2;
              const std::uint32_t lo = hex4(esc);
              if (lo < 0xDC00 || lo > 0xDFFF) {
                fail_at(esc,
                        "unpaired high surrogate in \\u escape (expected a low "
                        "surrogate \\uDC00..\\uDFFF after it)");
              }
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
              fail_at(esc,
                      "unpaired low surrogate in \\u escape (expected a high surrogate "
                      "\\uD800..\\uDBFF before it)");
            }
            append_utf8(out, cp);
            break;
          }
          default:
            fail_at(esc, "invalid escape \\" + printable(std::string_view(&s_[i_ - 1], 1)) +
                             " (expected one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
        }
        continue;
      }
      if (c < 0x20) {
        if (c == '\n' || c == '\r') {
          fail_at(i_, "line break inside a string (expected \\n or a closing '\"')");
        }
        fail_at(i_, "control character " + printable(std::string_view(&s_[i_], 1)) +
                        " inside a string (expected it escaped as \\u00XX)");
      }
      const std::size_t len = utf8_length(i_);
      if (len == 0) {
        fail_at(i_, "invalid UTF-8 byte in a string (expected UTF-8 text)");
      }
      out.append(s_.substr(i_, len));
      i_ += len;
    }
  }

  /// RFC 8259 number grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
  std::string_view parse_number() {
    const std::size_t start = i_;
    if (at('-')) {
      ++i_;
    }
    if (i_ >= s_.size() || !is_digit(s_[i_])) {
      if (i_ < s_.size() && is_word(s_[i_])) {
        fail_bad_token(start);
      }
      fail_at(start, "invalid number (expected a digit after '-')");
    }
    if (s_[i_] == '0') {
      ++i_;
      if (i_ < s_.size() && is_digit(s_[i_])) {
        fail_at(start, "invalid number: leading zeros are not allowed");
      }
    } else {
      while (i_ < s_.size() && is_digit(s_[i_])) {
        ++i_;
      }
    }
    if (at('.')) {
      ++i_;
      if (i_ >= s_.size() || !is_digit(s_[i_])) {
        fail_at(start, "invalid number (expected a digit after '.')");
      }
      while (i_ < s_.size() && is_digit(s_[i_])) {
        ++i_;
      }
    }
    if (at('e') || at('E')) {
      ++i_;
      if (at('+') || at('-')) {
        ++i_;
      }
      if (i_ >= s_.size() || !is_digit(s_[i_])) {
        fail_at(start, "invalid number (expected a digit in the exponent)");
      }
      while (i_ < s_.size() && is_digit(s_[i_])) {
        ++i_;
      }
    }
    return s_.substr(start, i_ - start);
  }

  std::string_view s_;
  Limits limits_;
  std::size_t i_ = 0;
  std::size_t values_ = 0;
  std::size_t cached_off_ = 0;
  Pos cached_;
};

}  // namespace

Node parse_document(std::string_view text, const Limits& limits) {
  JsonParser parser(text, limits);
  return parser.parse_document();
}

// ------------------------------------------------------------------------------------------
// Reading the schema from the tree.

[[noreturn]] void fail(Pos pos, const std::string& field, const std::string& what) {
  throw Failure{pos, true, field + ": " + what};
}

std::string_view kind_name(Kind k) {
  using enum Kind;
  static constexpr Named<Kind> kNames[] = {{kNull, "null"},       {kBool, "a boolean"},
                                           {kNumber, "a number"}, {kString, "a string"},
                                           {kArray, "an array"},  {kObject, "an object"}};
  static_assert(names_every_value(kNames, kObject));
  return name_of(kNames, k);
}

[[noreturn]] void fail_type(const Node& n, const std::string& field, const std::string& expected) {
  fail(n.pos, field,
       "wrong type: got " + std::string(kind_name(n.kind)) + " (expected " + expected + ")");
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

namespace {

std::string lower_ascii(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') {
      c = char(c - 'A' + 'a');
    }
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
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

}  // namespace

Obj::Obj(const Node& n, std::string path, std::initializer_list<const char*> keys,
         const std::string& expected)
    : Obj(n, std::move(path), std::vector<std::string_view>(keys.begin(), keys.end()), expected) {}

Obj::Obj(const Node& n, std::string path, std::vector<std::string_view> keys,
         const std::string& expected)
    : node_(n), path_(std::move(path)), keys_(std::move(keys)), found_(keys_.size(), nullptr) {
  if (n.kind != Kind::kObject) {
    fail_type(n, display_path(), expected);
  }
  for (const Member& m : n.members) {
    std::size_t k = 0;
    while (k < keys_.size() && m.key != keys_[k]) {
      ++k;
    }
    if (k == keys_.size()) {
      fail(m.pos, child(printable(m.key, 40)), unknown_key_hint(m.key));
    }
    if (found_[k] != nullptr) {
      fail(m.pos, child(keys_[k]), "duplicate key (each key may appear only once)");
    }
    found_[k] = &m.value;
  }
}

const Node* Obj::get(std::string_view key) const {
  for (std::size_t k = 0; k < keys_.size(); ++k) {
    if (key == keys_[k]) {
      return found_[k];
    }
  }
  FS_ASSERT(false, "json_reader: key not in the schema list");
  return nullptr;
}

const Node& Obj::require(std::string_view key, const std::string& expected) const {
  const Node* v = get(key);
  if (v == nullptr) {
    fail(node_.pos, child(key), "missing required key (expected " + expected + ")");
  }
  return *v;
}

std::string Obj::child(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Obj::display_path() const { return path_.empty() ? "top level" : path_; }

std::string Obj::unknown_key_hint(const std::string& key) const {
  const std::string lk = lower_ascii(key);
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  if (key.size() <= 64) {
    for (std::string_view k : keys_) {
      const std::size_t d = edit_distance(lk, k);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
  }
  const std::size_t limit = key.size() <= 3 ? 1 : 2;
  if (!best.empty() && best_d <= limit && best_d < key.size()) {
    return "unknown key (did you mean \"" + std::string(best) + "\"?)";
  }
  std::string list;
  for (std::string_view k : keys_) {
    list += (list.empty() ? "\"" : ", \"") + std::string(k) + "\"";
  }
  return "unknown key (expected one of " + list + ")";
}

namespace {

/// The exponent of a valid JSON number whose text from i on is its exponent part ("e-12",
/// "E+3") or nothing (0), clamped to ±10⁹.
long long exponent_at(std::string_view raw, std::size_t i) {
  long long exp = 0;
  if (i < raw.size()) {
    ++i;
    bool neg = false;
    if (i < raw.size() && (raw[i] == '+' || raw[i] == '-')) {
      neg = raw[i++] == '-';
    }
    for (; i < raw.size(); ++i) {
      exp = std::min(exp * 10 + (raw[i] - '0'), 1'000'000'000LL);
    }
    if (neg) {
      exp = -exp;
    }
  }
  return exp;
}
}  // namespace

namespace {

/// True when a number token that does not fit a double is too large (false: too small).
bool overflows(std::string_view raw) {
  std::size_t i = 0;
  if (i < raw.size() && raw[i] == '-') {
    ++i;
  }
  long long mag = 0;  // decimal exponent of the leading digit
  bool nonzero = false;
  if (i < raw.size() && raw[i] != '0') {
    const std::size_t b = i;
    while (i < raw.size() && raw[i] >= '0' && raw[i] <= '9') {
      ++i;
    }
    mag = static_cast<long long>(i - b) - 1;
    nonzero = true;
  } else {
    ++i;  // the single leading zero
    if (i < raw.size() && raw[i] == '.') {
      ++i;
      long long zeros = 0;
      while (i < raw.size() && raw[i] == '0') {
        ++i;
        ++zeros;
      }
      if (i < raw.size() && raw[i] >= '1' && raw[i] <= '9') {
        nonzero = true;
        mag = -(zeros + 1);
      }
    }
  }
  if (!nonzero) {
    return false;
  }
  while (i < raw.size() && raw[i] != 'e' && raw[i] != 'E') {
    ++i;
  }
  const long long exp = exponent_at(raw, i);
  return mag + exp > 0;
}

}  // namespace

double number_double(const Node& n, const std::string& field, const std::string& expected) {
  if (n.kind != Kind::kNumber) {
    fail_type(n, field, expected);
  }
  const char* b = n.raw.data();
  const char* e = b + n.raw.size();
  double d = 0.0;
  auto rd = std::from_chars(b, e, d);
  if (rd.ec == std::errc::result_out_of_range) {
    if (overflows(n.raw)) {
      fail(n.pos, field,
           "number " + printable(n.raw, 32) + " is too large (expected " + expected + ")");
    }
    d = n.raw[0] == '-' ? -0.0 : 0.0;  // underflow: as good as zero
  } else if (rd.ec != std::errc() || rd.ptr != e) {
    fail(n.pos, field, "invalid number " + printable(n.raw, 32) + " (expected " + expected + ")");
  }
  return d;
}

Num number(const Node& n, const std::string& field, const std::string& expected) {
  const char* b = n.raw.data();
  const char* e = b + n.raw.size();
  Num v;
  v.d = number_double(n, field, expected);
  if (!std::isfinite(v.d) || std::fabs(v.d) > double(std::numeric_limits<float>::max())) {
    fail(n.pos, field,
         "number " + printable(n.raw, 32) + " is too large (expected " + expected + ")");
  }
  auto rf = std::from_chars(b, e, v.f);
  if (rf.ec != std::errc()) {
    v.f = static_cast<float>(v.d);  // float underflow
  }
  return v;
}

double to_double(const Node& n, const std::string& field) {
  if (n.kind != Kind::kNumber) {
    fail_type(n, field, "a number");
  }
  double d = 0.0;
  const auto r = std::from_chars(n.raw.data(), n.raw.data() + n.raw.size(), d);
  if (r.ec == std::errc::result_out_of_range) {
    d = overflows(n.raw) ? std::numeric_limits<double>::infinity() : 0.0;
    return n.raw[0] == '-' ? -d : d;
  }
  return d;
}

/// A number in [lo, hi] (or (lo, hi] with Lo::kOpen).
Num number_value_in(const Node& n, const std::string& field, double lo, double hi, Lo lo_kind,
                    const char* unit) {
  const std::string range =
      (lo_kind == Lo::kOpen ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]" + unit;
  const Num v = number(n, field, "a number in " + range);
  const bool low_ok = lo_kind == Lo::kOpen ? v.d > lo : v.d >= lo;
  if (!low_ok || v.d > hi) {
    fail(n.pos, field, "must be in " + range + ", got " + printable(n.raw, 32));
  }
  return v;
}

float number_in(const Node& n, const std::string& field, double lo, double hi, Lo lo_kind,
                const char* unit) {
  return number_value_in(n, field, lo, hi, lo_kind, unit).f;
}

/// A whole number in [lo, hi].
int integer_in(const Node& n, const std::string& field, int lo, int hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const Num v = number(n, field, "a whole number in " + range);
  if (v.d != std::floor(v.d)) {
    fail(n.pos, field, "must be a whole number, got " + printable(n.raw, 32));
  }
  if (v.d < lo || v.d > hi) {
    fail(n.pos, field, "must be in " + range + ", got " + printable(n.raw, 32));
  }
  return static_cast<int>(v.d);
}

namespace {

/// Whether a number token is a whole number, decided on its digits: the value of
/// -?D.F e E is ±(DF)·10^(E − |F|). `value` is set when it is whole, not negative and fits
/// 64 bits; `fits` says whether it did.
struct ExactInteger {
  bool whole = false;
  bool negative = false;  ///< and not zero
  bool fits = false;
  std::uint64_t value = 0;
};

ExactInteger exact_integer(std::string_view raw) {
  ExactInteger r;
  std::size_t i = 0;
  const bool minus = i < raw.size() && raw[i] == '-';
  if (minus) {
    ++i;
  }
  std::string digits;  // integer and fraction digits, leading zeros dropped
  long long frac_len = 0;
  bool in_frac = false;
  for (; i < raw.size() && raw[i] != 'e' && raw[i] != 'E'; ++i) {
    if (raw[i] == '.') {
      in_frac = true;
      continue;
    }
    if (in_frac) {
      ++frac_len;
    }
    if (!(digits.empty() && raw[i] == '0')) {
      digits += raw[i];
    }
  }
  const long long exp = exponent_at(raw, i);
  if (digits.empty()) {  // zero, however written
    r.whole = true;
    r.fits = true;
    return r;
  }
  long long e = exp - frac_len;
  while (!digits.empty() && digits.back() == '0') {
    digits.pop_back();
    ++e;
  }
  r.whole = e >= 0;
  r.negative = minus;
  if (!r.whole || minus || static_cast<long long>(digits.size()) + e > 20) {
    return r;
  }
  std::uint64_t v = 0;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (char c : digits) {
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (v > (kMax - d) / 10) {
      return r;
    }
    v = v * 10 + d;
  }
  for (long long k = 0; k < e; ++k) {
    if (v > kMax / 10) {
      return r;
    }
    v *= 10;
  }
  r.fits = true;
  r.value = v;
  return r;
}

}  // namespace

std::uint64_t uinteger_in(const Node& n, const std::string& field, std::uint64_t lo,
                          std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  number(n, field, "a whole number in " + range);  // type, syntax and magnitude
  const ExactInteger v = exact_integer(n.raw);
  if (!v.whole) {
    fail(n.pos, field, "must be a whole number, got " + printable(n.raw, 32));
  }
  if (v.negative || !v.fits || v.value < lo || v.value > hi) {
    fail(n.pos, field, "must be in " + range + ", got " + printable(n.raw, 32));
  }
  return v.value;
}

bool boolean(const Node& n, const std::string& field) {
  if (n.kind != Kind::kBool) {
    fail_type(n, field, "true or false");
  }
  return n.boolean;
}

const std::string& string_value(const Node& n, const std::string& field,
                                const std::string& expected) {
  if (n.kind != Kind::kString) {
    fail_type(n, field, expected);
  }
  return n.str;
}

void fail_unknown(const Node& n, const std::string& field, std::string_view what,
                  const std::string& expected) {
  fail(n.pos, field,
       "unknown " + std::string(what) + " \"" + printable(n.str, 40) + "\" (expected " + expected +
           ")");
}

namespace {

/// An array of exactly `N` numbers within ±limit into `out` (the vec2/vec3 readers).
template <std::size_t N>
void fixed_numbers(const Node& n, const std::string& field, double limit, const char* what,
                   const char* shape, float (&out)[N]) {
  const std::string expected = std::string(what) + " " + shape;
  if (n.kind != Kind::kArray) {
    fail_type(n, field, expected);
  }
  if (n.items.size() != N) {
    fail(n.pos, field,
         "must have " + std::to_string(N) + " numbers, got " + std::to_string(n.items.size()) +
             " (expected " + expected + ")");
  }
  for (std::size_t k = 0; k < N; ++k) {
    out[k] = number_in(n.items[k], index_path(field, k), -limit, limit);
  }
}

}  // namespace

Vec2 vec2(const Node& n, const std::string& field, double limit, const char* what) {
  float v[2];
  fixed_numbers(n, field, limit, what, "[x, y]", v);
  return {v[0], v[1]};
}

Vec3 vec3(const Node& n, const std::string& field, double limit, const char* what) {
  float v[3];
  fixed_numbers(n, field, limit, what, "[x, y, z]", v);
  return {v[0], v[1], v[2]};
}

PixelSize pixel_size(const Node& n, const std::string& field) {
  if (n.kind != Kind::kArray) {
    fail_type(n, field, "[width, height] in pixels");
  }
  if (n.items.size() != 2) {
    fail(n.pos, field,
         "must have 2 numbers, got " + std::to_string(n.items.size()) +
             " (expected [width, height] in pixels)");
  }
  PixelSize px;
  px.w = integer_in(n.items[0], index_path(field, 0), 16, 8192);
  px.h = integer_in(n.items[1], index_path(field, 1), 16, 8192);
  return px;
}

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

}  // namespace

bool hex_color(std::string_view s, Rgba8& out) {
  bool ok = (s.size() == 7 || s.size() == 9) && s[0] == '#';
  std::array<int, 4> ch{0, 0, 0, 255};
  for (std::size_t k = 0; ok && 1 + 2 * k < s.size(); ++k) {
    const int hi = hex_digit(s[1 + 2 * k]);
    const int lo = hex_digit(s[2 + 2 * k]);
    ok = hi >= 0 && lo >= 0;
    if (ok) {
      ch[k] = hi * 16 + lo;
    }
  }
  if (ok) {
    out = Rgba8{std::uint8_t(ch[0]), std::uint8_t(ch[1]), std::uint8_t(ch[2]), std::uint8_t(ch[3])};
  }
  return ok;
}

Rgba8 color(const Node& n, const std::string& field) {
  if (n.kind == Kind::kString) {
    Rgba8 c;
    if (!hex_color(n.str, c)) {
      fail(n.pos, field,
           "invalid colour \"" + printable(n.str, 40) +
               "\" (expected \"#rrggbb\" or \"#rrggbbaa\" in hex)");
    }
    return c;
  }
  if (n.kind == Kind::kArray) {
    if (n.items.size() != 3 && n.items.size() != 4) {
      fail(n.pos, field,
           "must have 3 or 4 numbers, got " + std::to_string(n.items.size()) +
               " (expected [r, g, b] or [r, g, b, a] in 0..255)");
    }
    std::array<int, 4> ch{0, 0, 0, 255};
    for (std::size_t k = 0; k < n.items.size(); ++k) {
      ch[k] = integer_in(n.items[k], index_path(field, k), 0, 255);
    }
    return Rgba8{std::uint8_t(ch[0]), std::uint8_t(ch[1]), std::uint8_t(ch[2]),
                 std::uint8_t(ch[3])};
  }
  fail_type(n, field, kColorExpected);
}

// ------------------------------------------------------------------------------------------
// Whole documents and files.

std::string failure_message(const std::string& name, const Failure& f) {
  std::string msg = name;
  if (f.has_pos) {
    msg += ":" + std::to_string(f.pos.line) + ":" + std::to_string(f.pos.col);
  }
  return msg + ": " + f.text;
}

std::string size_text(std::size_t bytes) {
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  if (bytes > 0 && bytes % kMiB == 0) {
    return std::to_string(bytes / kMiB) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

core::Status read_chunks(const std::string& path, const std::string& name,
                         const std::function<core::Status(std::string_view)>& chunk) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return core::Error{name + ": cannot open file: " + errno_text(errno)};
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::array<char, 1 << 16> buf{};
  for (;;) {
    const ssize_t got = ::read(fd, buf.data(), buf.size());
    if (got < 0) {
      if (errno == EINTR) {
        continue;
      }
      return core::Error{name + ": cannot read file: " + errno_text(errno)};
    }
    if (got == 0) {
      return {};
    }
    if (core::Status st = chunk(std::string_view(buf.data(), std::size_t(got))); !st) {
      return st;
    }
  }
}

core::Result<std::string> read_file(const std::string& path, std::size_t max_bytes) {
  const std::string name = printable(path);
  std::string text;
  core::Status st = read_chunks(path, name, [&](std::string_view bytes) -> core::Status {
    if (text.size() + bytes.size() > max_bytes) {
      return core::Error{name + ": file too large (expected at most " + size_text(max_bytes) + ")"};
    }
    text.append(bytes);
    return {};
  });
  if (!st) {
    return st.error();
  }
  return text;
}

// ------------------------------------------------------------------------------------------
// Writing.

void put_string(std::string& out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  out += '"';
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
      ++i;
    } else if (c < 0x20 || c == 0x7F) {
      switch (c) {
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        default:
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 15];
      }
      ++i;
    } else if (c < 0x80) {
      out += char(c);
      ++i;
    } else {
      // Copy valid UTF-8; replace anything else with U+FFFD so the file stays readable.
      std::size_t len = 0;
      const auto b = [&](std::size_t k) -> unsigned {
        return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u;
      };
      const auto cont = [&](std::size_t k) { return (b(k) & 0xC0) == 0x80; };
      if (c >= 0xC2 && c <= 0xDF && cont(1)) {
        len = 2;
      } else if (c >= 0xE0 && c <= 0xEF && cont(1) && cont(2) && !(c == 0xE0 && b(1) < 0xA0) &&
                 !(c == 0xED && b(1) > 0x9F)) {
        len = 3;
      } else if (c >= 0xF0 && c <= 0xF4 && cont(1) && cont(2) && cont(3) &&
                 !(c == 0xF0 && b(1) < 0x90) && !(c == 0xF4 && b(1) > 0x8F)) {
        len = 4;
      }
      if (len == 0) {
        out += "\xEF\xBF\xBD";
        ++i;
      } else {
        out.append(s.substr(i, len));
        i += len;
      }
    }
  }
  out += '"';
}

std::string num(float f) {
  if (!std::isfinite(f)) {
    return "null";
  }
  std::array<char, 32> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), f);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("null");
}

std::string vec(Vec2 v) { return "[" + num(v.x) + ", " + num(v.y) + "]"; }
std::string vec(Vec3 v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }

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

}  // namespace flowsculpt::core::json
