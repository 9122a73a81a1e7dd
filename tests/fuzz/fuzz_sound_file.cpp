// libFuzzer entry point for the sound file reader (input/audio/audio_file through libsndfile's
// virtual I/O): WAV, FLAC, OGG, AIFF... headers and data as a user's file could hold them.
// Build and run: tests/fuzz/README.md. Any input must give either a clip (rate > 0, finite
// samples: a float file can hold NaN, which the reader refuses) or one error line naming it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "input/audio/audio_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  auto r = flowsculpt::input::audio::read_audio_memory(fuzz::as_text(data, size), "fuzz.wav");
  if (fuzz::failed_in_one_line(r, "fuzz.wav:")) {
    return 0;
  }
  fuzz::require(r.value().rate > 0 && !r.value().samples.empty());
  for (const float s : r.value().samples) {
    fuzz::require(std::isfinite(s));
  }
  return 0;
}
