// libFuzzer entry point for the Leap Motion recording reader (input/leap/recording: LeapJS
// playback files). Build and run: tests/fuzz/README.md. Any input must give either a recording
// or one error line naming the file; every frame of a recording must survive to_json_text()
// and a second frame parse.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  namespace leap = flowsculpt::input::leap;
  auto r = leap::parse_recording(fuzz::as_text(data, size), "fuzz.json");
  if (fuzz::failed_in_one_line(r, "fuzz.json")) {
    return 0;
  }
  fuzz::require(r.value().frames.size() == r.value().file_index.size());
  for (const auto& f : r.value().frames) {
    const auto again = leap::parse_frame(leap::to_json_text(f));
    fuzz::require(again.ok() && again.frame == f);
  }
  return 0;
}
