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
  namespace io = flowsculpt::io;
  (void)flowsculpt::fuzz::round_trip(flowsculpt::fuzz::as_text(data, size), io::parse_scene,
                                     [](const io::SceneFile& f) { return io::to_json(f); });
  return 0;
}
