#include "palette.hpp"

#include <algorithm>

namespace flowsculpt::studio {

Palette::Palette() {
  // Ink blue (the default brush), vermilion, ochre, leaf green, violet.
  const core::Rgba8 start[] = {{60, 120, 216, 255}, {227, 66, 52, 255}, {204, 153, 51, 255},
                               {76, 153, 76, 255},  {128, 77, 178, 255}};
  for (std::size_t k = 0; k < std::size(start); ++k) favourites_[k] = start[k];
}

bool Palette::is_favourite(core::Rgba8 c) const {
  return std::find(favourites_.begin(), favourites_.end(), c) != favourites_.end();
}

std::optional<core::Rgba8> Palette::slot(std::size_t k) const {
  if (k >= kSlots) return std::nullopt;
  if (favourites_[k]) return favourites_[k];
  // The free slots before k take the recent colours that are not favourites, in order.
  std::size_t free_before = 0;
  for (std::size_t j = 0; j < k; ++j) free_before += !favourites_[j];
  for (const core::Rgba8& c : recent_) {
    if (is_favourite(c)) continue;
    if (free_before-- == 0) return c;
  }
  return std::nullopt;
}

void Palette::toggle_pin(std::size_t k, core::Rgba8 c) {
  if (k >= kSlots) return;
  if (favourites_[k] == c) favourites_[k].reset();
  else favourites_[k] = c;
}

void Palette::used(core::Rgba8 c) {
  recent_.erase(std::remove(recent_.begin(), recent_.end(), c), recent_.end());
  recent_.insert(recent_.begin(), c);
  if (recent_.size() > kSlots) recent_.resize(kSlots);
}

}  // namespace flowsculpt::studio
