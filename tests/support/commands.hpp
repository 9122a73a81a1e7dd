#pragma once
/// Commands built field by field for tests: every builder starts from a default Command.
#include <string>

#include "core/command.hpp"
#include "core/math.hpp"

namespace flowsculpt::test {

/// A Command of `kind` at time `t` [s], every other field at its default.
core::Command command(double t, core::CommandKind kind);

/// A stroke command (kStrokeBegin / kStrokeExtend / kStrokeEnd) at canvas point `p` [m];
/// `target` is what a kStrokeBegin draws.
core::Command stroke(double t, core::CommandKind kind, core::Vec2 p = {},
                     core::CommandTarget target = core::CommandTarget::kNone);

/// A command that switches something on or off (kAttract, kScale, kTouch, kHand, kFreeze...).
core::Command on_off(double t, core::CommandKind kind, bool on);

/// A command that carries a value (kFlow, kViscosityBegin, kViscosity, kBlow...).
core::Command valued(double t, core::CommandKind kind, float value);

/// kSetParam: the parameter `name` set to `value`.
core::Command set_param(double t, const std::string& name, float value);

/// A 3D brush command (kBrushBegin / kBrushExtend / kBrushEnd) with the tip at `pos` [m],
/// the pen pointing along -z.
core::Command brush(double t, core::CommandKind kind, core::Vec3 pos);

}  // namespace flowsculpt::test
