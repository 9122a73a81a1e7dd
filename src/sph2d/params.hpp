#pragma once
/// The one description of the 2D engine's settable parameters (core/param_table.hpp): the
/// shape-design operators' ShapeParams ([seed000 §4.1]–[seed000 §4.6], blowing [seed001 §4.5.2])
/// and the liquid's live Physics (viscosity, gravity). The studio panel, the scene file
/// ("shape" and "physics"), the "set" Command, validate() and `--set` read this table.
#include <span>
#include <string>

#include "core/error.hpp"
#include "core/param_table.hpp"
#include "sph2d/scene.hpp"

namespace flowsculpt::sph2d {

struct ShapeParams;

/// A row: the description and where the value lives.
struct ShapeParam : core::ParamInfo {
  float& (*ref)(ShapeParams&, Physics&) = nullptr;  ///< the field
  /// Its path in the scene file: "shape.attraction", "physics.viscosity", "physics.gravity[0]".
  std::string_view file_field;
  /// In the liquid's Physics (the scene file's "physics"), not in ShapeParams ("shape").
  bool physics = false;
};

/// Every settable parameter, in the panel's (and docs/command-stream.md's) order.
std::span<const ShapeParam> shape_params();

/// The value of row `p` (a const read through ref).
float param_value(const ShapeParam& p, const ShapeParams& params, const Physics& physics);

/// Checks every ShapeParams field against its row; the error names it
/// ("scale_min: must be in [0.05, 1], got 2").
core::Status validate(const ShapeParams& p);
/// Checks the Physics rows (viscosity, gravity); the error names the scene field
/// ("physics.viscosity: must be in [0, 1] m^2/s, got 2").
core::Status validate_live_physics(const Physics& physics);

/// Sets the parameter `name` from a "set" Command (or --set); errors name the parameter.
/// Nothing changes on an error.
core::Status set_param(ShapeParams& params, Physics& physics, const std::string& name,
                       float value);

}  // namespace flowsculpt::sph2d
