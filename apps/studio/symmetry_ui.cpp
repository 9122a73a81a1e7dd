#include "symmetry_ui.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace flowsculpt::studio {
namespace {

constexpr int kOrders[] = {1, 2, 3, 4, 6, 8, 12};

/// A unit vector at right angles to `axis`: the direction of the first spoke.
core::Vec3 spoke(core::Vec3 axis) {
  const core::Vec3 a = axis * (1.0f / core::length(axis));
  const core::Vec3 u =
      core::cross(std::fabs(a.x) < 0.9f ? core::Vec3{1, 0, 0} : core::Vec3{0, 1, 0}, a);
  return u * (1.0f / core::length(u));
}

}  // namespace

bool SymmetryControls::key(const InputEvent& e) {
  if (e.type != InputEvent::Type::kKey || !e.press || (e.mods & GLFW_MOD_CONTROL)) return false;
  if (e.code == GLFW_KEY_X) {
    s_.mirror ^= core::kMirrorX;
    return true;
  }
  if (e.code == GLFW_KEY_K) {
    const int* next = std::upper_bound(std::begin(kOrders), std::end(kOrders), s_.radial);
    s_.radial = next == std::end(kOrders) ? 1 : *next;
    return true;
  }
  return false;
}

bool SymmetryControls::panel() {
  bool changed = false;
  ImGui::Separator();
  ImGui::TextUnformatted("Symmetry (X: mirror, K: radial)");
  const char* planes[] = {"mirror x", "mirror y", "mirror z"};
  for (int i = 0; i < (three_d_ ? 3 : 2); ++i) {
    if (i > 0) ImGui::SameLine();
    bool on = s_.mirror & (1u << i);
    if (ImGui::Checkbox(planes[i], &on)) {
      s_.mirror = std::uint8_t(on ? s_.mirror | (1u << i) : s_.mirror & ~(1u << i));
      changed = true;
    }
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("New strokes are drawn again, mirrored across the line or plane shown.");
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("radial copies").x - ImGui::GetStyle().ItemInnerSpacing.x);
  changed |= ImGui::SliderInt("radial copies", &s_.radial, 1, core::kMaxRadialOrder);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "New strokes are drawn this many times, turned evenly about the centre "
        "(1: once).");
  return changed;
}

core::Command SymmetryControls::command() const {
  return {.kind = core::CommandKind::kSymmetry,
          .value = float(s_.radial),
          .position = s_.centre,
          .direction = s_.axis,
          .mirror = s_.mirror};
}

std::string SymmetryControls::text() const {
  if (!s_.active()) return "";
  std::string t;
  if (s_.mirror)
    t = "mirror " + std::string(s_.mirror & core::kMirrorX ? "x" : "") +
        (s_.mirror & core::kMirrorY ? "y" : "") + (s_.mirror & core::kMirrorZ ? "z" : "");
  if (s_.radial > 1) t += (t.empty() ? "" : ", ") + std::to_string(s_.radial) + "-fold";
  return t;
}

std::vector<core::Vec2> SymmetryControls::guide_points(core::Box2 box, float step) const {
  std::vector<core::Vec2> out;
  const core::Vec2 c{s_.centre.x, s_.centre.y};
  auto line = [&](core::Vec2 a, core::Vec2 b) {
    const int n = std::max(1, int(core::length(b - a) / step));
    for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (float(k) / float(n)));
  };
  if (s_.mirror & core::kMirrorX) line({c.x, box.lo.y}, {c.x, box.hi.y});
  if (s_.mirror & core::kMirrorY) line({box.lo.x, c.y}, {box.hi.x, c.y});
  if (s_.radial > 1) {
    const float r = 0.5f * std::min(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
    for (const core::SymmetryMap& m :
         core::symmetry_maps_2d({.radial = s_.radial, .centre = s_.centre}))
      line(c, m.point(core::Vec2{c.x, c.y + r}));
  }
  return out;
}

std::vector<std::pair<core::Vec3, core::Vec3>> SymmetryControls::guide_segments(
    core::Box3 v) const {
  std::vector<std::pair<core::Vec3, core::Vec3>> out;
  const core::Vec3 c = s_.centre;
  for (int i = 0; i < 3; ++i) {
    if (!(s_.mirror & (1u << i))) continue;
    // The plane's outline in the volume: the corners with coordinate i at the centre.
    core::Vec3 q[4];
    for (int k = 0; k < 4; ++k) {
      const bool a = k == 1 || k == 2, b = k >= 2;
      float p[3] = {};
      const int j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      const float lo[3] = {v.lo.x, v.lo.y, v.lo.z}, hi[3] = {v.hi.x, v.hi.y, v.hi.z};
      const float cc[3] = {c.x, c.y, c.z};
      p[i] = cc[i], p[j1] = a ? hi[j1] : lo[j1], p[j2] = b ? hi[j2] : lo[j2];
      q[k] = {p[0], p[1], p[2]};
    }
    for (int k = 0; k < 4; ++k) out.push_back({q[k], q[(k + 1) % 4]});
  }
  if (s_.radial > 1) {
    const float r = 0.5f * std::min({v.hi.x - v.lo.x, v.hi.y - v.lo.y, v.hi.z - v.lo.z});
    const core::Vec3 a = s_.axis * (r / core::length(s_.axis));
    out.push_back({c - a, c + a});
    const core::Vec3 u = spoke(s_.axis);
    const core::Symmetry turns{.radial = s_.radial, .centre = c, .axis = s_.axis};
    for (const core::SymmetryMap& m : core::symmetry_maps(turns))
      out.push_back({c, m.point(c + u * r)});
  }
  return out;
}

}  // namespace flowsculpt::studio
