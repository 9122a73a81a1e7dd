#include "sketch3d/modulation.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::sketch3d {

std::string_view to_string(ModSource s) { return core::name_of(kModSourceNames, s); }

std::string_view to_string(ModTarget t) { return core::name_of(kModTargetNames, t); }

namespace {

float clamp_or_zero(float v, float lo, float hi) {
  if (std::isnan(v)) {
    return 0.0f;
  }
  return std::clamp(v, lo, hi);
}

}  // namespace

float source_value(ModSource source, const SourceValues& values) {
  switch (source) {
    case ModSource::kJoystickX:
      return clamp_or_zero(values.joystick_x, -1.0f, 1.0f);
    case ModSource::kJoystickY:
      return clamp_or_zero(values.joystick_y, -1.0f, 1.0f);
    case ModSource::kVelocity:
      return clamp_or_zero(values.velocity, 0.0f, 1.0f);
    case ModSource::kPressure:
      return clamp_or_zero(values.pressure, 0.0f, 1.0f);
    case ModSource::kBlow:
      return clamp_or_zero(values.blow, 0.0f, 1.0f);
    case ModSource::kMicLevel:
    case ModSource::kMicLow:
    case ModSource::kMicMid:
    case ModSource::kMicHigh:
      return clamp_or_zero(values.audio[std::size_t(source) - std::size_t(ModSource::kMicLevel)],
                           0.0f, 1.0f);
  }
  return 0.0f;
}

std::string binding_name(ModSource source, ModTarget target) {
  return std::string(to_string(source)) + "_to_" + std::string(to_string(target));
}

bool parse_binding_name(std::string_view name, ModSource& source, ModTarget& target) {
  const std::size_t at = name.find("_to_");
  if (at == std::string_view::npos) return false;
  const auto s = core::value_named(kModSourceNames, name.substr(0, at));
  const auto t = core::value_named(kModTargetNames, name.substr(at + 4));
  if (!s || !t) return false;
  source = *s, target = *t;
  return true;
}

void set_binding(std::vector<Modulation>& mods, const Modulation& m) {
  const bool idle = !(m.weight > 0.0f) || (m.target != ModTarget::kColor && m.offset == 0.0f);
  bool placed = false;
  std::size_t w = 0;
  for (std::size_t i = 0; i < mods.size(); ++i) {
    if (mods[i].source == m.source && mods[i].target == m.target) {
      if (placed || idle) continue;
      mods[i] = m;
      placed = true;
    }
    mods[w++] = mods[i];
  }
  mods.resize(w);
  if (!placed && !idle) mods.push_back(m);
}

// [seed001 §4.4], [seed001 eq.5].
float modulate(float base, ModTarget target, std::span<const Modulation> mods,
               const SourceValues& values) {
  FS_ASSERT(target != ModTarget::kColor, "colour is modulated by modulate_color ([seed001 eq.6]–[seed001 eq.7])");
  float a = base;
  for (const Modulation& m : mods) {
    if (m.target == target) {
      a += source_value(m.source, values) * m.weight * m.offset;
    }
  }
  return a;
}

// [seed001 §4.4], [seed001 eq.6] (weights) and [seed001 eq.7] (convex combination).
ColorF modulate_color_f(core::Rgba8 base, std::span<const Modulation> mods,
                        const SourceValues& values) {
  std::size_t n_active = 0;
  for (const Modulation& m : mods) {
    if (m.target == ModTarget::kColor && m.weight > 0.0f) {
      ++n_active;
    }
  }
  const ColorF cb = {float(base.r), float(base.g), float(base.b), float(base.a)};
  if (n_active == 0) {
    return cb;
  }
  const float n = float(n_active);
  float alpha_sum = 0.0f;
  ColorF acc = {0.0f, 0.0f, 0.0f, 0.0f};
  for (const Modulation& m : mods) {
    if (m.target != ModTarget::kColor || !(m.weight > 0.0f)) {
      continue;
    }
    const float alpha_m = std::fabs(source_value(m.source, values)) * m.weight / n;  // [seed001 eq.6]
    alpha_sum += alpha_m;
    const ColorF cm = {float(m.color.r), float(m.color.g), float(m.color.b), float(m.color.a)};
    for (int k = 0; k < 4; ++k) {
      acc[k] += alpha_m * cm[k];
    }
  }
  const float alpha_b = 1.0f - alpha_sum;
  ColorF c{};
  for (int k = 0; k < 4; ++k) {
    c[k] = alpha_b * cb[k] + acc[k];  // [seed001 eq.7]
  }
  return c;
}

core::Rgba8 modulate_color(core::Rgba8 base, std::span<const Modulation> mods,
                           const SourceValues& values) {
  const ColorF c = modulate_color_f(base, mods, values);
  const auto to8 = [](float v) { return std::uint8_t(std::clamp(std::lround(v), 0L, 255L)); };
  return {to8(c[0]), to8(c[1]), to8(c[2]), to8(c[3])};
}

}  // namespace flowsculpt::sketch3d
