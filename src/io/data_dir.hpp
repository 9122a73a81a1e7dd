#pragma once
/// Where the shipped data is (scenes/, presets/): beside the running program in an installed
/// prefix or an unpacked package (`<prefix>/bin/PROGRAM` → `<prefix>/share/flowsculpt`), else,
/// for a program run from its build tree, the source tree it was built from. The one place
/// that knows the install layout (cmake/install.cmake puts the files there).
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::io {

/// The folder that holds scenes/ and presets/: `<exe>/../share/flowsculpt` when it has a
/// scenes/ folder; else the source tree when the running program lies inside the build tree
/// it was built in (never for an installed copy, so an install without its data fails here
/// rather than reading a source tree that may be gone). Decided once per process. Error: one
/// line naming the folder it looked in.
core::Result<std::filesystem::path> data_dir();

/// `data_dir() / relative` as a string ("scenes/heart.json", "presets"). Error: data_dir()'s.
core::Result<std::string> shipped(std::string_view relative);

/// A file the person named on the command line: `name` itself when it exists, or when it has
/// a folder in it; else, for a bare file name, the shipped `folder`/`name` when that exists
/// (`flowsculpt render heart.json` from any folder); else `name` (whose reader then says it
/// is missing).
std::string find_shipped(const std::string& name, std::string_view folder);

}  // namespace flowsculpt::io
