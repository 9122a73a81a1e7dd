#pragma once
/// `--set NAME=VALUE` (flowsculpt render, flowsculpt-studio): a parameter of either engine's
/// table (sph2d::shape_params(), sketch3d::float_params()) given on the command line becomes a
/// "set" Command at t = 0, recorded like one from the panel. Checked before anything opens or
/// is written: an unknown name or a value out of range is one line naming the option.
#include <span>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"

namespace flowsculpt::session {

/// Which engine a parameter belongs to.
enum class Engine : unsigned char { kShape, kSketch };

/// One --set, checked against its engine's table.
struct ParamSet {
  Engine engine = Engine::kShape;
  core::Command command;  ///< kSetParam at t = 0
};

/// Parses and checks every --set; the error is "--set TEXT: why" (the name unknown to both
/// tables, listing them, or the value out of its row's range).
core::Result<std::vector<ParamSet>> parse_param_sets(std::span<const std::string> texts);

/// The Commands of `sets` for a scene of `engine`, in the order given; a set for the other
/// engine is an error ("--set brush_size: a 3D sketch parameter; this is a 2D scene").
core::Result<std::vector<core::Command>> param_commands(std::span<const ParamSet> sets,
                                                        Engine engine);

}  // namespace flowsculpt::session
