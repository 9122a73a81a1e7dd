// libFuzzer entry point for the Leap Motion v6 frame parser (input/leap/frame): the parser that
// reads what arrives on the hand tracker's WebSocket. Build and run: tests/fuzz/README.md. Any
// input must give either a frame or a one-line reason; a frame must survive to_json_text() and a
// second parse, and come back equal.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "input/leap/frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = flowsculpt::input::leap::parse_frame(text);
  if (!r.ok()) {
    if (r.error.message.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  const auto again = flowsculpt::input::leap::parse_frame(flowsculpt::input::leap::to_json_text(r.frame));
  if (!again.ok() || !(again.frame == r.frame)) std::abort();
  return 0;
}
