#pragma once
/// Atomic replacement of a whole file, shared by every writer (io's file formats, session
/// files, the CLI and the studio). Knows nothing of any format.
#include <span>
#include <string>

#include "core/error.hpp"

namespace flowsculpt::core {

/// Writes `bytes` to `path`, replacing any existing file: the bytes go to a new temporary file
/// next to it (`PATH.tmp.XXXXXX`, same folder, so the rename stays on one file system), which
/// is flushed to disk (fsync), closed and renamed over `path`; then the folder is fsynced so
/// the rename itself is durable (best effort). A crash or error at any point never leaves a
/// partial file under `path`: it holds either its old content (or nothing, if it did not exist)
/// or all of `bytes`. On error the temporary file is removed. The new file has mode 0644.
/// Errors are one line, `PATH: cannot write file: <what> (<strerror>)`, where PATH is `path`
/// as given and <what> names the failed step (e.g. "cannot create a temporary file next to
/// it").
Status write_file_atomic(const std::string& path, std::span<const char> bytes);

}  // namespace flowsculpt::core
