#include "support/files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <system_error>

#include "core/json_reader.hpp"

namespace fs = std::filesystem;

namespace flowsculpt::test {
namespace {

/// Removes the folders fresh_temp_dir made once every test has run, if all of them passed.
class RemoveTempDirs final : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed()) return;
    std::error_code ec;
    for (const fs::path& d : dirs) fs::remove_all(d, ec);
  }
  std::set<fs::path> dirs;
};

RemoveTempDirs& temp_dirs() {
  // gtest owns the environment; it is registered on first use and torn down after the tests.
  static RemoveTempDirs* const env =
      static_cast<RemoveTempDirs*>(::testing::AddGlobalTestEnvironment(new RemoveTempDirs));
  return *env;
}

}  // namespace

fs::path fresh_temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("flowsculpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  temp_dirs().dirs.insert(d);
  return d;
}

ScratchDir::ScratchDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string test = info ? info->name() : "no_test";
  std::replace(test.begin(), test.end(), '/', '_');  // parameterized tests: "Name/0"
  path_ = fs::temp_directory_path() /
          ("flowsculpt_" + prefix + "_" + std::to_string(::getpid()) + "_" + test);
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  if (::testing::Test::HasFailure()) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::vector<std::string> ScratchDir::entries() const {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_text(const fs::path& path) {
  auto r = core::json::read_file(path.string(), std::numeric_limits<std::size_t>::max());
  return r.ok() ? std::move(r).value() : std::string();
}

std::string scene_path(const std::string& file) {
  return std::string(FLOWSCULPT_SOURCE_DIR) + "/scenes/" + file;
}

std::filesystem::path fuzz_corpus_dir(const std::string& corpus) {
  return std::filesystem::path(FLOWSCULPT_SOURCE_DIR) / "tests" / "fuzz" / corpus;
}

}  // namespace flowsculpt::test
