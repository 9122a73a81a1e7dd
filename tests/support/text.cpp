#include "support/text.hpp"

#include <algorithm>

namespace flowsculpt::test {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

::testing::AssertionResult fails_naming(const core::Status& s, const std::string& field) {
  if (s.ok()) {
    return ::testing::AssertionFailure() << "accepted; expected an error naming " << field;
  }
  if (s.error().message.find(field) == std::string::npos) {
    return ::testing::AssertionFailure()
           << "\"" << s.error().message << "\" does not name " << field;
  }
  return ::testing::AssertionSuccess();
}

std::string line_col(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n');
  const std::size_t nl = text.rfind('\n', at);
  const std::size_t col = nl == std::string::npos ? at + 1 : at - nl;
  return std::to_string(line) + ":" + std::to_string(col);
}

std::vector<std::string> json_damage_tokens() {
  return {"{",       "}",     "[", "]", ",",   ":",    "\"",   "\\",   "\\u",
          "\\ud800", "1e999", "-", "0", "NaN", "true", "null", "\xFF", "\xC3"};
}

std::string damaged(std::string text, std::mt19937& rng, const std::vector<std::string>& tokens,
                    const Damage& how) {
  const int edits = 1 + int(rng() % unsigned(how.max_edits));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = rng() % (text.size() + 1);
    // Without bit flips the draw is over the other three kinds, numbered from 1.
    const unsigned kind = how.flip_bits ? unsigned(rng() % 4) : 1 + unsigned(rng() % 3);
    switch (kind) {
      case 0:  // flip a bit of a byte
        if (!text.empty())
          text[at % text.size()] = char(text[at % text.size()] ^ (1 << (rng() % 8)));
        break;
      case 1:  // replace a byte
        if (!text.empty()) text[at % text.size()] = char(rng() % 256);
        break;
      case 2:  // insert a token
        text.insert(at, tokens[rng() % tokens.size()]);
        break;
      default:  // delete a run
        text.erase(at, rng() % how.max_erase);
        break;
    }
  }
  return text;
}

}  // namespace flowsculpt::test
