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
  namespace io = flowsculpt::io;
  (void)flowsculpt::fuzz::round_trip(flowsculpt::fuzz::as_text(data, size), io::parse_sketch_scene,
                                     [](const io::SketchSceneFile& f) { return io::to_json(f); });
  return 0;
}
