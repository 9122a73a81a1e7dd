// Record, replay, undo (session/history.hpp): engine snapshots, undo/redo in the living
// simulation against runs that never had the action, session files and autosave.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "io/autosave.hpp"
#include "io/command_stream.hpp"
#include "session/history.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"
#include "support/canvas.hpp"
#include "support/commands.hpp"
#include "support/files.hpp"
#include "support/sketch.hpp"

namespace {

using namespace flowsculpt;
using core::Command;
using core::CommandKind;
using core::CommandTarget;
using core::Vec2;
using core::Vec3;
using session::History;
using session::HistoryOptions;
using session::Session;
using session::UndoClock;
using test::brush;
using test::make_sketch;
using test::on_off;
using test::set_param;
using test::stroke;

/// The canvas with a square of fluid that fills most of it.
sph2d::SceneDesc canvas(float dx = 0.02f) {
  return test::weightless_canvas({core::Box2{{0.15f, 0.15f}, {0.85f, 0.85f}}}, dx);
}

/// Action `i` of a 2D session starting at t0: alternately a control stroke, attract on/off or
/// a parameter change (each an action of its own, inferred).
std::vector<Command> action2d(int i, double t0) {
  switch (i % 3) {
    case 0: {
      const float y = 0.3f + 0.05f * float(i % 8);
      return {stroke(t0, CommandKind::kStrokeBegin, {0.3f, y}, CommandTarget::kControl),
              stroke(t0 + 0.02, CommandKind::kStrokeExtend, {0.5f, y + 0.05f}),
              stroke(t0 + 0.04, CommandKind::kStrokeExtend, {0.7f, y}),
              stroke(t0 + 0.05, CommandKind::kStrokeEnd)};
    }
    case 1:
      return {on_off(t0, CommandKind::kAttract, (i / 3) % 2 == 0)};
    default:
      return {set_param(t0, "attraction", 10.0f + float(i % 7))};
  }
}

/// Records `n` actions spaced `gap` seconds, advancing with irregular "frames" in between.
template <class E>
void record_actions(History<E>& h, int n, double gap, double t0,
                    std::vector<Command> (*make)(int, double), bool strict = true) {
  for (int i = 0; i < n; ++i) {
    const double t = t0 + gap * i;
    for (const Command& c : make(i, t)) {
      const core::Status st = h.record(c);
      if (strict) {
        ASSERT_TRUE(st.ok()) << "action " << i << ": " << st.error().message;
      }
      h.advance_to(c.t + 0.003 * (i % 3));  // frames that never land on the tick grid
    }
    h.advance_to(t + 0.7 * gap);
  }
}

// --- snapshots ---------------------------------------------------------------------------------

TEST(ShapeSnapshot, RestoreGivesTheSameHashAndTheSameFuture) {
  sph2d::ShapeEngine e(canvas());
  for (const Command& c : action2d(0, 0.0)) ASSERT_TRUE(e.apply(c).ok());
  ASSERT_TRUE(e.apply(on_off(0.0, CommandKind::kAttract, true)).ok());
  e.advance_to(0.2);
  const auto snap = e.snapshot();
  const std::uint64_t at_snap = e.state_hash();
  EXPECT_EQ(snap.time(), e.time());
  e.advance_to(0.4);
  ASSERT_TRUE(e.apply(set_param(0.4, "attraction", 50)).ok());
  e.advance_to(0.5);
  const std::uint64_t later = e.state_hash();
  ASSERT_NE(later, at_snap);

  e.restore(snap);
  EXPECT_EQ(e.state_hash(), at_snap);
  e.advance_to(0.4);
  ASSERT_TRUE(e.apply(set_param(0.4, "attraction", 50)).ok());
  e.advance_to(0.5);
  EXPECT_EQ(e.state_hash(), later) << "the restored engine's force hook must act on it";

  // Reset after a restore installs exactly one hook: the same run as a fresh engine's.
  sph2d::ShapeEngine f(canvas());
  for (auto* x : {&e, &f}) {
    ASSERT_TRUE(x->apply(Command{}).ok());  // reset: back to t = 0
    for (Command c : action2d(0, 0.0)) ASSERT_TRUE(x->apply(c).ok());
    ASSERT_TRUE(x->apply(on_off(0.0, CommandKind::kAttract, true)).ok());
    x->advance_to(0.2);
  }
  EXPECT_EQ(e.state_hash(), f.state_hash());
}

/// Action `i` of a 3D session: a short brush stroke (begin, 5 extends, end) or a hand push.
std::vector<Command> action3d(int i, double t0) {
  const float y = 0.6f + 0.1f * float(i % 8);
  if (i % 4 == 3) {
    Command on = on_off(t0, CommandKind::kHand, true),
            off = on_off(t0 + 0.1, CommandKind::kHand, false);
    on.position = {0.0f, y, 0.0f};
    return {on, off};
  }
  std::vector<Command> s;
  for (int k = 0; k <= 5; ++k)
    s.push_back(brush(t0 + k / 60.0, k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend,
                      {-0.4f + 0.16f * float(k), y, 0.0f}));
  s.push_back(brush(t0 + 6 / 60.0, CommandKind::kBrushEnd, {}));
  return s;
}

TEST(SketchSnapshot, RestoreGivesTheSameHashAndTheSameFuture) {
  sketch3d::Sketch s = make_sketch();
  for (const Command& c : action3d(0, 0.0)) {
    s.advance_to(c.t);
    ASSERT_TRUE(s.apply(c).ok());
  }
  s.advance_to(0.5);
  const auto snap = s.snapshot();
  const std::uint64_t at_snap = s.state_hash();
  for (const Command& c : action3d(1, 0.5)) {
    s.advance_to(c.t);
    ASSERT_TRUE(s.apply(c).ok());
  }
  s.advance_to(1.0);
  const std::uint64_t later = s.state_hash();
  ASSERT_NE(later, at_snap);
  s.restore(snap);
  EXPECT_EQ(s.state_hash(), at_snap);
  for (const Command& c : action3d(1, 0.5)) {
    s.advance_to(c.t);
    ASSERT_TRUE(s.apply(c).ok());
  }
  s.advance_to(1.0);
  EXPECT_EQ(s.state_hash(), later);
}

// --- actions -----------------------------------------------------------------------------------

TEST(History, InfersGesturesAndHonoursExplicitActions) {
  sph2d::ShapeEngine e(canvas(0.05f));
  History<sph2d::ShapeEngine> h(e);
  for (const Command& c : action2d(0, 0.1)) ASSERT_TRUE(h.record(c).ok());  // one stroke
  ASSERT_TRUE(h.record(on_off(0.2, CommandKind::kAttract, true)).ok());
  ASSERT_TRUE(h.record(set_param(0.3, "attraction", 30)).ok());
  EXPECT_EQ(h.action_starts(), (std::vector<std::size_t>{0, 4, 5}));
  h.begin_action();
  ASSERT_TRUE(h.record(set_param(0.4, "attraction", 31)).ok());
  ASSERT_TRUE(h.record(set_param(0.4, "scale_rate", 1)).ok());
  h.end_action();
  EXPECT_EQ(h.action_count(), 4u);
  ASSERT_TRUE(h.undo().ok());
  EXPECT_EQ(h.commands().size(), 6u) << "both commands of the explicit action are gone";
  // A refused Command is recorded (a replay refuses it too); an invalid one is not.
  EXPECT_FALSE(h.record(stroke(0.5, CommandKind::kStrokeEnd)).ok());
  EXPECT_EQ(h.commands().size(), 7u);
  Command bad = set_param(0.5, "attraction", std::nanf(""));
  EXPECT_FALSE(h.record(bad).ok());
  EXPECT_EQ(h.commands().size(), 7u);
  // A new action cleared the redo stack.
  EXPECT_FALSE(h.can_redo());
  EXPECT_FALSE(h.redo().ok());
}

// --- undo / redo against runs that never had the action --------------------------------------

template <class E>
void check_undo_redo(E& live, E& fresh, E& again, std::vector<Command> (*make)(int, double),
                     UndoClock clock, int steps_back) {
  HistoryOptions opt;
  opt.undo_clock = clock;
  opt.snapshot_every_actions = 3;  // undo replays from a snapshot up to 2 actions back
  const int n = 8;
  const double gap = 0.25;
  History<E> h(live, opt);
  record_actions(h, n, gap, 0.05, make);
  const double pressed = h.time();
  const std::uint64_t original = live.state_hash();

  for (int k = 0; k < steps_back; ++k) ASSERT_TRUE(h.undo().ok());
  EXPECT_EQ(h.action_count(), std::size_t(n - steps_back));
  const double began = 0.05 + gap * (n - steps_back);
  EXPECT_DOUBLE_EQ(h.time(), clock == UndoClock::kRewind ? began : pressed);

  // A run that never had the undone actions, with other frame times, to the same time.
  History<E> f(fresh);
  for (int i = 0; i < n - steps_back; ++i)
    for (const Command& c : make(i, 0.05 + gap * i)) ASSERT_TRUE(f.record(c).ok());
  if (clock == UndoClock::kRewind) {
    // The live run stood just before the undone action's first Command.
    f.advance_to(began);
    fresh.advance_to(began);
  } else {
    f.advance_to(pressed);
  }
  EXPECT_EQ(live.state_hash(), fresh.state_hash());

  // Replaying the remaining stream (what "open session" does) gives the same state.
  History<E> r(again);
  r.replay(h.session("scene"));
  EXPECT_EQ(again.state_hash(), live.state_hash());

  for (int k = 0; k < steps_back; ++k) ASSERT_TRUE(h.redo().ok());
  EXPECT_EQ(live.state_hash(), original);
  EXPECT_DOUBLE_EQ(h.time(), pressed);
  EXPECT_EQ(h.action_count(), std::size_t(n));
}

TEST(History, ShapeUndoRewindsToBeforeTheActionAndRedoRestores) {
  sph2d::ShapeEngine a(canvas(0.04f)), b(canvas(0.04f)), c(canvas(0.04f));
  check_undo_redo(a, b, c, action2d, UndoClock::kRewind, 3);  // ~300 particles
}

TEST(History, ShapeUndoKeepingTheClockEqualsARunWithoutTheAction) {
  sph2d::ShapeEngine a(canvas(0.04f)), b(canvas(0.04f)), c(canvas(0.04f));
  check_undo_redo(a, b, c, action2d, UndoClock::kKeepTime, 2);
}

TEST(History, SketchUndoRewindsAndRedoRestores) {
  sketch3d::Sketch a = make_sketch(), b = make_sketch(), c = make_sketch();
  check_undo_redo(a, b, c, action3d, UndoClock::kRewind, 3);
}

TEST(History, SketchUndoKeepingTheClockEqualsARunWithoutTheAction) {
  sketch3d::Sketch a = make_sketch(), b = make_sketch(), c = make_sketch();
  check_undo_redo(a, b, c, action3d, UndoClock::kKeepTime, 2);
}

TEST(History, RedoAfterTheSimulationWentOnReplays) {
  sph2d::ShapeEngine live(canvas(0.04f)), fresh(canvas(0.04f));
  History<sph2d::ShapeEngine> h(live);
  record_actions(h, 4, 0.2, 0.05, action2d);
  ASSERT_TRUE(h.undo().ok());
  h.advance_to(h.time() + 1.0);  // the living simulation went on past the undo time
  const double now = h.time();
  ASSERT_TRUE(h.redo().ok());
  History<sph2d::ShapeEngine> f(fresh);
  for (int i = 0; i < 4; ++i)
    for (const Command& c : action2d(i, 0.05 + 0.2 * i)) ASSERT_TRUE(f.record(c).ok());
  f.advance_to(now);
  EXPECT_EQ(live.state_hash(), fresh.state_hash());
}

// --- sessions ----------------------------------------------------------------------------------

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(Session, SaveLoadRoundTripReplaysToTheSameState) {
  const test::ScratchDir dir("history");
  sph2d::ShapeEngine live(canvas(0.04f)), opened(canvas(0.04f));
  History<sph2d::ShapeEngine> h(live);
  record_actions(h, 6, 0.2, 0.05, action2d);
  const Session s = h.session("scenes/heart.json");
  const std::string path = dir.path().string() + "/s.jsonl";
  ASSERT_TRUE(io::save_session(path, s).ok());
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# scene: scenes/heart.json");

  auto loaded = io::load_session(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded.value(), s);
  History<sph2d::ShapeEngine> o(opened);
  EXPECT_EQ(o.replay(loaded.value()), 0u);
  EXPECT_EQ(opened.state_hash(), live.state_hash());
  EXPECT_EQ(o.action_starts(), h.action_starts());
  // The undo history survives: undo in both gives the same state.
  ASSERT_TRUE(h.undo().ok());
  ASSERT_TRUE(o.undo().ok());
  EXPECT_EQ(opened.state_hash(), live.state_hash());
}

TEST(Session, OpenReplacesTheWorkWithTheSessionExactly) {
  sph2d::ShapeEngine a(canvas(0.04f)), b(canvas(0.04f)), fresh(canvas(0.04f));
  History<sph2d::ShapeEngine> source(a);
  record_actions(source, 4, 0.2, 0.05, action2d);
  const Session s = source.session("scenes/heart.json");
  // Other work first: two actions and an undo (a redo stack), 1.5 s on.
  History<sph2d::ShapeEngine> h(b);
  record_actions(h, 2, 0.1, 0.07, action2d);
  ASSERT_TRUE(h.undo().ok());
  h.advance_to(1.5);
  EXPECT_EQ(h.open(s), 0u);
  History<sph2d::ShapeEngine> f(fresh);
  EXPECT_EQ(f.replay(s), 0u);
  EXPECT_EQ(b.state_hash(), fresh.state_hash());
  EXPECT_EQ(h.session("scenes/heart.json"), f.session("scenes/heart.json"));
  EXPECT_FALSE(h.can_redo()) << "the old redo stack is gone";
  // Its undo history is the session's: undo in both gives the same state.
  ASSERT_TRUE(h.undo().ok());
  ASSERT_TRUE(f.undo().ok());
  EXPECT_EQ(b.state_hash(), fresh.state_hash());
}

TEST(Session, ErrorsNameTheFileAndLine) {
  const test::ScratchDir dir("history");
  const std::string p = dir.path().string() + "/bad.jsonl";
  write(p, "{\"t\": 0, \"cmd\": \"reset\"}\n");
  auto r = io::load_session(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(p + ":1:1: scene:", 0), 0u) << r.error().message;
  write(p, "# scene: a.json\n# time: soon\n");
  r = io::load_session(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(p + ":2:1: time:", 0), 0u) << r.error().message;
  write(p, "# scene: a.json\n# time: 1\n# action\n{\"t\": 0, \"cmd\": \"reset\"}\n{\"t\": 0, \"cmd\": \"nope\"}\n");
  r = io::load_session(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(p + ":5:", 0), 0u) << r.error().message;
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  r = io::load_session(dir.path().string() + "/missing.jsonl");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("missing.jsonl: cannot open"), std::string::npos);
}

