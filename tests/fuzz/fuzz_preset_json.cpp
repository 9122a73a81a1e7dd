// libFuzzer entry point for the preset parser (io/preset_json). Build and run:
// tests/fuzz/README.md. Any input must give either a preset or one error line naming the file; a
// preset must also validate, survive a write and a second read, and come back equal.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/preset_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  using flowsculpt::io::parse_preset;
  auto r = parse_preset(fuzz::as_text(data, size), "fuzz.json");
  if (fuzz::failed_in_one_line(r, "fuzz.json:")) {
    return 0;
  }
  fuzz::require(flowsculpt::sketch3d::validate(r.value()).ok());
  auto again = parse_preset(flowsculpt::io::preset_to_json(r.value()), "fuzz.json");
  fuzz::require(again.ok() && again.value() == r.value());
  return 0;
}
