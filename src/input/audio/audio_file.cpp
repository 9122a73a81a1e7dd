#include "input/audio/audio_file.hpp"

#include <sndfile.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace flowsculpt::input::audio {

namespace {

bool is_headerless(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == "raw" || ext == "pcm";
}

/// Fills `info` for a headerless file; an error when the format is out of range.
core::Status raw_info(const std::string& name, RawFormat raw, SF_INFO& info) {
  if (raw.rate < 1000 || raw.rate > 384000 || raw.channels < 1 || raw.channels > 16)
    return core::Error{name + ": raw format needs a rate in 1000..384000 Hz and 1..16 channels"};
  info.samplerate = raw.rate;
  info.channels = raw.channels;
  info.format = SF_FORMAT_RAW | SF_FORMAT_PCM_16 | SF_ENDIAN_LITTLE;
  return {};
}

/// Reads an open file to the end, mixing its channels to mono, and closes it.
core::Result<AudioClip> decode(SNDFILE* file, const SF_INFO& info, const std::string& name) {
  if (info.channels < 1 || info.channels > 1024 || info.samplerate <= 0) {
    sf_close(file);
    return core::Error{name + ": no channels or no sample rate"};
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
      if (!std::isfinite(sum)) {  // a float file can hold NaN or infinity
        sf_close(file);
        return core::Error{name + ": sample " + std::to_string(clip.samples.size()) +
                           " is not a finite number"};
      }
      clip.samples.push_back(sum / float(channels));
    }
  }
  const int err = sf_error(file);
  const std::string reason = err ? sf_strerror(file) : "";
  sf_close(file);
  if (err) return core::Error{name + ": cannot read: " + reason};
  if (clip.samples.empty()) return core::Error{name + ": empty (no samples)"};
  return clip;
}

/// libsndfile's virtual I/O over a byte span.
struct Memory {
  std::string_view bytes;
  sf_count_t at = 0;
};
sf_count_t memory_length(void* m) { return sf_count_t(static_cast<Memory*>(m)->bytes.size()); }
sf_count_t memory_seek(sf_count_t offset, int whence, void* m) {
  auto* mem = static_cast<Memory*>(m);
  const sf_count_t size = sf_count_t(mem->bytes.size());
  const sf_count_t base = whence == SEEK_CUR ? mem->at : whence == SEEK_END ? size : 0;
  mem->at = std::clamp<sf_count_t>(base + offset, 0, size);
  return mem->at;
}
sf_count_t memory_read(void* out, sf_count_t count, void* m) {
  auto* mem = static_cast<Memory*>(m);
  const sf_count_t n = std::clamp<sf_count_t>(sf_count_t(mem->bytes.size()) - mem->at, 0, count);
  std::memcpy(out, mem->bytes.data() + mem->at, std::size_t(n));
  mem->at += n;
  return n;
}
sf_count_t memory_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t memory_tell(void* m) { return static_cast<Memory*>(m)->at; }

}  // namespace

core::Result<AudioClip> read_audio_file(const std::string& path, RawFormat raw) {
  SF_INFO info{};
  if (is_headerless(path))
    if (auto s = raw_info(path, raw, info); !s) return s.error();
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (!file) return core::Error{path + ": cannot open: " + sf_strerror(nullptr)};
  return decode(file, info, path);
}

core::Result<AudioClip> read_audio_memory(std::string_view bytes, const std::string& name,
                                          RawFormat raw) {
  SF_INFO info{};
  if (is_headerless(name))
    if (auto s = raw_info(name, raw, info); !s) return s.error();
  Memory mem{bytes};
  SF_VIRTUAL_IO io{memory_length, memory_seek, memory_read, memory_write, memory_tell};
  SNDFILE* file = sf_open_virtual(&io, SFM_READ, &info, &mem);
  if (!file) return core::Error{name + ": cannot open: " + sf_strerror(nullptr)};
  return decode(file, info, name);
}

}  // namespace flowsculpt::input::audio
