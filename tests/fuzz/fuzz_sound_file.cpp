// libFuzzer entry point for the sound file reader (input/audio/audio_file through libsndfile's
// virtual I/O): WAV, FLAC, OGG, AIFF... headers and data as a user's file could hold them.
// Build and run: tests/fuzz/README.md. Any input must give either a clip (rate > 0, finite
// samples: a float file can hold NaN, which the reader refuses) or one error line naming it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "input/audio/audio_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto r = flowsculpt::input::audio::read_audio_memory(bytes, "fuzz.wav");
  if (!r.ok()) {
    const std::string& m = r.error().message;
    if (m.find('\n') != std::string::npos || m.rfind("fuzz.wav:", 0) != 0) std::abort();
    return 0;
  }
  if (r.value().rate <= 0 || r.value().samples.empty()) std::abort();
  for (const float s : r.value().samples)
    if (!std::isfinite(s)) std::abort();
  return 0;
}
