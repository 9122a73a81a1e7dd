#pragma once
/// Sound files for the blow detector ([seed001 §4.5.2]): tests and headless renders read WAV,
/// FLAC, OGG (anything libsndfile opens) and headerless 16-bit PCM (.raw, .pcm).
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"

namespace flowsculpt::input::audio {

/// A mono clip at its file's own sample rate. The analysis runs at that rate with block and
/// window lengths given in milliseconds, so no resampling is needed (features.hpp).
struct AudioClip {
  int rate = 0;                ///< sample rate [Hz], > 0
  std::vector<float> samples;  ///< mono samples in [-1, 1] (the mean of the file's channels)
  double seconds() const { return rate > 0 ? double(samples.size()) / rate : 0.0; }
};

/// How a headerless file (extension .raw or .pcm) is read: signed 16-bit little-endian PCM.
/// The pocketsphinx test data (16 kHz mono) are read with the defaults.
struct RawFormat {
  int rate = 16000;  ///< [Hz], 1000..384000
  int channels = 1;  ///< 1..16
};

/// Reads a whole sound file and mixes its channels down to mono (the mean of the channels).
/// Errors name the file: "<path>: cannot open: <libsndfile's reason>", "<path>: empty".
core::Result<AudioClip> read_audio_file(const std::string& path, RawFormat raw = {});
/// The same from bytes in memory (libsndfile's virtual I/O); `name` stands for the path in
/// errors and, by its extension, says whether the bytes are headerless.
core::Result<AudioClip> read_audio_memory(std::string_view bytes, const std::string& name,
                                          RawFormat raw = {});

}  // namespace flowsculpt::input::audio
