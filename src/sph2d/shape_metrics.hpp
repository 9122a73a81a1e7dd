#pragma once
/// How well the liquid takes a drawn shape (issue [W2 2/8]), measured on what a person sees:
/// a raster of the liquid as drawn — a pixel is liquid when a particle centre lies within the
/// renderer's splat radius (view.splat_scale · spacing / 2) of the pixel centre — against the
/// target outline rasterized on the same grid. Works for any target; the notch depth is
/// defined for targets whose upper edge dips between two highs (a heart's cusp).
#include <span>
#include <vector>

#include "sph2d/solver.hpp"

namespace flowsculpt::sph2d {

/// A boolean raster over a box: on[y·w + x] for the pixel whose centre is origin + (x+½, y+½)·pixel.
struct Raster {
  int w = 0, h = 0;
  float pixel = 0;
  Vec2 origin{};
  std::vector<std::uint8_t> on;
  bool at(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h && on[std::size_t(y) * w + x]; }
  Vec2 centre(int x, int y) const { return {origin.x + (x + 0.5f) * pixel, origin.y + (y + 0.5f) * pixel}; }
  std::size_t count() const;
};

/// The liquid of `s` as drawn, over its container: splat radius `splat` [m].
Raster liquid_raster(const Solver& s, float pixel, float splat);
/// The inside of `outline` on the same grid as `like`.
Raster outline_raster(std::span<const Vec2> outline, const Raster& like);
/// The even-odd fill of several outlines (a ring: a circle inside a circle is its hole).
Raster outline_raster(std::span<const std::vector<Vec2>> outlines, const Raster& like);

struct ShapeMetrics {
  float inside = 0;         ///< fraction of the liquid's pixels inside the target
  float iou = 0;            ///< intersection over union of liquid and target
  /// Outline to outline: the distances from each liquid boundary pixel to the target's outline
  /// and from each target boundary pixel to the liquid's boundary, pooled, over the target's
  /// width: mean, 95th percentile, largest.
  float outline_mean = 0, outline_p95 = 0, outline_max = 0;
  /// Notch depth of the liquid over the target's (1 = as deep as drawn), −1 when the target's
  /// upper edge has no dip: with top(x) the highest pixel of a column, the target's notch is at
  /// the column x* whose dip min(max top left of it, max top right of it) − top(x*) is deepest;
  /// the liquid's dip is measured at the same x*.
  float notch = -1;
  /// |lowest liquid pixel − lowest target pixel| over the target's height (a heart's tip).
  float tip_error = 0;
  float disc_iou = 0;  ///< IoU of the liquid with the disc of its area about its centroid
  /// Fraction of the target's holes (pixels off in the target and enclosed by it, not
  /// reachable from the raster's edge) that the liquid leaves empty; −1 when it has none.
  float hole_empty = -1;
  float area = 0;      ///< liquid area [m²]
};

/// The metrics of the liquid against `target` at raster pixel `pixel` and splat radius `splat`.
ShapeMetrics shape_metrics(const Solver& s, std::span<const Vec2> target, float pixel, float splat);
ShapeMetrics shape_metrics(const Solver& s, std::span<const std::vector<Vec2>> target, float pixel,
                           float splat);
/// The same on two rasters of one grid (the tests draw rasters directly).
ShapeMetrics shape_metrics(const Raster& liquid, const Raster& target);

}  // namespace flowsculpt::sph2d
