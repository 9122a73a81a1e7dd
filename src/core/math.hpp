#pragma once
/// Small value types shared by every layer: 2D and 3D vectors, boxes and 8-bit colours.
#include <cmath>
#include <cstdint>

namespace flowsculpt::core {

/// A 2D vector in metres (positions) or metres per second (velocities), single precision.
struct Vec2 {
  float x = 0.0f;
  float y = 0.0f;
  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(float s) const { return {x * s, y * s}; }
  constexpr bool operator==(const Vec2&) const = default;
};
constexpr float dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr float cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline float length(Vec2 a) { return std::sqrt(dot(a, a)); }

/// A 3D vector in metres or metres per second, single precision (the 3D sketch engine).
struct Vec3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  constexpr Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  constexpr bool operator==(const Vec3&) const = default;
};
constexpr float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3 a) { return std::sqrt(dot(a, a)); }

/// An axis-aligned rectangle [lo, hi] in metres.
struct Box2 {
  Vec2 lo;
  Vec2 hi;
  constexpr float width() const { return hi.x - lo.x; }
  constexpr float height() const { return hi.y - lo.y; }
  constexpr bool contains(Vec2 p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
  }
  constexpr bool operator==(const Box2&) const = default;
};

/// An axis-aligned box [lo, hi] in metres (the 3D interaction volume).
struct Box3 {
  Vec3 lo;
  Vec3 hi;
  constexpr bool contains(Vec3 p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
           p.z <= hi.z;
  }
  constexpr bool operator==(const Box3&) const = default;
};

/// An sRGB colour with straight alpha, 8 bits per channel. Packed as 0xAABBGGRR in memory
/// order R, G, B, A so that it uploads to OpenGL as GL_RGBA8 unchanged.
struct Rgba8 {
  std::uint8_t r = 255, g = 255, b = 255, a = 255;
  constexpr std::uint32_t packed() const {
    return std::uint32_t(r) | (std::uint32_t(g) << 8) | (std::uint32_t(b) << 16) |
           (std::uint32_t(a) << 24);
  }
  static constexpr Rgba8 unpack(std::uint32_t v) {
    return {std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16), std::uint8_t(v >> 24)};
  }
  constexpr bool operator==(const Rgba8&) const = default;
};

}  // namespace flowsculpt::core
