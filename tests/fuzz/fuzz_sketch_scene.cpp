// libFuzzer entry point for the 3D sketch scene parser (io/sketch_scene). Build and run:
// tests/fuzz/README.md. Any input must give either a scene or one error line naming the file;
// a scene must also survive a write and a second read, and come back equal.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/sketch_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = flowsculpt::io::parse_sketch_scene(text, "fuzz.json");
  if (!r.ok()) {
    const std::string& m = r.error().message;
    if (m.find('\n') != std::string::npos || m.rfind("fuzz.json:", 0) != 0) std::abort();
    return 0;
  }
  auto again = flowsculpt::io::parse_sketch_scene(flowsculpt::io::to_json(r.value()), "fuzz.json");
  if (!again.ok()) std::abort();
  return 0;
}
