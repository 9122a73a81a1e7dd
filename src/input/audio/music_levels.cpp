#include "input/audio/music_levels.hpp"

#include <algorithm>
#include <cmath>

namespace flowsculpt::input::audio {

namespace {

/// −60 dBFS → 0, 0 dBFS → 1.
float map_db(float db) { return std::isfinite(db) ? std::clamp((db + 60.0f) / 60.0f, 0.0f, 1.0f) : 0.0f; }

/// The level of a band holding `ratio` of the power [dBFS].
float band(float level_db, float ratio) {
  return ratio > 0.0f ? map_db(level_db + 10.0f * std::log10(ratio)) : 0.0f;
}

}  // namespace

MusicLevels music_levels(const BlockFeatures& f) {
  const float low = std::clamp(f.low_ratio, 0.0f, 1.0f), high = std::clamp(f.high_ratio, 0.0f, 1.0f);
  const float mid = std::max(0.0f, 1.0f - low - high);
  return {map_db(f.level_db), band(f.level_db, low), band(f.level_db, mid), band(f.level_db, high)};
}

const MusicLevels& MusicMeter::update(const BlockFeatures& f, float block_s) {
  const MusicLevels now = music_levels(f);
  for (std::size_t k = 0; k < now.size(); ++k) {
    const float tau = now[k] > levels_[k] ? attack_s_ : release_s_;
    const float a = tau > 0.0f ? 1.0f - std::exp(-block_s / tau) : 1.0f;
    levels_[k] += a * (now[k] - levels_[k]);
  }
  return levels_;
}

}  // namespace flowsculpt::input::audio
