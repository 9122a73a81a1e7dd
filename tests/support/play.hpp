#pragma once
/// Playing a command stream into the 2D shape engine, as the apps do (session::Player).
#include <string>
#include <vector>

#include "core/command.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::test {

/// Plays `commands` into `engine` up to `t_end` [s]; a command the player skips fails the test
/// with its warning (`source` names the stream in it).
void play(sph2d::ShapeEngine& engine, const std::vector<core::Command>& commands, double t_end,
          const std::string& source = "test");

}  // namespace flowsculpt::test
