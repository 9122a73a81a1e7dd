// libFuzzer entry point for the hand tracker URL parser (input/leap_ws/ws_url) and the message
// shape check (input/leap_ws/message_text.hpp). Build and run: tests/fuzz/README.md. Any input
// must give either a URL or one error line quoting it; a URL must come back the same from str()
// and a second parse.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "input/leap_ws/message_text.hpp"
#include "input/leap_ws/ws_url.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)flowsculpt::input::classify_message(text);
  auto r = flowsculpt::input::parse_ws_url(text);
  if (!r.ok()) {
    const std::string& m = r.error().message;
    if (m.find('\n') != std::string::npos || m.rfind("hand tracker URL '", 0) != 0) std::abort();
    return 0;
  }
  const auto& u = r.value();
  if (u.host.empty() || u.port == 0 || u.path.empty() || u.path.front() != '/') std::abort();
  auto again = flowsculpt::input::parse_ws_url(u.str());
  if (!again.ok() || again.value().host != u.host || again.value().port != u.port ||
      again.value().path != u.path) {
    std::abort();
  }
  return 0;
}
