// libFuzzer entry point for the Leap Motion v6 frame parser (input/leap/frame): the parser that
// reads what arrives on the hand tracker's WebSocket. Build and run: tests/fuzz/README.md. Any
// input must give either a frame or a one-line reason; a frame must survive to_json_text() and a
// second parse, and come back equal.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "input/leap/frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  namespace leap = flowsculpt::input::leap;
  const auto r = leap::parse_frame(fuzz::as_text(data, size));
  if (!r.ok()) {
    fuzz::require_one_line(r.error.message, "");
    return 0;
  }
  const auto again = leap::parse_frame(leap::to_json_text(r.frame));
  fuzz::require(again.ok() && again.frame == r.frame);
  return 0;
}
