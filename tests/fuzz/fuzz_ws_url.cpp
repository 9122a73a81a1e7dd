// libFuzzer entry point for the hand tracker URL parser (input/leap_ws/ws_url) and the message
// shape check (input/leap_ws/message_text.hpp). Build and run: tests/fuzz/README.md. Any input
// must give either a URL or one error line quoting it; a URL must come back the same from str()
// and a second parse.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "input/leap_ws/message_text.hpp"
#include "input/leap_ws/ws_url.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  using flowsculpt::input::parse_ws_url;
  const std::string_view text = fuzz::as_text(data, size);
  (void)flowsculpt::input::classify_message(text);
  auto r = parse_ws_url(text);
  if (fuzz::failed_in_one_line(r, "hand tracker URL '")) {
    return 0;
  }
  const auto& u = r.value();
  fuzz::require(!u.host.empty() && u.port != 0 && !u.path.empty() && u.path.front() == '/');
  auto again = parse_ws_url(u.str());
  fuzz::require(again.ok() && again.value().host == u.host && again.value().port == u.port &&
                again.value().path == u.path);
  return 0;
}
