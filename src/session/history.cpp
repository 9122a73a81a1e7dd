#include "session/history.hpp"

#include <algorithm>
#include <cmath>

#include "session/commands.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::session {

using core::Command;
using core::CommandKind;

namespace {

/// Does `c` continue the inferred gesture opened by `opener`? (end: it joins and closes it.)
bool continues(const Command& opener, const Command& c, bool& end) {
  end = false;
  switch (opener.kind) {
    case CommandKind::kStrokeBegin:
      end = c.kind == CommandKind::kStrokeEnd;
      return end || c.kind == CommandKind::kStrokeExtend;
    case CommandKind::kBrushBegin:
      end = c.kind == CommandKind::kBrushEnd;
      return end || c.kind == CommandKind::kBrushExtend;
    case CommandKind::kViscosityBegin:
      return c.kind == CommandKind::kViscosity;
    case CommandKind::kTouch:
    case CommandKind::kHand:
    case CommandKind::kErase:
    case CommandKind::kEmit:
    case CommandKind::kRecolor:
      if (c.kind != opener.kind) return false;
      end = !c.on;
      return true;
    case CommandKind::kModulate:  // one slider drag on one cell of the matrix
      return c.kind == opener.kind && c.name == opener.name;
    case CommandKind::kBlow:
    case CommandKind::kFlow:
      if (c.kind != opener.kind) return false;
      end = c.value <= 0.0f;
      return true;
    default:
      return false;
  }
}

/// Does `c` open a gesture (an inferred action of several Commands)?
bool opens_gesture(const Command& c) {
  switch (c.kind) {
    case CommandKind::kStrokeBegin:
    case CommandKind::kBrushBegin:
    case CommandKind::kViscosityBegin:
      return true;
    case CommandKind::kTouch:
    case CommandKind::kHand:
    case CommandKind::kErase:
    case CommandKind::kEmit:
    case CommandKind::kRecolor:
      return c.on;
    case CommandKind::kModulate:
      return true;
    case CommandKind::kBlow:
    case CommandKind::kFlow:
      return c.value > 0.0f;
    default:
      return false;
  }
}

}  // namespace

// --- History -----------------------------------------------------------------------------------

template <class Engine>
History<Engine>::History(Engine& engine, HistoryOptions options)
    : engine_(engine), options_(options) {
  FS_ASSERT(options_.tick > 0 && options_.snapshot_every_actions >= 1 &&
                options_.max_snapshots >= 1 && options_.snapshot_every_seconds >= 0,
            "HistoryOptions out of range");
  now_ = engine_.time();
  ticks_ = std::uint64_t(std::floor(now_ / options_.tick));
  base_.emplace(mark());
}

template <class Engine>
typename History<Engine>::Mark History<Engine>::mark() const {
  return Mark{engine_.snapshot(), commands_.size(), starts_.size(), ticks_, now_};
}

template <class Engine>
void History<Engine>::restore(const Mark& m) {
  engine_.restore(m.state);
  ticks_ = m.ticks;
  now_ = m.now;
}

template <class Engine>
void History<Engine>::advance_ticks(double t) {
  // Tick k ends at k·tick, computed the same way on every run (never accumulated).
  while (double(ticks_ + 1) * options_.tick <= t) {
    ++ticks_;
    engine_.advance_to(double(ticks_) * options_.tick);
  }
}

template <class Engine>
void History<Engine>::advance_for(const Command& c) {
  advance_ticks(c.t);
  engine_.advance_to(c.t);
  now_ = std::max(now_, c.t);
}

template <class Engine>
core::Status History<Engine>::apply_now(const Command& c) {
  advance_for(c);
  return engine_.apply(c);
}

template <class Engine>
void History<Engine>::advance_to(double t) {
  if (t <= now_) return;
  advance_ticks(t);
  now_ = t;
}

template <class Engine>
void History<Engine>::begin_action() {
  end_action();
  open_ = Open::kExplicitEmpty;
}

template <class Engine>
void History<Engine>::end_action() {
  open_ = Open::kNone;
}

template <class Engine>
void History<Engine>::start_action(const Command& first) {
  redo_.clear();
  advance_for(first);  // the snapshot is the state just before the action's first Command
  const Mark* last = ring_.empty() ? &*base_ : &ring_.back();
  const bool due =
      ring_.empty() || starts_.size() - last->action >= options_.snapshot_every_actions ||
      (options_.snapshot_every_seconds > 0 &&
       now_ - last->now >= options_.snapshot_every_seconds);
  if (due) {
    ring_.push_back(mark());
    if (ring_.size() > options_.max_snapshots) ring_.pop_front();
  }
  starts_.push_back(commands_.size());
}

