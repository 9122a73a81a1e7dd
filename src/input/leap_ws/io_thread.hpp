#pragma once
/// The one I/O thread that the client and the test server each run their Asio loop on.
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>

#include "core/error.hpp"

namespace flowsculpt::input {

/// Starts `thread` on `run`; when the system cannot start a thread, an Error
/// "WHO: cannot start the I/O thread: ...".
template <class Run>
core::Status start_io_thread(std::thread& thread, Run&& run, std::string_view who) {
  try {
    thread = std::thread(std::forward<Run>(run));
  } catch (const std::system_error& e) {
    return core::Error{std::string(who) + ": cannot start the I/O thread: " + e.what()};
  }
  return {};
}

}  // namespace flowsculpt::input
