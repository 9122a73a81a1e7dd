#pragma once
/// The 3D camera of the sketch view (seed 001): an orbit camera around a target point, and the
/// small 4x4 matrix maths it needs (column-major, OpenGL clip conventions). No GL calls here, so
/// the camera is unit tested without a context and the studio app can drive it from the mouse.
#include <array>
#include <optional>

#include "core/math.hpp"

namespace flowsculpt::render {

/// A homogeneous point or direction.
struct Vec4 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float w = 0.0f;
};

/// A 4x4 float matrix stored column-major (element (row, col) at m[col * 4 + row]), the layout
/// glUniformMatrix4fv takes with transpose = GL_FALSE. Default-constructed: identity.
struct Mat4 {
  std::array<float, 16> m{1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f,
                          0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f};

  /// Element at (row, col), both 0..3.
  constexpr float& at(int row, int col) { return m[std::size_t(col * 4 + row)]; }
  constexpr float at(int row, int col) const { return m[std::size_t(col * 4 + row)]; }
  /// Pointer to the 16 floats, for glUniformMatrix4fv.
  const float* data() const { return m.data(); }

  /// Matrix product (this · o): applies o first, then this.
  Mat4 operator*(const Mat4& o) const;
  /// Matrix · column vector.
  Vec4 operator*(Vec4 v) const;
};

/// Right-handed view matrix: the eye at `eye` looks at `target` with `up` (need not be
/// orthogonal to the viewing direction, must not be parallel to it) as the image's up; the
/// camera looks down its −z axis, +x is image right, +y image up (OpenGL's convention).
Mat4 look_at(core::Vec3 eye, core::Vec3 target, core::Vec3 up);

/// OpenGL perspective projection: vertical field of view fov_y [rad] in (0, π), aspect =
/// width / height > 0, clip planes 0 < near_clip < far_clip [m]. Maps view-space
/// depth −near_clip to NDC z = −1 and −far_clip to +1.
Mat4 perspective(float fov_y, float aspect, float near_clip, float far_clip);

/// An orbit camera for the 3D sketch (seed 001). World +y is up. The eye sits on a sphere of
/// radius `distance` around `target`:
///   eye = target + distance · (cos(pitch)·sin(yaw), sin(pitch), cos(pitch)·cos(yaw)),
/// so the default (yaw 0) looks from +z towards −z with world +x to the right of the image,
/// and yaw = π looks from −z with world +x to the left. Positive pitch looks down from above.
///
/// Plain data: set the fields directly or use the helpers (which keep them in range); the
/// helpers take mouse-drag pixels so that the studio app forwards its events unchanged.
struct OrbitCamera {
  /// |pitch| limit [rad], just short of the poles, where the view's up would flip.
  static constexpr float kMaxPitch = 1.5533f;  // 89°
  /// Smallest distance zoom() allows [m].
  static constexpr float kMinDistance = 1e-3f;
  /// Orbit rate of orbit_pixels() [rad per pixel dragged]: 400 px turn by ~π/2.
  static constexpr float kRadiansPerPixel = 0.004f;

  core::Vec3 target{0.0f, 0.0f, 0.0f};  ///< the point orbited around and at the image centre [m]
  float yaw = 0.0f;                     ///< azimuth about world +y [rad], any value (0: eye on +z)
  float pitch = 0.0f;        ///< elevation of the eye above the target [rad], |pitch| <= kMaxPitch
  float distance = 2.0f;     ///< eye to target [m], > 0
  float fov_y = 0.8726646f;  ///< vertical field of view [rad] (50°), in (0, π)
  float near_clip = 0.01f;   ///< near clip plane [m], > 0
  float far_clip = 100.0f;   ///< far clip plane [m], > near_clip

  /// Eye position [m].
  core::Vec3 eye() const;
  /// Unit viewing direction (from the eye towards the target).
  core::Vec3 forward() const;
  /// Unit image-right direction in world space (horizontal: its y is 0).
  core::Vec3 right() const;
  /// Unit image-up direction in world space (orthogonal to forward() and right()).
  core::Vec3 up() const;

  /// World → view matrix (look_at(eye(), target, world +y)).
  Mat4 view() const;
  /// View → clip matrix for an image of the given aspect (width / height > 0).
  Mat4 projection(float aspect) const;
  /// projection(aspect) · view().
  Mat4 view_projection(float aspect) const;

  /// Normalized device coordinates of world point p (x right, y up, z depth; each in [−1, 1]
  /// inside the frustum), or nullopt when p is at or behind the eye plane (clip w <= 0).
  std::optional<core::Vec3> project(core::Vec3 p, float aspect) const;
  /// World size [m] of one pixel at the target's depth in an image `viewport_height` px high.
  float metres_per_pixel(int viewport_height) const;

  /// Turns the eye around the target: yaw += d_yaw, pitch += d_pitch [rad]; pitch is clamped
  /// to ±kMaxPitch, yaw is wrapped into (−π, π].
  void orbit(float d_yaw, float d_pitch);
  /// A mouse drag of (dx, dy) px (image x right, y down) turns the scene with the cursor:
  /// dragging right turns the front of the scene to the right, dragging down shows it more
  /// from above. kRadiansPerPixel per pixel.
  void orbit_pixels(float dx_px, float dy_px);
  /// distance *= factor (> 0; < 1 moves closer), clamped to [kMinDistance, far_clip / 2].
  void zoom(float factor);
  /// Mouse-wheel zoom: `steps` notches (positive: closer), 10 % per notch.
  void zoom_wheel(float steps);
  /// Moves the target (and with it the eye) by dx [m] along right() and dy [m] along up().
  void pan(float dx, float dy);
  /// A mouse drag of (dx, dy) px (image x right, y down) in an image `viewport_height` px high
  /// drags the scene with the cursor: a point at the target's depth stays under the cursor.
  void pan_pixels(float dx_px, float dy_px, int viewport_height);
};

}  // namespace flowsculpt::render
