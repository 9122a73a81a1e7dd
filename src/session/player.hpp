#pragma once
/// Plays a Command stream into an engine — the 2D ShapeEngine (seed 000) or the 3D Sketch
/// (seed 001): each Command is applied at its own simulated time, the engine being advanced
/// to that time first. A scripted demo, a recorded
/// session and a replay all go through here, so replaying a stream reproduces the run bit for
/// bit (the engine's state_hash() is equal).
#include <concepts>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::session {

class Player {
 public:
  /// Plays into `engine`, which must outlive the player; `source` names the stream in messages
  /// (its file name).
  template <class Engine>
  requires std::same_as<Engine, sph2d::ShapeEngine> || std::same_as<Engine, sketch3d::Sketch>
  Player(Engine& engine, std::vector<core::Command> commands, std::string source)
      : apply_([&engine](const core::Command& c) { return engine.apply(c); }),
        advance_([&engine](double t) { engine.advance_to(t); }),
        time_([&engine] { return engine.time(); }),
        commands_(std::move(commands)),
        source_(std::move(source)) {}

  /// Advances the engine to t_end [s], applying every command with t ≤ t_end at its time.
  /// A command that does not apply in the engine's state (e.g. select before any lasso) is
  /// skipped with a warning; the run goes on.
  void advance_to(double t_end);

  /// Commands applied so far.
  std::size_t applied() const { return next_; }
  bool done() const { return next_ == commands_.size(); }
  /// One line per skipped command: "<source>: command <k> (t = <t> s): <why>".
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::function<core::Status(const core::Command&)> apply_;
  std::function<void(double)> advance_;
  std::function<double()> time_;
  std::vector<core::Command> commands_;
  std::string source_;
  std::size_t next_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace flowsculpt::session
