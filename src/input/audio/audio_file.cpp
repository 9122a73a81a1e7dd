#include "input/audio/audio_file.hpp"

#include <sndfile.h>

#include <algorithm>
#include <cctype>

namespace flowsculpt::input::audio {

namespace {

bool is_headerless(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == "raw" || ext == "pcm";
}

}  // namespace

core::Result<AudioClip> read_audio_file(const std::string& path, RawFormat raw) {
  SF_INFO info{};
  if (is_headerless(path)) {
    if (raw.rate < 1000 || raw.rate > 384000 || raw.channels < 1 || raw.channels > 16)
      return core::Error{path + ": raw format needs a rate in 1000..384000 Hz and 1..16 channels"};
    info.samplerate = raw.rate;
    info.channels = raw.channels;
    info.format = SF_FORMAT_RAW | SF_FORMAT_PCM_16 | SF_ENDIAN_LITTLE;
  }
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (!file) return core::Error{path + ": cannot open: " + sf_strerror(nullptr)};
  if (info.channels < 1 || info.samplerate <= 0) {
    sf_close(file);
    return core::Error{path + ": no channels or no sample rate"};
  }
  AudioClip clip;
  clip.rate = info.samplerate;
  const std::size_t channels = std::size_t(info.channels);
  std::vector<float> buffer(4096 * channels);
  for (;;) {
    const sf_count_t frames = sf_readf_float(file, buffer.data(), 4096);
    if (frames <= 0) break;
    for (sf_count_t f = 0; f < frames; ++f) {
      float sum = 0.0f;
      for (std::size_t c = 0; c < channels; ++c) sum += buffer[std::size_t(f) * channels + c];
      clip.samples.push_back(sum / float(channels));
    }
  }
  const int err = sf_error(file);
  const std::string reason = err ? sf_strerror(file) : "";
  sf_close(file);
  if (err) return core::Error{path + ": cannot read: " + reason};
  if (clip.samples.empty()) return core::Error{path + ": empty (no samples)"};
  return clip;
}

}  // namespace flowsculpt::input::audio
