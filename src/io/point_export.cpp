#include "io/point_export.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "core/atomic_file.hpp"

namespace flowsculpt::io {

namespace {

using sketch3d::Particles;

void put_float(std::string& out, float v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec == std::errc()) {
    out.append(buf.data(), end);
  } else {
    out += "0";
  }
}

/// Appends v as 4 little-endian bytes (IEEE 754 binary32).
void put_le32(std::string& out, std::uint32_t v) {
  if constexpr (std::endian::native == std::endian::big) {
    v = (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
  }
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

void put_le_float(std::string& out, float f) { put_le32(out, std::bit_cast<std::uint32_t>(f)); }

/// byte / 255 as the float nearest to it, so that round(255·value) recovers the byte.
constexpr std::array<float, 256> make_unit_table() {
  std::array<float, 256> t{};
  for (int i = 0; i < 256; ++i) {
    t[std::size_t(i)] = float(double(i) / 255.0);
  }
  return t;
}
constexpr std::array<float, 256> kUnit = make_unit_table();

}  // namespace

std::size_t count_active(const Particles& p) {
  std::size_t n = 0;
  for (std::uint8_t f : p.flags) {
    n += (f & sketch3d::kActive) != 0;
  }
  return n;
}

std::string to_obj(const Particles& p, bool colors) {
  const std::size_t n = count_active(p);
  std::string out;
  out.reserve(120 + n * (colors ? 64 : 36));
  out += "# flowsculpt fluid sketch: ";
  out += std::to_string(n);
  out += colors ? " points, `v x y z r g b` (metres; sRGB colour in [0, 1])\n"
                : " points, `v x y z` (metres)\n";
  out += "o fluid_sketch\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & sketch3d::kActive)) {
      continue;
    }
    out += "v ";
    put_float(out, p.x[i]);
    out += ' ';
    put_float(out, p.y[i]);
    out += ' ';
    put_float(out, p.z[i]);
    if (colors) {
      const core::Rgba8 c = core::Rgba8::unpack(p.rgba[i]);
      out += ' ';
      put_float(out, kUnit[c.r]);
      out += ' ';
      put_float(out, kUnit[c.g]);
      out += ' ';
      put_float(out, kUnit[c.b]);
    }
    out += '\n';
  }
  return out;
}

std::string to_ply(const Particles& p) {
  const std::size_t n = count_active(p);
  std::string out =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment flowsculpt fluid sketch (seed 001 section 4.6): positions in metres, sRGB colour, "
      "age in seconds\n"
      "element vertex " +
      std::to_string(n) +
      "\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "property uchar green\n"
      "property uchar blue\n"
      "property uchar alpha\n"
      "property float age\n"
      "end_header\n";
  out.reserve(out.size() + n * 20);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & sketch3d::kActive)) {
      continue;
    }
    put_le_float(out, p.x[i]);
    put_le_float(out, p.y[i]);
    put_le_float(out, p.z[i]);
    const core::Rgba8 c = core::Rgba8::unpack(p.rgba[i]);
    out += char(c.r);
    out += char(c.g);
    out += char(c.b);
    out += char(c.a);
    put_le_float(out, p.age[i]);
  }
  return out;
}

core::Status export_obj(const std::string& path, const Particles& particles, bool colors) {
  return core::write_file_atomic(path, to_obj(particles, colors));
}

core::Status export_ply(const std::string& path, const Particles& particles) {
  return core::write_file_atomic(path, to_ply(particles));
}

}  // namespace flowsculpt::io
