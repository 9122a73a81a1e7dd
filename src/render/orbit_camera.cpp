#include "render/orbit_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace flowsculpt::render {

namespace {

core::Vec3 normalized(core::Vec3 v) {
  const float len = core::length(v);
  FS_ASSERT(len > 0.0f, "cannot normalize a zero vector");
  return v * (1.0f / len);
}

}  // namespace

Mat4 Mat4::operator*(const Mat4& o) const {
  Mat4 r;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      float s = 0.0f;
      for (int k = 0; k < 4; ++k) {
        s += at(row, k) * o.at(k, col);
      }
      r.at(row, col) = s;
    }
  }
  return r;
}

Vec4 Mat4::operator*(Vec4 v) const {
  auto row = [&](int r) {
    return at(r, 0) * v.x + at(r, 1) * v.y + at(r, 2) * v.z + at(r, 3) * v.w;
  };
  return {row(0), row(1), row(2), row(3)};
}

Mat4 look_at(core::Vec3 eye, core::Vec3 target, core::Vec3 up) {
  const core::Vec3 f = normalized(target - eye);
  const core::Vec3 s = normalized(core::cross(f, up));
  const core::Vec3 u = core::cross(s, f);
  Mat4 v;
  v.at(0, 0) = s.x;
  v.at(0, 1) = s.y;
  v.at(0, 2) = s.z;
  v.at(1, 0) = u.x;
  v.at(1, 1) = u.y;
  v.at(1, 2) = u.z;
  v.at(2, 0) = -f.x;
  v.at(2, 1) = -f.y;
  v.at(2, 2) = -f.z;
  v.at(0, 3) = -core::dot(s, eye);
  v.at(1, 3) = -core::dot(u, eye);
  v.at(2, 3) = core::dot(f, eye);
  return v;
}

Mat4 perspective(float fov_y, float aspect, float near_clip, float far_clip) {
  FS_ASSERT(fov_y > 0.0f && fov_y < std::numbers::pi_v<float>, "fov_y must be in (0, pi)");
  FS_ASSERT(aspect > 0.0f, "aspect must be positive");
  FS_ASSERT(near_clip > 0.0f && far_clip > near_clip, "need 0 < near_clip < far_clip");
  const float f = 1.0f / std::tan(0.5f * fov_y);
  Mat4 p;
  p.at(0, 0) = f / aspect;
  p.at(1, 1) = f;
  p.at(2, 2) = (far_clip + near_clip) / (near_clip - far_clip);
  p.at(2, 3) = 2.0f * far_clip * near_clip / (near_clip - far_clip);
  p.at(3, 2) = -1.0f;
  p.at(3, 3) = 0.0f;
  return p;
}

core::Vec3 OrbitCamera::eye() const {
  const float cp = std::cos(pitch);
  return target + core::Vec3{cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw)} * distance;
}

core::Vec3 OrbitCamera::forward() const {
  const float cp = std::cos(pitch);
  return core::Vec3{-cp * std::sin(yaw), -std::sin(pitch), -cp * std::cos(yaw)};
}

core::Vec3 OrbitCamera::right() const { return {std::cos(yaw), 0.0f, -std::sin(yaw)}; }

core::Vec3 OrbitCamera::up() const { return core::cross(right(), forward()); }

Mat4 OrbitCamera::view() const { return look_at(eye(), target, {0.0f, 1.0f, 0.0f}); }

Mat4 OrbitCamera::projection(float aspect) const {
  return perspective(fov_y, aspect, near_clip, far_clip);
}

Mat4 OrbitCamera::view_projection(float aspect) const { return projection(aspect) * view(); }

std::optional<core::Vec3> OrbitCamera::project(core::Vec3 p, float aspect) const {
  const Vec4 c = view_projection(aspect) * Vec4{p.x, p.y, p.z, 1.0f};
  if (!(c.w > 0.0f)) {
    return std::nullopt;
  }
  return core::Vec3{c.x / c.w, c.y / c.w, c.z / c.w};
}

float OrbitCamera::metres_per_pixel(int viewport_height) const {
  FS_ASSERT(viewport_height > 0, "viewport height must be positive");
  return 2.0f * distance * std::tan(0.5f * fov_y) / float(viewport_height);
}

void OrbitCamera::orbit(float d_yaw, float d_pitch) {
  constexpr float kPi = std::numbers::pi_v<float>;
  yaw = std::remainder(yaw + d_yaw, 2.0f * kPi);  // in [−π, π]
  if (yaw <= -kPi) {
    yaw += 2.0f * kPi;
  }
  pitch = std::clamp(pitch + d_pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::orbit_pixels(float dx_px, float dy_px) {
  // Dragging right moves the eye to the left of the scene (yaw decreases), so the scene's
  // front turns right with the cursor; dragging down raises the eye.
  orbit(-dx_px * kRadiansPerPixel, dy_px * kRadiansPerPixel);
}

void OrbitCamera::zoom(float factor) {
  FS_ASSERT(factor > 0.0f, "zoom factor must be positive");
  distance = std::clamp(distance * factor, kMinDistance, std::max(kMinDistance, 0.5f * far_clip));
}

void OrbitCamera::zoom_wheel(float steps) { zoom(std::pow(0.9f, steps)); }

void OrbitCamera::pan(float dx, float dy) { target = target + right() * dx + up() * dy; }

void OrbitCamera::pan_pixels(float dx_px, float dy_px, int viewport_height) {
  // The scene follows the cursor, so the target moves the other way: left for a drag to the
  // right, up for a drag down (image y points down).
  const float mpp = metres_per_pixel(viewport_height);
  pan(-dx_px * mpp, dy_px * mpp);
}

}  // namespace flowsculpt::render
