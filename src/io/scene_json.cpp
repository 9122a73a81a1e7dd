#include "io/scene_json.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <limits>
#include <new>
#include <system_error>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"

// Why a parser of our own: nlohmann::json 3.11 reports a byte offset only for syntax errors
// (json_sax::parse_error); keys and values carry no positions (JSON_DIAGNOSTIC_POSITIONS came
// in 3.12), and recovering them by counting what its lexer has consumed depends on its
// look-ahead. The strict RFC 8259 parser below records the line and column of every key and
// value, bounds size, depth and value count, and reports every problem as one line.
// Internally a failure is thrown as `Failure` and caught in parse_scene(); no exception
// leaves this file.

namespace flowsculpt::io {
namespace {

using core::Box2;
using core::Rgba8;
using core::Vec2;

// ------------------------------------------------------------------------------------------
// Text helpers for error messages: everything that echoes input is made printable and short,
// so that a message stays one line whatever the file holds.

/// Escapes control characters and shortens to at most `max_len` bytes (on a UTF-8 boundary).
std::string printable(std::string_view s, std::size_t max_len = std::string_view::npos) {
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

/// Shortest round-trip text of a number for messages: plain digits for everyday magnitudes
/// (0.0001, 1000000, 2.5), exponent notation only beyond them (1e+30).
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

std::string fmt(double v) { return fmt_number(v); }
std::string fmt(float v) { return fmt_number(v); }
std::string fmt(Vec2 v) { return "[" + fmt(v.x) + ", " + fmt(v.y) + "]"; }

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// ------------------------------------------------------------------------------------------
// The JSON tree: every key and value knows where it starts in the file.

/// A 1-based line and column; the column counts code points (UTF-8 lead bytes).
struct Pos {
  std::uint32_t line = 1;
  std::uint32_t col = 1;
};

/// A failure on the way; caught in parse_scene(). `text` is "FIELD: what" or "syntax error: ...".
struct Failure {
  Pos pos;
  bool has_pos = true;
  std::string text;
};

enum class Kind : std::uint8_t { kNull, kBool, kNumber, kString, kArray, kObject };

struct Member;

struct Node {
  Kind kind = Kind::kNull;
  bool boolean = false;
  Pos pos;
  std::string_view raw;         ///< numbers: the token exactly as written (points into the text)
  std::string str;              ///< strings: the decoded value (UTF-8)
  std::vector<Node> items;      ///< arrays
  std::vector<Member> members;  ///< objects, in document order
};

struct Member {
  std::string key;
  Pos pos;  ///< of the key's opening quote
  Node value;
};

/// A strict RFC 8259 parser: no comments, no trailing commas, no NaN or Infinity, no leading
/// zeros, valid UTF-8 only, escapes checked (surrogate pairs combined, lone surrogates refused).
/// Accepts and skips a leading UTF-8 byte order mark.
class JsonParser {
 public:
  explicit JsonParser(std::string_view text) : s_(text) {}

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
    if (++values_ > kMaxSceneJsonValues) {
      fail_at(i_, "too many values (limit " + std::to_string(kMaxSceneJsonValues) + ")");
    }
    if (i_ >= s_.size()) {
      fail_no_value("");
    }
    Node n;
    n.pos = pos_of(i_);
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      if (depth + 1 > kMaxSceneJsonDepth) {
        fail_at(i_, "nesting deeper than " + std::to_string(kMaxSceneJsonDepth) + " levels");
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
    ++i_;  // '{'
    skip_ws();
    if (at('}')) {
      ++i_;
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
      skip_ws();
      if (at(',')) {
        ++i_;
        skip_ws();
        continue;
      }
      if (at('}')) {
        ++i_;
        return;
      }
      fail_at(i_, "unexpected " + describe(i_) + " in an object (expected ',' or '}')");
    }
  }

  void parse_array(Node& n, int depth) {
    n.kind = Kind::kArray;
    ++i_;  // '['
    skip_ws();
    if (at(']')) {
      ++i_;
      return;
    }
    for (;;) {
      if (at(']')) {
        fail_at(i_, "trailing comma before ']' (expected another value)");
      }
      n.items.push_back(parse_value(depth));
      skip_ws();
      if (at(',')) {
        ++i_;
        skip_ws();
        continue;
      }
      if (at(']')) {
        ++i_;
        return;
      }
      fail_at(i_, "unexpected " + describe(i_) + " in an array (expected ',' or ']')");
    }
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
  std::size_t i_ = 0;
  std::size_t values_ = 0;
  std::size_t cached_off_ = 0;
  Pos cached_;
};

// ------------------------------------------------------------------------------------------
// Reading the schema from the tree. Every check names the field by its path in the file
// ("fluid[2].box.min[0]") and points at the value (or, for key errors, at the key).

[[noreturn]] void fail(Pos pos, const std::string& field, const std::string& what) {
  throw Failure{pos, true, field + ": " + what};
}

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kNull:
      return "null";
    case Kind::kBool:
      return "a boolean";
    case Kind::kNumber:
      return "a number";
    case Kind::kString:
      return "a string";
    case Kind::kArray:
      return "an array";
    case Kind::kObject:
      return "an object";
  }
  return "?";
}

[[noreturn]] void fail_type(const Node& n, const std::string& field, const std::string& expected) {
  fail(n.pos, field,
       std::string("wrong type: got ") + kind_name(n.kind) + " (expected " + expected + ")");
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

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

/// An object of the schema: checks the type, refuses unknown and repeated keys.
class Obj {
 public:
  Obj(const Node& n, std::string path, std::initializer_list<const char*> keys,
      const std::string& expected)
      : node_(n), path_(std::move(path)), keys_(keys), found_(keys_.size(), nullptr) {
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

  /// The value of `key`, or nullptr when absent. `key` must be one of the allowed keys.
  const Node* get(std::string_view key) const {
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      if (key == keys_[k]) {
        return found_[k];
      }
    }
    FS_ASSERT(false, "scene_json: key not in the schema list");
    return nullptr;
  }

  /// The value of a required key; a missing key is reported at the object's opening brace.
  const Node& require(std::string_view key, const std::string& expected) const {
    const Node* v = get(key);
    if (v == nullptr) {
      fail(node_.pos, child(key), "missing required key (expected " + expected + ")");
    }
    return *v;
  }

  std::string child(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  const Node& node() const { return node_; }

 private:
  std::string display_path() const { return path_.empty() ? "top level" : path_; }

  std::string unknown_key_hint(const std::string& key) const {
    const std::string lk = lower_ascii(key);
    const char* best = nullptr;
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    if (key.size() <= 64) {
      for (const char* k : keys_) {
        const std::size_t d = edit_distance(lk, k);
        if (d < best_d) {
          best_d = d;
          best = k;
        }
      }
    }
    const std::size_t limit = key.size() <= 3 ? 1 : 2;
    if (best != nullptr && best_d <= limit && best_d < key.size()) {
      return std::string("unknown key (did you mean \"") + best + "\"?)";
    }
    std::string list;
    for (const char* k : keys_) {
      list += (list.empty() ? "\"" : ", \"") + std::string(k) + "\"";
    }
    return "unknown key (expected one of " + list + ")";
  }

  const Node& node_;
  std::string path_;
  std::vector<const char*> keys_;
  std::vector<const Node*> found_;
};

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
  return mag + exp > 0;
}

/// A number read both as a double (for range checks) and as the float nearest to the text
/// (what is stored; reading the text straight into a float keeps to_json round trips exact).
struct Num {
  double d = 0.0;
  float f = 0.0f;
};

Num number(const Node& n, const std::string& field, const std::string& expected) {
  if (n.kind != Kind::kNumber) {
    fail_type(n, field, expected);
  }
  const char* b = n.raw.data();
  const char* e = b + n.raw.size();
  Num v;
  auto rd = std::from_chars(b, e, v.d);
  if (rd.ec == std::errc::result_out_of_range) {
    if (overflows(n.raw)) {
      fail(n.pos, field,
           "number " + printable(n.raw, 32) + " is too large (expected " + expected + ")");
    }
    v.d = n.raw[0] == '-' ? -0.0 : 0.0;  // underflow: as good as zero
  } else if (rd.ec != std::errc() || rd.ptr != e) {
    fail(n.pos, field, "invalid number " + printable(n.raw, 32) + " (expected " + expected + ")");
  }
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

enum class Lo { kClosed, kOpen };

/// A number in [lo, hi] (or (lo, hi] with Lo::kOpen).
Num number_value_in(const Node& n, const std::string& field, double lo, double hi,
                    Lo lo_kind = Lo::kClosed, const char* unit = "") {
  const std::string range =
      (lo_kind == Lo::kOpen ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]" + unit;
  const Num v = number(n, field, "a number in " + range);
  const bool low_ok = lo_kind == Lo::kOpen ? v.d > lo : v.d >= lo;
  if (!low_ok || v.d > hi) {
    fail(n.pos, field, "must be in " + range + ", got " + printable(n.raw, 32));
  }
  return v;
}

float number_in(const Node& n, const std::string& field, double lo, double hi,
                Lo lo_kind = Lo::kClosed, const char* unit = "") {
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

/// Positions are bounded so that float arithmetic on them stays meaningful.
constexpr double kMaxCoordinate = 1.0e6;  // [m]

/// An array [x, y] with each component in [-limit, limit].
Vec2 vec2(const Node& n, const std::string& field, double limit, const char* what) {
  const std::string expected = std::string(what) + " [x, y]";
  if (n.kind != Kind::kArray) {
    fail_type(n, field, expected);
  }
  if (n.items.size() != 2) {
    fail(n.pos, field,
         "must have 2 numbers, got " + std::to_string(n.items.size()) + " (expected " + expected +
             ")");
  }
  Vec2 v;
  v.x = number_in(n.items[0], index_path(field, 0), -limit, limit);
  v.y = number_in(n.items[1], index_path(field, 1), -limit, limit);
  return v;
}

Vec2 point(const Node& n, const std::string& field) {
  return vec2(n, field, kMaxCoordinate, "a point in metres");
}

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

constexpr const char* kColorExpected =
    "\"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / [r, g, b, a] in 0..255";

Rgba8 color(const Node& n, const std::string& field) {
  if (n.kind == Kind::kString) {
    const std::string& s = n.str;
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
    if (!ok) {
      fail(n.pos, field,
           "invalid colour \"" + printable(s, 40) +
               "\" (expected \"#rrggbb\" or \"#rrggbbaa\" in hex)");
    }
    return Rgba8{std::uint8_t(ch[0]), std::uint8_t(ch[1]), std::uint8_t(ch[2]),
                 std::uint8_t(ch[3])};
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

SceneFile read_scene(const Node& root) {
  const Obj top(root, "",
                {"name", "container", "spacing", "physics", "fluid", "obstacles", "stripes", "view",
                 "duration", "settle"},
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

  // container and spacing
  {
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

  if (const Node* n = top.get("physics")) {
    const Obj o(*n, "physics",
                {"rest_density", "gravity", "viscosity", "expected_speed", "artificial_viscosity",
                 "wall_friction", "solver"},
                "an object {\"rest_density\": ..., \"gravity\": [gx, gy], ...}");
    sph2d::Physics& ph = sc.physics;
    if (const Node* v = o.get("rest_density")) {
      ph.rest_density = number_in(*v, o.child("rest_density"), 1.0, 1e5, Lo::kClosed, " kg/m^3");
    }
    if (const Node* v = o.get("gravity")) {
      ph.gravity = vec2(*v, o.child("gravity"), 1000.0, "an acceleration in m/s^2");
    }
    if (const Node* v = o.get("viscosity")) {
      ph.viscosity = number_in(*v, o.child("viscosity"), 0.0, 1.0, Lo::kClosed, " m^2/s");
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
        fail_type(*v, o.child("solver"), "the string \"wcsph\" or \"dfsph\"");
      }
      if (v->str == "wcsph") {
        ph.solver = sph2d::PressureSolver::kWcsph;
      } else if (v->str == "dfsph") {
        ph.solver = sph2d::PressureSolver::kDfsph;
      } else {
        fail(v->pos, o.child("solver"),
             "unknown solver \"" + printable(v->str, 40) + "\" (expected \"wcsph\" or \"dfsph\")");
      }
    }
  }

  // fluid
  {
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

  if (const Node* n = top.get("obstacles")) {
    const char* expected = "an array of {\"polygon\": [[x, y], ...]}";
    if (n->kind != Kind::kArray) {
      fail_type(*n, "obstacles", expected);
    }
    for (std::size_t i = 0; i < n->items.size(); ++i) {
      const std::string path = index_path("obstacles", i);
      const Obj o(n->items[i], path, {"polygon"}, "an object {\"polygon\": [[x, y], ...]}");
      const Node& pn = o.require("polygon", kPolygonExpected);
      sc.obstacles.push_back(sph2d::Obstacle{polygon(pn, o.child("polygon"))});
    }
  }

  if (const Node* n = top.get("stripes")) {
    const Obj o(*n, "stripes", {"width", "colors"},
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

  // view: every key optional; the default frames the container with a 5% margin per side.
  {
    core::View2D& v = file.view;
    const Node* center = nullptr;
    const Node* width = nullptr;
    if (const Node* n = top.get("view")) {
      const Obj o(*n, "view", {"center", "width", "size", "background", "fps", "splat_scale"},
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
        const std::string p = o.child("size");
        if (s->kind != Kind::kArray) {
          fail_type(*s, p, "[width, height] in pixels");
        }
        if (s->items.size() != 2) {
          fail(s->pos, p,
               "must have 2 numbers, got " + std::to_string(s->items.size()) +
                   " (expected [width, height] in pixels)");
        }
        v.pixels_w = integer_in(s->items[0], index_path(p, 0), 16, 8192);
        v.pixels_h = integer_in(s->items[1], index_path(p, 1), 16, 8192);
      }
      if (const Node* b = o.get("background")) {
        v.background = color(*b, o.child("background"));
      }
      if (const Node* f = o.get("fps")) {
        v.fps = number_in(*f, o.child("fps"), 1.0, 240.0);
      }
      if (const Node* s = o.get("splat_scale")) {
        v.splat_scale = number_in(*s, o.child("splat_scale"), 0.5, 6.0);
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

  if (const Node* n = top.get("settle")) {
    sc.settle = number_in(*n, "settle", 0.0, 60.0, Lo::kClosed, " s");
  }
  if (const Node* n = top.get("duration")) {
    file.duration = number_in(*n, "duration", 0.0, 3600.0, Lo::kOpen, " s");
  }
  return file;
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

core::Result<SceneFile> parse_scene(std::string_view text, const std::string& name_for_errors) {
  const std::string name = printable(name_for_errors);
  try {
    if (text.size() > kMaxSceneFileBytes) {
      return core::Error{name + ": file too large: " + std::to_string(text.size()) +
                         " bytes (expected at most 16 MiB)"};
    }
    JsonParser parser(text);
    const Node root = parser.parse_document();
    SceneFile file = read_scene(root);
    file.path = name_for_errors;
    const core::Status valid = sph2d::validate(file.scene);
    if (!valid.ok()) {
      return core::Error{name + ": " + printable(valid.error().message, 400)};
    }
    return file;
  } catch (const Failure& f) {
    std::string msg = name;
    if (f.has_pos) {
      msg += ":" + std::to_string(f.pos.line) + ":" + std::to_string(f.pos.col);
    }
    return core::Error{msg + ": " + f.text};
  } catch (const std::bad_alloc&) {
    return core::Error{name + ": out of memory while reading the scene"};
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot read the scene: " + printable(e.what(), 200)};
  }
}

core::Result<SceneFile> load_scene(const std::string& path) {
  const std::string name = printable(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return core::Error{name + ": cannot open file: " + errno_text(errno)};
  }
  std::string text;
  std::array<char, 1 << 16> buf{};
  for (;;) {
    const ssize_t got = ::read(fd, buf.data(), buf.size());
    if (got < 0) {
      if (errno == EINTR) {
        continue;
      }
      const int err = errno;
      ::close(fd);
      return core::Error{name + ": cannot read file: " + errno_text(err)};
    }
    if (got == 0) {
      break;
    }
    if (text.size() + std::size_t(got) > kMaxSceneFileBytes) {
      ::close(fd);
      return core::Error{name + ": file too large (expected at most 16 MiB)"};
    }
    text.append(buf.data(), std::size_t(got));
  }
  ::close(fd);
  return parse_scene(text, path);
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
  s += ph.solver == sph2d::PressureSolver::kDfsph ? ",\n    \"solver\": \"dfsph\""
                                                   : ",\n    \"solver\": \"wcsph\"";
  s += "\n  },\n  \"fluid\": [";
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
  s += ",\n    \"background\": " + color_text(v.background);
  s += ",\n    \"fps\": " + num(v.fps);
  s += ",\n    \"splat_scale\": " + num(v.splat_scale);
  s += "\n  },\n  \"duration\": " + num(file.duration);
  s += ",\n  \"settle\": " + num(sc.settle);
  s += "\n}\n";
  return s;
}

core::Status save_scene(const std::string& path, const SceneFile& file) {
  const std::string text = to_json(file);
  const core::Status st = write_file_atomic(path, text);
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
