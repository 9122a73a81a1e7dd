#pragma once
/// Text for the readers' tests: edits of a valid file, positions as the errors spell them, the
/// one-line error of a read that must fail, and random damage for the mutation tests.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace flowsculpt::test {

/// `text` with the first `from` replaced by `to`; a `from` that is not there fails the test.
std::string replaced(std::string text, const std::string& from, const std::string& to);

/// "LINE:COL" (1-based) of the first `needle` in ASCII `text`, as the readers' errors spell it.
std::string line_col(const std::string& text, const std::string& needle);

/// The message of a read of `text` named `name` that must fail, after checking that it is one
/// line that starts with "NAME:"; "" (and a failed test) when it did not fail.
template <class T>
std::string one_line_error(const core::Result<T>& r, const std::string& text,
                           const std::string& name) {
  EXPECT_FALSE(r.ok()) << text.substr(0, 200);
  if (r.ok()) return "";
  const std::string& m = r.error().message;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_EQ(m.rfind(name + ":", 0), 0u) << m;
  return m;
}

/// The JSON punctuation, escapes, odd numbers and bad UTF-8 that the mutation tests insert;
/// a test appends the tokens of its own format.
std::vector<std::string> json_damage_tokens();

/// How damaged() breaks a text.
struct Damage {
  int max_edits = 4;          ///< 1..max_edits edits
  bool flip_bits = true;      ///< whether an edit may flip a bit of a byte
  std::size_t max_erase = 8;  ///< a deleted run is 0..max_erase-1 bytes
};

/// `text` after 1..how.max_edits random edits drawn from `rng`, each a flipped bit (if
/// how.flip_bits), a random byte, one of `tokens` inserted or a run deleted.
std::string damaged(std::string text, std::mt19937& rng, const std::vector<std::string>& tokens,
                    const Damage& how = {});

}  // namespace flowsculpt::test
