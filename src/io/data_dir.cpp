#include "io/data_dir.hpp"

#include <algorithm>
#include <system_error>

namespace flowsculpt::io {

namespace fs = std::filesystem;

namespace {

/// Whether `inner` lies inside `outer` (both made absolute and normal, no symlinks resolved).
bool inside(const fs::path& inner, const fs::path& outer) {
  const fs::path a = inner.lexically_normal(), b = outer.lexically_normal();
  return std::mismatch(b.begin(), b.end(), a.begin(), a.end()).first == b.end();
}

core::Result<fs::path> find_data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return core::Error{"cannot find flowsculpt's data: /proc/self/exe: " + ec.message()};
  const fs::path installed = exe.parent_path().parent_path() / "share" / "flowsculpt";
  if (fs::is_directory(installed / "scenes", ec)) return installed;
  // A build-tree run (the build folder is not part of any install).
  const fs::path source = FLOWSCULPT_SOURCE_DIR, build = FLOWSCULPT_BUILD_DIR;
  if (inside(exe, build) && fs::is_directory(source / "scenes", ec)) return source;
  return core::Error{"cannot find flowsculpt's data (scenes/, presets/): " + installed.string() +
                     " has no scenes folder (is the installation complete?)"};
}

}  // namespace

core::Result<fs::path> data_dir() {
  static const core::Result<fs::path> dir = find_data_dir();
  return dir;
}

core::Result<std::string> shipped(std::string_view relative) {
  auto dir = data_dir();
  if (!dir) return dir.error();
  return (dir.value() / relative).string();
}

std::string find_shipped(const std::string& name, std::string_view folder) {
  std::error_code ec;
  const fs::path p(name);
  if (name.empty() || fs::exists(p, ec) || p.has_parent_path()) return name;
  auto dir = data_dir();
  if (!dir) return name;
  const fs::path candidate = dir.value() / folder / p;
  return fs::is_regular_file(candidate, ec) ? candidate.string() : name;
}

}  // namespace flowsculpt::io
