// libFuzzer entry point for the scene parser (io/scene_json). Build and run: tests/fuzz/README.md.
// Any input must give either a scene or one error line naming the file; a scene must also
// survive a write and a second read.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  auto r = flowsculpt::io::parse_scene(fuzz::as_text(data, size), "fuzz.json");
  if (fuzz::failed_in_one_line(r, "fuzz.json:")) {
    return 0;
  }
  fuzz::require(flowsculpt::io::parse_scene(flowsculpt::io::to_json(r.value()), "fuzz.json").ok());
  return 0;
}
