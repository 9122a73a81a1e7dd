#pragma once
/// Running programs from tests: shell command lines, the flowsculpt CLI, tools on PATH.
#include <string>

namespace flowsculpt::test {

/// What a finished command gave.
struct Ran {
  int code;            ///< exit status; -1 when it could not run or did not exit normally
  std::string output;  ///< what it wrote to stdout (and stderr where the command joins it)
};

/// Runs `command_line` with /bin/sh and returns its exit status and stdout (add " 2>&1" to the
/// line for stderr too).
Ran run_shell(const std::string& command_line);

/// Runs the flowsculpt CLI with `args` (shell words), stdout and stderr together.
Ran run_cli(const std::string& args);

/// Whether `program` is an executable file in a folder of $PATH.
bool on_path(const std::string& program);

}  // namespace flowsculpt::test
