#pragma once
/// Record, replay, undo: the living simulation's history of user actions (docs/command-stream.md,
/// "Sessions, undo and autosave"; session files and autosave are in io/command_stream.hpp and
/// io/autosave.hpp).
///
/// History<Engine> (ShapeEngine, seed 000, and Sketch, seed 001; one template, instantiated in
/// history.cpp) is the one door to an engine while the user works: every Command goes through
/// record(), every frame through advance_to(). It keeps
///  - the Command stream, grouped into *actions* (the Commands of one gesture),
///  - a ring of engine snapshots taken at action starts,
///  - the redo stack.
///
/// Determinism. The 2D solver's substeps depend on where advance_to() stops, so History never
/// passes a frame time to the engine: the engine is advanced only to multiples of `tick`
/// (1/60 s) and to Command times. Whatever the frame times, the same Commands give the same
/// state bit for bit; replay() (and opening a saved session) reproduces it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"

namespace flowsculpt::session {

/// What undo does to the simulated clock.
enum class UndoClock : std::uint8_t {
  /// The engine returns to the state just before the undone action, at the time the action
  /// began, and goes on living from there. Cost: one snapshot restore plus the replay from that
  /// snapshot to the action's start (zero with snapshot_every_actions = 1). Default.
  kRewind,
  /// The engine is re-simulated without the action up to the time undo was pressed. Cost grows
  /// with the time since the action began (a minute back is a minute of simulation).
  kKeepTime,
};

struct HistoryOptions {
  /// The grid [s] the engine is advanced on between Commands, > 0 (frame times never reach it).
  double tick = 1.0 / 60.0;
  /// A snapshot is taken at the start of an action when this many actions began since the
  /// last one, >= 1. 1: undo of any action in the ring needs no replay at all.
  std::size_t snapshot_every_actions = 1;
  /// … or when this much simulated time [s] passed since the last one (0: off).
  double snapshot_every_seconds = 0.0;
  /// The ring holds at most this many snapshots (oldest dropped first), >= 1; the snapshot at
  /// the History's start is kept besides, so any action can be undone (slowly when its
  /// snapshot was dropped). Memory: (max_snapshots + 1 + max_redo_snapshots) engine copies.
  std::size_t max_snapshots = 64;
  /// The newest this many redo entries keep the state at the moment undo was pressed, so that
  /// redo right after undo is one restore; deeper ones replay.
  std::size_t max_redo_snapshots = 8;
  UndoClock undo_clock = UndoClock::kRewind;
};

/// A recorded session: the scene it runs on, its Commands, where each action starts (indices
/// into commands, increasing, the first 0) and the simulated time it had reached.
struct Session {
  std::string scene_path;
  std::vector<core::Command> commands;
  std::vector<std::size_t> action_starts;
  double time = 0.0;  ///< [s]
  bool operator==(const Session&) const = default;
};

template <class Engine>
class History {
 public:
  using Snapshot = typename Engine::Snapshot;

  /// Takes over `engine` (which must outlive the History) in its current state; that state is
  /// the permanent base snapshot.
  explicit History(Engine& engine, HistoryOptions options = {});

  /// Marks the start of an action: the following Commands, up to end_action(), are undone
  /// together. An open action is closed first. Without marks, actions are inferred (record()).
  void begin_action();
  /// Closes the open action (explicit or inferred); nothing when none is open.
  void end_action();

  /// Advances the engine to the Command's time (on the tick grid, then exactly to t) and
  /// applies it, appending it to the open action. A Command earlier than time() is applied now
  /// (its t becomes time()). Without an explicit action open, a gesture is inferred: it opens
  /// with stroke_begin, brush_begin, viscosity_begin, touch/hand/erase/emit/recolor on, blow or
  /// flow > 0, or modulate, takes the Commands that continue it (stroke_extend, brush_extend,
  /// viscosity, the same tool still on / still > 0, modulate of the same cell: one slider drag)
  /// and closes with its end (stroke_end, brush_end, off, 0) or before any other Command;
  /// every other Command is an action of its own. A new action
  /// clears the redo stack. A Command that validate_command() refuses is not applied or
  /// recorded ("command: <field>: <what>"); one the engine refuses is recorded all the same (so
  /// a replay refuses it the same way) and its error returned.
  core::Status record(core::Command command);

  /// Advances the living simulation to `t` [s]: the engine goes to the last tick <= t.
  void advance_to(double t);

  /// Removes the last action (closing an open one first). See UndoClock for the time the
  /// engine ends at; the state is bit for bit that of a run that never had the action (a
  /// History given the remaining Commands and advanced to the same time). Error when there
  /// is nothing to undo.
  core::Status undo();
  /// Re-applies the last undone action at its original times: the state is that of the run
  /// that never undid it, at the later of time() and the time undo was pressed. Error when
  /// there is nothing to redo.
  core::Status redo();
  bool can_undo() const { return !starts_.empty(); }
  bool can_redo() const { return !redo_.empty(); }

  /// Plays a whole session into this History as if recorded live (the same actions, then
  /// advance_to(session.time)). Commands the engine refuses are counted in the returned value.
  std::size_t replay(const Session& session);

  /// Opens a session in place of everything recorded: back to the base snapshot (the state
  /// the History started from), the stream, actions, snapshots and redo stack cleared, then
  /// replay(session). The state is that of a fresh History that replayed it.
  std::size_t open(const Session& session);

  /// The live Command stream (undone actions removed) and where each action starts.
  const std::vector<core::Command>& commands() const { return commands_; }
  const std::vector<std::size_t>& action_starts() const { return starts_; }
  std::size_t action_count() const { return starts_.size(); }
  /// The session to save: the stream, its actions and the current time.
  Session session(std::string scene_path) const;
  /// The simulated time the user has reached [s] (the engine may trail it by < tick).
  double time() const { return now_; }
  /// Increases on every change of the stream (record, undo, redo, replay): autosave's "dirty".
  std::uint64_t revision() const { return revision_; }
  std::size_t snapshot_count() const { return ring_.size(); }
  Engine& engine() { return engine_; }
  const Engine& engine() const { return engine_; }

 private:
  struct Mark {  // a snapshot and where in the stream it was taken
    Snapshot state;
    std::size_t applied;  // Commands applied before it
    std::size_t action;   // actions begun before it
    std::uint64_t ticks;
    double now;
  };
  struct Undone {
    std::vector<core::Command> commands;
    double pressed;  // now_ when undo was pressed
    std::optional<Mark> at_press;
  };
  enum class Open : std::uint8_t { kNone, kExplicit, kGesture, kExplicitEmpty };

  Mark mark() const;
  void restore(const Mark& m);
  void advance_ticks(double t);
  void advance_for(const core::Command& c);
  core::Status apply_now(const core::Command& c);
  void start_action(const core::Command& first);
  // Restores the newest snapshot at or before stream index `applied` and replays up to it.
  void rebuild_to(std::size_t applied);

  Engine& engine_;
  HistoryOptions options_;
  std::vector<core::Command> commands_;
  std::vector<std::size_t> starts_;
  std::deque<Mark> ring_;
  std::optional<Mark> base_;
  std::vector<Undone> redo_;
  std::uint64_t ticks_ = 0;  // ticks the engine has been advanced through
  double now_ = 0.0;
  std::uint64_t revision_ = 0;
  Open open_ = Open::kNone;
  core::CommandKind gesture_ = core::CommandKind::kReset;  // the kind that opened a gesture
};

}  // namespace flowsculpt::session
