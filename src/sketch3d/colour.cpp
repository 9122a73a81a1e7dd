#include "sketch3d/colour.hpp"

#include <algorithm>
#include <cmath>

namespace flowsculpt::sketch3d {

namespace {

std::uint8_t to8(float v) { return std::uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

}  // namespace

// Smith (1978), "Color gamut transform pairs": RGB → HSV (the hexcone).
Hsv to_hsv(core::Rgba8 c) {
  const float r = c.r / 255.0f, g = c.g / 255.0f, b = c.b / 255.0f;
  const float mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const float d = mx - mn;
  Hsv out;
  out.v = mx;
  out.s = mx > 0.0f ? d / mx : 0.0f;
  if (d > 0.0f) {
    float h = 0.0f;
    if (mx == r) h = (g - b) / d;
    else if (mx == g) h = 2.0f + (b - r) / d;
    else h = 4.0f + (r - g) / d;
    h *= 60.0f;
    out.h = h < 0.0f ? h + 360.0f : h;
  }
  return out;
}

// Smith (1978): HSV → RGB.
core::Rgba8 from_hsv(Hsv hsv, std::uint8_t a) {
  float h = std::fmod(hsv.h, 360.0f);
  if (h < 0.0f) h += 360.0f;
  const float s = std::clamp(hsv.s, 0.0f, 1.0f), v = std::clamp(hsv.v, 0.0f, 1.0f);
  const float sector = h / 60.0f;
  const int i = std::min(int(sector), 5);
  const float f = sector - float(i);
  const float p = v * (1.0f - s), q = v * (1.0f - s * f), t = v * (1.0f - s * (1.0f - f));
  const float rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return {to8(rgb[i][0] * 255.0f), to8(rgb[i][1] * 255.0f), to8(rgb[i][2] * 255.0f), a};
}

core::Rgba8 adjust(core::Rgba8 c, const HsbAdjust& a) {
  if (a == HsbAdjust{}) return c;
  Hsv hsv = to_hsv(c);
  hsv.h += a.hue;
  hsv.s *= 1.0f + a.saturation;
  hsv.v *= 1.0f + a.brightness;
  return from_hsv(hsv, c.a);
}

core::Rgba8 towards(core::Rgba8 c, core::Rgba8 to, float strength) {
  const float s = std::clamp(strength, 0.0f, 1.0f);
  const auto mix = [s](std::uint8_t x, std::uint8_t y) { return to8(float(x) + s * (float(y) - float(x))); };
  return {mix(c.r, to.r), mix(c.g, to.g), mix(c.b, to.b), c.a};
}

std::size_t recolor(Particles& p, core::Vec3 center, float radius, core::Rgba8 color,
                    float strength) {
  std::size_t inside = 0;
  const float r2 = radius * radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    const core::Vec3 d{p.x[i] - center.x, p.y[i] - center.y, p.z[i] - center.z};
    if (core::dot(d, d) > r2) continue;
    p.rgba[i] = towards(core::Rgba8::unpack(p.rgba[i]), color, strength).packed();
    ++inside;
  }
  return inside;
}

void adjust_colors(Particles& p, const HsbAdjust& a) {
  for (std::uint32_t& c : p.rgba) c = adjust(core::Rgba8::unpack(c), a).packed();
}

}  // namespace flowsculpt::sketch3d
