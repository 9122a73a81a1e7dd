// libFuzzer entry point for the preset parser (io/preset_json). Build and run:
// tests/fuzz/README.md. Any input must give either a preset or one error line naming the file; a
// preset must also validate, survive a write and a second read, and come back equal.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/preset_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = flowsculpt::io::parse_preset(text, "fuzz.json");
  if (!r.ok()) {
    const std::string& m = r.error().message;
    if (m.find('\n') != std::string::npos || m.rfind("fuzz.json:", 0) != 0) {
      std::abort();
    }
    return 0;
  }
  if (!flowsculpt::sketch3d::validate(r.value()).ok()) {
    std::abort();
  }
  auto again = flowsculpt::io::parse_preset(flowsculpt::io::preset_to_json(r.value()), "fuzz.json");
  if (!again.ok() || !(again.value() == r.value())) {
    std::abort();
  }
  return 0;
}
