#pragma once
/// The colour palette of Sketch mode: nine slots on keys 1–9 (and in the panel and the pie
/// menu). A slot holds a favourite pinned there (Shift+key pins the brush colour; again
/// unpins it) or, when nothing is pinned, one of the colours painted with most recently
/// (newest on the first free slot). Plain logic, no window.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::studio {

class Palette {
 public:
  static constexpr std::size_t kSlots = 9;
  /// Five favourites to start with on 1–5; 6–9 fill with recent colours.
  Palette();
  /// The colour on key k + 1 (k < kSlots), or none.
  std::optional<core::Rgba8> slot(std::size_t k) const;
  bool pinned(std::size_t k) const { return k < kSlots && favourites_[k].has_value(); }
  /// Pins `c` on slot k; when `c` is already pinned there, unpins it.
  void toggle_pin(std::size_t k, core::Rgba8 c);
  /// A colour painted with: it becomes the newest recent colour (at most kSlots kept).
  void used(core::Rgba8 c);
  /// The recent colours, newest first.
  const std::vector<core::Rgba8>& recent() const { return recent_; }

 private:
  bool is_favourite(core::Rgba8 c) const;

  std::array<std::optional<core::Rgba8>, kSlots> favourites_{};
  std::vector<core::Rgba8> recent_;
};

}  // namespace flowsculpt::studio
