#pragma once
/// Text for the readers' tests: edits of a valid file, positions as the errors spell them, the
/// one-line error of a read that must fail (and of a missing file), and random damage for the
/// mutation tests.
#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "support/files.hpp"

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

/// Whether `s` is an error whose message names `field`: a validate() that refuses the right
/// setting.
::testing::AssertionResult fails_naming(const core::Status& s, const std::string& field);

/// A fuzz corpus as a test: each file of tests/fuzz/`corpus` (those ending in `ext` when it is
/// not "") named ok_* must load with `load` (a path → a core::Result); every other one must fail
/// in one line that starts with its path. Returns how many files it checked.
template <class Load>
int expect_corpus_verdicts(const std::string& corpus, Load&& load, const std::string& ext = "") {
  const std::filesystem::path dir = fuzz_corpus_dir(corpus);
  EXPECT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::error_code ec;
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || (!ext.empty() && e.path().extension() != ext)) {
      continue;
    }
    ++seen;
    const std::string path = e.path().string();
    const auto r = load(path);
    if (e.path().filename().string().rfind("ok_", 0) == 0) {
      EXPECT_TRUE(r.ok()) << path << ": " << r.error().message;
    } else if (r.ok()) {
      ADD_FAILURE() << path << " loaded; a bad_ seed must fail";
    } else {
      EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
      EXPECT_EQ(r.error().message.rfind(path + ":", 0), 0u) << r.error().message;
    }
  }
  return seen;
}

/// An edit of a valid file and the error it must give: the first `from` replaced by `to`; the
/// error points at the first `needle` of the edited text and says `expected` after "LINE:COL: ".
struct Edit {
  std::string from, to, needle, expected;
};

/// Checks each of `edits` on `base`: `error_of(edited, name)` (the one-line error of the reader
/// under test) must be "NAME:LINE:COL: EXPECTED".
template <class ErrorOf>
void expect_edit_errors(const std::string& base, const std::vector<Edit>& edits,
                        const std::string& name, ErrorOf&& error_of) {
  for (const Edit& e : edits) {
    const std::string t = replaced(base, e.from, e.to);
    EXPECT_EQ(error_of(t, name), name + ":" + line_col(t, e.needle) + ": " + e.expected) << e.to;
  }
}

/// Checks that `load` (a reader's load_X: a path → a core::Result) refuses a file that is not
/// there and a folder, each with read_file's one-line error naming the path as given. The
/// paths lie in fresh_temp_dir(`dir_name`).
template <class Load>
void expect_missing_file_and_folder_refused(Load&& load, const std::string& dir_name) {
  const std::string dir = fresh_temp_dir(dir_name).string();
  const std::string missing = dir + "/nope.json";
  const auto m = load(missing);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, missing + ": cannot open file: No such file or directory");
  const auto d = load(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message, dir + ": cannot read file: Is a directory");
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
