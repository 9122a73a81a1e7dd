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
  const auto r = fuzz::round_trip(fuzz::as_text(data, size), flowsculpt::io::parse_preset,
                                  flowsculpt::io::preset_to_json, /*compare=*/true);
  fuzz::require(!r.ok() || flowsculpt::sketch3d::validate(r.value()).ok());
  return 0;
}
