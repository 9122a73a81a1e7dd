#pragma once
/// Folders and files for tests: fresh temporary folders, whole-file reads, shipped scenes.
#include <filesystem>
#include <string>
#include <vector>

namespace flowsculpt::test {

/// An empty folder <tmp>/flowsculpt_<name>_<pid> (emptied if it exists). The folders made here
/// are removed when the test program ends with every test passed, and kept after a failure.
std::filesystem::path fresh_temp_dir(const std::string& name);

/// A fresh folder for the running test, <tmp>/flowsculpt_<prefix>_<pid>_<test name>, removed
/// when it goes out of scope unless the test has failed (then it is kept for a look).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Names of all entries in the folder, sorted.
  std::vector<std::string> entries() const;

 private:
  std::filesystem::path path_;
};

/// The whole file at `path` as bytes; "" if it cannot be read.
std::string read_text(const std::filesystem::path& path);

/// The path of `file` in the shipped scenes/ folder of the source tree.
std::string scene_path(const std::string& file);

/// The folder of the fuzz corpus `corpus` in the source tree (tests/fuzz/corpus...).
std::filesystem::path fuzz_corpus_dir(const std::string& corpus);

}  // namespace flowsculpt::test