template <class Engine>
core::Status History<Engine>::record(Command c) {
  if (auto st = validate_command(c); !st) return core::Error{"command: " + st.error().message};
  c = normalized(c);
  if (c.t < now_) c.t = now_;

  bool end = false;
  if (open_ == Open::kGesture && !continues(commands_[starts_.back()], c, end)) open_ = Open::kNone;
  if (open_ == Open::kNone || open_ == Open::kExplicitEmpty) {
    start_action(c);
    if (open_ == Open::kExplicitEmpty) {
      open_ = Open::kExplicit;
    } else if (opens_gesture(c)) {
      open_ = Open::kGesture;
    }
  }
  core::Status st = apply_now(c);
  commands_.push_back(c);
  ++revision_;
  if (open_ == Open::kGesture && end) open_ = Open::kNone;
  return st;
}

template <class Engine>
void History<Engine>::rebuild_to(std::size_t applied) {
  const Mark* from = &*base_;
  for (auto it = ring_.rbegin(); it != ring_.rend(); ++it) {
    if (it->applied <= applied) {
      from = &*it;
      break;
    }
  }
  restore(*from);
  for (std::size_t k = from->applied; k < applied; ++k) (void)apply_now(commands_[k]);
}

template <class Engine>
core::Status History<Engine>::undo() {
  end_action();
  if (starts_.empty()) return core::Error{"undo: nothing to undo"};
  const std::size_t first = starts_.back();
  Undone u{{commands_.begin() + std::ptrdiff_t(first), commands_.end()}, now_, std::nullopt};
  if (options_.max_redo_snapshots > 0) {
    u.at_press.emplace(mark());
    // Only the newest max_redo_snapshots entries keep theirs.
    if (redo_.size() >= options_.max_redo_snapshots)
      redo_[redo_.size() - options_.max_redo_snapshots].at_press.reset();
  }
  const double pressed = now_;
  const double began = commands_[first].t;
  starts_.pop_back();
  // Snapshots taken after the action began contain it.
  while (!ring_.empty() && ring_.back().action > starts_.size()) ring_.pop_back();
  rebuild_to(first);
  commands_.resize(first);
  if (options_.undo_clock == UndoClock::kRewind) {
    Command at = u.commands.front();
    at.t = began;
    advance_for(at);  // where the live run stood just before the action's first Command
    now_ = began;
  } else {
    advance_to(pressed);
  }
  redo_.push_back(std::move(u));
  ++revision_;
  return {};
}

template <class Engine>
core::Status History<Engine>::redo() {
  end_action();
  if (redo_.empty()) return core::Error{"redo: nothing to redo"};
  Undone u = std::move(redo_.back());
  redo_.pop_back();
  const double target = std::max(now_, u.pressed);
  const bool instant = u.at_press && now_ <= u.pressed;
  if (instant) {
    restore(*u.at_press);  // the very state undo left
  } else {
    // The kept stream from its nearest snapshot, the action at its original times, then on.
    rebuild_to(commands_.size());
    for (const Command& c : u.commands) (void)apply_now(c);
    advance_to(target);
  }
  starts_.push_back(commands_.size());
  commands_.insert(commands_.end(), u.commands.begin(), u.commands.end());
  ++revision_;
  return {};
}

template <class Engine>
std::size_t History<Engine>::replay(const Session& session) {
  std::size_t refused = 0;
  std::size_t next_start = 0;
  for (std::size_t k = 0; k < session.commands.size(); ++k) {
    if (next_start < session.action_starts.size() && session.action_starts[next_start] == k) {
      begin_action();
      ++next_start;
    }
    if (!record(session.commands[k])) ++refused;
  }
  end_action();
  advance_to(session.time);
  return refused;
}

template <class Engine>
std::size_t History<Engine>::open(const Session& session) {
  restore(*base_);
  commands_.clear();
  starts_.clear();
  ring_.clear();
  redo_.clear();
  open_ = Open::kNone;
  ++revision_;
  return replay(session);
}

template <class Engine>
Session History<Engine>::session(std::string scene_path) const {
  return Session{std::move(scene_path), commands_, starts_, now_};
}

template class History<sph2d::ShapeEngine>;
template class History<sketch3d::Sketch>;

}  // namespace flowsculpt::session
