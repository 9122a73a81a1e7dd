#pragma once
/// Symmetric drawing in the studio, both modes: the setting (a "symmetry" Command, so a
/// session replays it), its panel section, its keys — X mirrors across the view's vertical
/// (the x plane), K steps the radial order 1 → 2 → 3 → 4 → 6 → 8 → 12 → 1 — and the guides
/// that show it (mirror lines or planes, radial spokes and axis).
#include <utility>
#include <vector>

#include "core/command.hpp"
#include "core/math.hpp"
#include "core/symmetry.hpp"
#include "input.hpp"

namespace flowsculpt::studio {

class SymmetryControls {
 public:
  /// `three_d`: the Sketch (mirror planes x, y, z; radial about the vertical y axis through the
  /// centre) or the Shape canvas (mirror lines x, y; radial about the centre).
  SymmetryControls(bool three_d, core::Vec3 centre) : three_d_(three_d) {
    s_.centre = centre;
    s_.axis = three_d ? core::Vec3{0, 1, 0} : core::Vec3{0, 0, 1};
  }
  /// Keys X and K (not while a text field has the keyboard); true when the setting changed.
  bool key(const InputEvent& e);
  /// The panel section ("Symmetry"); true when the setting changed.
  bool panel();
  /// The Command that sets the current setting (t is the sender's).
  core::Command command() const;
  const core::Symmetry& symmetry() const { return s_; }
  /// A short state for the HUD ("mirror x, 4-fold"; "" when off, and the HUD leaves it out).
  std::string text() const;
  /// 2D guides: points every `step` [m] along the mirror lines and radial spokes in `box`.
  std::vector<core::Vec2> guide_points(core::Box2 box, float step) const;
  /// 3D guides: segments [m] — each mirror plane's outline in `volume`, the axis and one spoke
  /// per copy.
  std::vector<std::pair<core::Vec3, core::Vec3>> guide_segments(core::Box3 volume) const;

 private:
  bool three_d_;
  core::Symmetry s_;
};

}  // namespace flowsculpt::studio
