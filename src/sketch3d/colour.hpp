#pragma once
/// Colour tools of the 3D sketch (not in seed 001; issue 17's artists asked for them): the
/// recolour brush, which repaints what lies inside a sphere towards a colour, and the global
/// hue / saturation / brightness adjustment of everything drawn.
///
/// Both work on the stored 8-bit sRGB colours (straight alpha; alpha is kept) in the HSV
/// "hexcone" model of Smith (1978), per particle and independent of the order, so a run is
/// bit-identical whatever the threads. Undo does not invert them (8 bits round): the studio's
/// undo restores the snapshot before the Command (session/history.hpp), bit for bit.
#include <cstddef>

#include "core/math.hpp"
#include "sketch3d/particles.hpp"

namespace flowsculpt::sketch3d {

/// Hue, saturation and value (brightness) of Smith (1978): h in [0, 360) degrees, s and v in [0, 1].
struct Hsv {
  float h = 0.0f, s = 0.0f, v = 0.0f;
};

/// The HSV of an sRGB colour (alpha ignored); a grey has h = 0, s = 0.
Hsv to_hsv(core::Rgba8 c);
/// The sRGB colour of `hsv` (h taken modulo 360, s and v clamped to [0, 1]), rounded to the
/// nearest 8-bit value, with alpha `a`.
core::Rgba8 from_hsv(Hsv hsv, std::uint8_t a = 255);

/// One global adjustment (the "adjust_color" Command's "hsb"): the hue turns by `hue` degrees
/// [-180, 180]; saturation and brightness are scaled by (1 + saturation) and (1 + brightness),
/// each in [-1, 1] (−1: grey or black, 0: unchanged, 1: doubled, clamped to 1).
struct HsbAdjust {
  float hue = 0.0f;
  float saturation = 0.0f;
  float brightness = 0.0f;
  bool operator==(const HsbAdjust&) const = default;
};

/// `c` adjusted by `a`; alpha kept. The identity adjustment returns `c` unchanged.
core::Rgba8 adjust(core::Rgba8 c, const HsbAdjust& a);

/// `c` moved towards `to` by `strength` in [0, 1] per R, G, B channel (c + s·(to − c),
/// rounded to nearest); alpha kept. Strength 0 keeps c, 1 gives to's R, G, B.
core::Rgba8 towards(core::Rgba8 c, core::Rgba8 to, float strength);

/// The recolour brush: every active particle with ‖p − center‖ <= radius gets
/// towards(its colour, color, strength). Returns how many were inside.
std::size_t recolor(Particles& p, core::Vec3 center, float radius, core::Rgba8 color,
                    float strength);

/// adjust() on every particle's colour (active or not: an inactive one is never drawn again).
void adjust_colors(Particles& p, const HsbAdjust& a);

}  // namespace flowsculpt::sketch3d
