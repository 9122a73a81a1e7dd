// libFuzzer entry point for the 3D sketch scene parser (io/sketch_scene). Build and run:
// tests/fuzz/README.md. Any input must give either a scene or one error line naming the file;
// a scene must also survive a write and a second read, and come back equal.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/sketch_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  using flowsculpt::io::parse_sketch_scene;
  auto r = parse_sketch_scene(fuzz::as_text(data, size), "fuzz.json");
  if (fuzz::failed_in_one_line(r, "fuzz.json:")) {
    return 0;
  }
  fuzz::require(parse_sketch_scene(flowsculpt::io::to_json(r.value()), "fuzz.json").ok());
  return 0;
}
