#pragma once
/// The one I/O thread that the client and the test server each run their Asio loop on, and the
/// Boost names they use.
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/websocket.hpp>

#include "core/error.hpp"

namespace flowsculpt::input {

/// The Boost names that the client and the test server both speak in.
namespace asio_names {
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
}  // namespace asio_names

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

/// Starts the I/O thread of `impl` (its member `thread`) on `run(impl)`.
template <class Impl, class Run>
core::Status start_io_thread_of(Impl& impl, Run run, std::string_view who) {
  return start_io_thread(impl.thread, [&impl, run] { run(impl); }, who);
}

/// Posts `stop` to the I/O loop of `impl` (members `ioc`, `thread`) and waits for the thread.
template <class Impl, class Stop>
void stop_owner(Impl& impl, Stop stop) {
  boost::asio::post(impl.ioc, [&impl, stop] { stop(impl); });
  impl.thread.join();
}

}  // namespace flowsculpt::input
