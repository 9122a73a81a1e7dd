#include "sph2d/params.hpp"

#include "sph2d/shape.hpp"

namespace flowsculpt::sph2d {

namespace {

using core::ParamInfo;

// One row per parameter: the field (its name is the file and Command key), then label, unit,
// lo, lo_open, hi, default, step, log, tooltip, group (core::ParamInfo). What they are in the
// papers: attraction is A of [seed000 eq.2] (w = ρ0 A Δc²), control_radius its h_c, scaling
// [seed000 §4.4], flow [seed000 §4.2], control_damping the drag of ShapeParams, blowing the
// cone of [seed001 eq.3] (blow_range h_cone, blow_speed f_strength at level 1), viscosity ν of
// [seed000 §4.5]. Tooltips are in the words of the picture, not of the equations.
// clang-format off
#define FS_SHAPE(field, ...)                                                             \
  ShapeParam{ParamInfo{#field, __VA_ARGS__},                                             \
             [](ShapeParams& p, Physics&) -> float& { return p.field; }, "shape." #field}
#define FS_PHYSICS(name, expr, file_field, ...)                                          \
  ShapeParam{ParamInfo{name, __VA_ARGS__},                                               \
             [](ShapeParams&, Physics& ph) -> float& { return expr; }, file_field, true}

const ShapeParam kParams[] = {
    FS_SHAPE(attraction, "Pull strength", "m/s^2", -1000.0f, false, 1000.0f, 20.0f, 1.0f, true,
             "How hard the liquid is pulled into the drawn shape while you attract (hold Space). "
             "Negative pushes it away.", "Shaping"),
    FS_SHAPE(control_spacing, "Stroke point spacing", "m", 0.0f, false, 1000.0f, 0.0f, 0.001f, true,
             "How far apart the points of a drawn stroke are (0: automatic, 4 particle "
             "spacings). Wider is smoother and faster, narrower follows the pen closely.", "Shaping"),
    FS_SHAPE(control_radius, "Pull reach", "m", 0.0f, false, 1000.0f, 0.0f, 0.001f, true,
             "How far from a stroke the pull is felt (0: the point spacing). A longer reach "
             "gathers liquid from further away but blurs thin features.", "Shaping"),
    FS_SHAPE(scale_rate, "Scaling speed", "/s", 0.01f, false, 10.0f, 0.5f, 0.01f, true,
             "How fast Scale narrows, then spreads, the selected shape.", "Scaling"),
    FS_SHAPE(scale_min, "Narrowest size", "", 0.05f, false, 1.0f, 0.3f, 0.01f, false,
             "How small Scale squeezes the shape before it spreads again (1: as drawn).", "Scaling"),
    FS_SHAPE(scale_max, "Widest size", "", 1.0f, false, 4.0f, 1.0f, 0.01f, false,
             "How far Scale spreads the shape again (1: back to where it started).", "Scaling"),
    FS_SHAPE(control_damping, "Calming time", "s", 0.01f, false, 10.0f, 0.05f, 0.01f, true,
             "How long pulled liquid takes to calm down in the shape: short stops it where it "
             "lands, long lets it slosh and overshoot.", "Shaping"),
    FS_SHAPE(flow_gain, "Flow speed", "", 0.0f, false, 10.0f, 1.0f, 0.01f, false,
             "How fast the liquid streams along the stroke for each m/s of the hand (Flow).", "Flow"),
    FS_SHAPE(flow_response, "Flow response", "s", 0.01f, false, 10.0f, 0.1f, 0.01f, true,
             "How quickly the stream follows the hand: short reacts at once, long glides.", "Flow"),
    FS_SHAPE(control_refresh, "Pull refresh", "", 0.0f, false, 0.5f, 0.05f, 0.01f, false,
             "Speed against precision: how far the liquid may move (in pull reaches) before the "
             "pull is worked out again. 0: every step, slowest.", "Advanced"),
    FS_SHAPE(blow_range, "Blow reach", "m", 0.01f, false, 100.0f, 0.5f, 0.01f, true,
             "How far blowing reaches into the liquid (the cone's length).", "Blowing"),
    FS_SHAPE(blow_speed, "Blow strength", "m/s", 0.0f, false, 100.0f, 1.0f, 0.01f, true,
             "How fast a full breath pushes the liquid at the mouth of the cone.", "Blowing"),
    FS_SHAPE(blow_response, "Blow response", "s", 0.005f, false, 10.0f, 0.05f, 0.005f, true,
             "How quickly the liquid picks up the blow: short is a gust, long a slow push.", "Blowing"),
    FS_PHYSICS("viscosity", ph.viscosity, "physics.viscosity", "Thickness", "m^2/s", 0.0f, false, 1.0f, 1.0e-6f, 1e-6f, true,
               "How thick the liquid is: 0.000001 flows like water, 0.001 like oil, 0.1 like "
               "honey; thick liquid holds a shape longer.", "Liquid"),
    FS_PHYSICS("gravity_x", ph.gravity.x, "physics.gravity[0]", "Gravity sideways", "m/s^2", -1000.0f, false, 1000.0f, 0.0f, 0.1f, true,
               "Tilts the tank: the liquid runs to the right (positive) or left.", "Liquid"),
    FS_PHYSICS("gravity_y", ph.gravity.y, "physics.gravity[1]", "Gravity vertical", "m/s^2", -1000.0f, false, 1000.0f, -9.81f, 0.1f, true,
               "How hard the liquid falls (-9.81: the Earth's pull; 0: it floats; positive: up).",
               "Liquid"),
};
#undef FS_SHAPE
#undef FS_PHYSICS
// clang-format on

}  // namespace

std::span<const ShapeParam> shape_params() { return kParams; }

float param_value(const ShapeParam& p, const ShapeParams& params, const Physics& physics) {
  ShapeParams sp = params;
  Physics ph = physics;
  return p.ref(sp, ph);
}

core::Status validate(const ShapeParams& p) {
  Physics unused;
  for (const ShapeParam& r : kParams)
    if (!r.physics)
      if (auto s = core::check(r, param_value(r, p, unused)); !s) return s;
  return {};
}

core::Status validate_live_physics(const Physics& physics) {
  const ShapeParams unused;
  for (const ShapeParam& r : kParams) {
    if (!r.physics) continue;
    if (auto s = core::check(r, param_value(r, unused, physics), r.file_field); !s) return s;
  }
  return {};
}

core::Status set_param(ShapeParams& params, Physics& physics, const std::string& name,
                       float value) {
  const ShapeParam* row = core::find(shape_params(), name);
  if (!row) return core::unknown_param(name, core::name_list(shape_params()));
  if (auto s = core::check(*row, value); !s) return s;
  row->ref(params, physics) = value;
  return {};
}

}  // namespace flowsculpt::sph2d
