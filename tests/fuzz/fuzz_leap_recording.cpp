// libFuzzer entry point for the Leap Motion recording reader (input/leap/recording: LeapJS
// playback files). Build and run: tests/fuzz/README.md. Any input must give either a recording
// or one error line naming the file; every frame of a recording must survive to_json_text()
// and a second frame parse.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "input/leap/frame.hpp"
#include "input/leap/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = flowsculpt::input::leap::parse_recording(text, "fuzz.json");
  if (!r.ok()) {
    const std::string& m = r.error().message;
    if (m.find('\n') != std::string::npos || m.rfind("fuzz.json", 0) != 0) std::abort();
    return 0;
  }
  if (r.value().frames.size() != r.value().file_index.size()) std::abort();
  for (const auto& f : r.value().frames) {
    const auto again = flowsculpt::input::leap::parse_frame(flowsculpt::input::leap::to_json_text(f));
    if (!again.ok() || !(again.frame == f)) std::abort();
  }
  return 0;
}