// --- autosave ----------------------------------------------------------------------------------

TEST(Autosave, EveryMinuteWhenChangedAndCrashRecovery) {
  const test::ScratchDir dir("history");
  const std::string state = dir.path().string() + "/state";
  ASSERT_EQ(setenv("XDG_STATE_HOME", state.c_str(), 1), 0);
  EXPECT_EQ(io::xdg_state_dir(), state + "/flowsculpt");

  Session s{"scenes/heart.json", {set_param(0.5, "attraction", 30)}, {0}, 1.0};
  auto make = [&] { return s; };
  {
    io::Autosaver a;
    auto none = a.crashed_session();
    ASSERT_TRUE(none.ok());
    EXPECT_FALSE(none.value().has_value()) << "first run: nothing to restore";
    ASSERT_TRUE(a.start(1000.0).ok());
    EXPECT_TRUE(std::filesystem::exists(a.marker_path()));
    EXPECT_FALSE(a.maybe_save(1030.0, 1, make).value()) << "not a minute yet";
    EXPECT_TRUE(a.maybe_save(1060.0, 1, make).value());
    EXPECT_FALSE(a.maybe_save(1200.0, 1, make).value()) << "nothing changed";
    s.commands.push_back(set_param(0.7, "attraction", 40));
    s.action_starts.push_back(1);
    EXPECT_FALSE(a.maybe_save(1100.0, 2, make).value()) << "changed, but saved 40 s ago";
    EXPECT_TRUE(a.maybe_save(1121.0, 2, make).value());
    // no finish(): the studio crashed
  }
  {
    io::Autosaver b;
    auto crashed = b.crashed_session();
    ASSERT_TRUE(crashed.ok()) << crashed.error().message;
    ASSERT_TRUE(crashed.value().has_value());
    EXPECT_EQ(*crashed.value(), s);
    ASSERT_TRUE(b.start(0.0).ok());
    b.finish();
    EXPECT_FALSE(std::filesystem::exists(b.marker_path()));
    EXPECT_TRUE(std::filesystem::exists(b.autosave_path())) << "the autosave is kept";
  }
  {
    io::Autosaver c;
    auto clean = c.crashed_session();
    ASSERT_TRUE(clean.ok());
    EXPECT_FALSE(clean.value().has_value()) << "the last run exited cleanly";
    ASSERT_TRUE(c.start(0.0).ok());
    // A corrupt autosave after a crash: a one-line error naming it; the file is kept.
    write(c.autosave_path(), "# scene: a.json\n# time: 1\n{\"t\": 0, \"cmd\": \"reset\"\n");
  }
  io::Autosaver d;
  auto corrupt = d.crashed_session();
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().message.rfind(d.autosave_path() + ":3:", 0), 0u)
      << corrupt.error().message;
  EXPECT_TRUE(std::filesystem::exists(d.autosave_path()));
  d.finish();

  ASSERT_EQ(setenv("XDG_STATE_HOME", "relative/dir", 1), 0);
  const char* home = std::getenv("HOME");
  if (home) {
    EXPECT_EQ(io::xdg_state_dir(), std::string(home) + "/.local/state/flowsculpt");
  }
  unsetenv("XDG_STATE_HOME");
}

}  // namespace
