// `flowsculpt soak`: a long run of both engines under random but seeded Commands, as a person
// sketching for an hour would give them, checked every few seconds for what must never happen
// (issue [W2 3/8]): a NaN or infinity, a particle outside its container, a count over its cap,
// memory that grows after warm-up. Commands go through session::History (undo and redo
// included), the way the studio applies them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include "commands.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "io/command_stream.hpp"
#include "io/data_dir.hpp"
#include "io/scene_json.hpp"
#include "session/history.hpp"
#include "sketch3d/preset.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::cli {

namespace {

using Clock = std::chrono::steady_clock;
using core::Command;
using core::CommandKind;
using core::CommandTarget;

/// Resident set size [bytes] from /proc/self/statm (0 where it cannot be read).
std::size_t resident_bytes() {
  std::ifstream in("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  if (!(in >> pages >> resident)) return 0;
  return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

Command make(CommandKind kind, double t) {
  Command c;
  c.kind = kind;
  c.t = t;
  return c;
}

/// Random Commands for the 2D liquid: strokes (open and closed), lassos and selections,
/// attraction, flow, scaling, viscosity, touch, emit, blow, reset, and every parameter set to
/// the ends of its range.
class Liquid2D {
 public:
  Liquid2D(sph2d::ShapeEngine& e, core::SplitMix64& rng) : box_(e.solver().scene().container), rng_(rng) {}

  void next(std::vector<Command>& out, double t) {
    const float u = rng_.uniform();
    if (u < 0.15f) stroke(out, t, rng_.uniform() < 0.5f ? CommandTarget::kControl : CommandTarget::kLasso);
    else if (u < 0.22f) toggle(out, t, CommandKind::kAttract);
    else if (u < 0.28f) {
      Command c = make(CommandKind::kSelect, t);
      c.target = rng_.uniform() < 0.5f ? CommandTarget::kControl : CommandTarget::kFluid;
      out.push_back(c);
    } else if (u < 0.34f) toggle(out, t, CommandKind::kScale);
    else if (u < 0.40f) {
      Command c = make(CommandKind::kFlow, t);
      c.value = rng_.uniform() < 0.3f ? 0.0f : rng_.uniform(0.0f, 2.0f);
      out.push_back(c);
    } else if (u < 0.46f) {
      // ν_max at the range's end (1 m²/s) now and then, and let go of soon, as a person would.
      // Where the explicit limit dt ≤ h²/8ν would bind, the solver integrates the viscosity
      // implicitly (sph2d/viscosity.cpp), so 1 m²/s takes about the substeps of water (the
      // flow's CFL steps) at some 10-25 conjugate-gradient iterations each, not thousands of
      // substeps per frame.
      Command c = make(CommandKind::kViscosityBegin, t);
      c.value = rng_.uniform() < 0.1f ? 1.0f : rng_.uniform(1e-4f, 0.05f);
      out.push_back(c);
      Command s = make(CommandKind::kViscosity, t);
      s.value = rng_.uniform();
      out.push_back(s);
      if (c.value > 0.05f) {
        Command back = s;
        back.t = t + 0.2;
        back.value = 0.01f;
        pending_.push_back(back);
      }
    } else if (u < 0.54f) touch(out, t);
    else if (u < 0.60f) emit(out, t);
    else if (u < 0.66f) {
      Command c = make(CommandKind::kBlow, t);
      c.value = rng_.uniform() < 0.4f ? 0.0f : rng_.uniform();
      c.position = {point().x, point().y, 0.0f};
      c.direction = {rng_.uniform(-1, 1), rng_.uniform(-1, 1), 0.0f};
      out.push_back(c);
    } else if (u < 0.68f) out.push_back(make(CommandKind::kReset, t));
    else set_param(out, t);
  }

  /// While the liquid is below its cap: a wide nozzle at the top pouring down, re-opened if a
  /// random "emit" closed it, so the liquid (and with it every undo snapshot) reaches the size
  /// it keeps for the rest of the run early in the warm-up.
  void fill(std::vector<Command>& out, double t, const sph2d::ShapeEngine& e) {
    if (e.emitter().on || e.solver().count() >= e.max_particles()) return;
    Command c = make(CommandKind::kEmit, t);
    c.on = true;
    c.point = {0.5f * (box_.lo.x + box_.hi.x), box_.hi.y - 0.1f * (box_.hi.y - box_.lo.y)};
    c.direction = {0.0f, -1.0f, 0.0f};
    c.value = 2.0f;
    c.width = 0.1f;  // the generator's widest nozzle
    out.push_back(c);
  }

  /// Commands scheduled for later (reverts), due by t.
  void due(std::vector<Command>& out, double t) {
    for (auto it = pending_.begin(); it != pending_.end();)
      if (it->t <= t) {
        Command c = *it;
        c.t = t;
        out.push_back(c);
        it = pending_.erase(it);
      } else {
        ++it;
      }
  }

 private:
  core::Vec2 point() {
    return {rng_.uniform(box_.lo.x, box_.hi.x), rng_.uniform(box_.lo.y, box_.hi.y)};
  }
  void toggle(std::vector<Command>& out, double t, CommandKind kind) {
    Command c = make(kind, t);
    c.on = rng_.uniform() < 0.6f;
    out.push_back(c);
  }
  void stroke(std::vector<Command>& out, double t, CommandTarget target) {
    // A circle-ish loop (closed: a shape to fill, maybe inside another: a hole) or an open arc.
    const core::Vec2 c = point();
    const float r = rng_.uniform(0.02f, 0.4f) * (box_.hi.x - box_.lo.x);
    const bool closed = rng_.uniform() < 0.6f;
    const int n = 8 + int(rng_.below(40));
    for (int k = 0; k <= n; ++k) {
      const float a = (closed ? 6.2831853f : 3.0f) * float(k) / float(n);
      Command s = make(k == 0 ? CommandKind::kStrokeBegin : CommandKind::kStrokeExtend, t);
      s.target = k == 0 ? target : CommandTarget::kNone;
      s.point = {c.x + r * std::cos(a), c.y + r * (0.6f + 0.4f * rng_.uniform()) * std::sin(a)};
      out.push_back(s);
    }
    out.push_back(make(CommandKind::kStrokeEnd, t));
  }
  void touch(std::vector<Command>& out, double t) {
    Command c = make(CommandKind::kTouch, t);
    c.on = rng_.uniform() < 0.7f;
    if (c.on) {
      const core::Vec2 p = point();
      const float r = rng_.uniform(0.01f, 0.1f);
      for (int k = 0; k < 8; ++k)
        c.points.push_back({p.x + r * std::cos(0.785398f * k), p.y + r * std::sin(0.785398f * k)});
    }
    out.push_back(c);
  }
  void emit(std::vector<Command>& out, double t) {
    Command c = make(CommandKind::kEmit, t);
    c.on = rng_.uniform() < 0.5f;
    if (c.on) {
      c.point = point();
      c.direction = {rng_.uniform(-1, 1), rng_.uniform(-1, 1), 0.0f};
      if (std::abs(c.direction.x) + std::abs(c.direction.y) < 0.1f) c.direction = {0, -1, 0};
      c.value = rng_.uniform(0.1f, 2.0f);
      c.width = rng_.uniform(0.01f, 0.1f);
    }
    out.push_back(c);
  }
  void set_param(std::vector<Command>& out, double t) {
    // Each parameter at the ends of its range (sph2d::shape_params) or between.
    const auto ranges = sph2d::shape_params();
    const sph2d::ShapeParam& r = ranges[rng_.below(std::uint32_t(ranges.size()))];
    Command c = make(CommandKind::kSetParam, t);
    c.name = std::string(r.name);
    const float pick = rng_.uniform();
    c.value = pick < 0.3f ? r.lo : pick < 0.6f ? r.hi : rng_.uniform(r.lo, r.hi);
    out.push_back(c);
    // A violent setting is reverted a moment later in most cases, as a person would.
    if (c.name == "viscosity" || (rng_.uniform() < 0.8f && (c.name == "gravity_x" ||
                                                           c.name == "gravity_y" || c.name == "attraction"))) {
      Command back = c;
      back.t = t + (c.name == "viscosity" ? 0.2 : 0.5);
      back.value = c.name == "attraction" ? 20.0f : c.name == "gravity_y" ? -9.81f
                   : c.name == "viscosity" ? 1e-4f : 0.0f;
      pending_.push_back(back);
    }
  }

  core::Box2 box_;
  core::SplitMix64& rng_;
  std::vector<Command> pending_;
};

/// Random Commands for the 3D sketch: brush strokes with modulation, hand, blow, eraser,
/// freeze, pause, presets and every preset scalar at the ends of its range.
class Sketch3D {
 public:
  explicit Sketch3D(core::SplitMix64& rng) : rng_(rng) {}

  void next(std::vector<Command>& out, double t, double dt) {
    const float u = rng_.uniform();
    if (u < 0.35f) brush(out, t, dt);
    else if (u < 0.45f) tool(out, t, CommandKind::kHand);
    else if (u < 0.55f) tool(out, t, CommandKind::kErase);
    else if (u < 0.63f) {
      Command c = make(CommandKind::kBlow, t);
      c.value = rng_.uniform() < 0.4f ? 0.0f : rng_.uniform();
      c.position = position();
      c.direction = {rng_.uniform(-1, 1), rng_.uniform(-1, 1), -1.0f};
      out.push_back(c);
    } else if (u < 0.68f) {
      Command c = make(rng_.uniform() < 0.5f ? CommandKind::kFreeze : CommandKind::kPause, t);
      c.on = rng_.uniform() < 0.4f;
      out.push_back(c);
    } else if (u < 0.76f) {
      static constexpr const char* kPresets[] = {"ink", "smoke", "water", "honey", "marbling", "nope"};
      Command c = make(CommandKind::kPreset, t);
      c.name = kPresets[rng_.below(6)];
      out.push_back(c);
    } else {
      const auto params = sketch3d::float_params();
      const sketch3d::FloatParam& p = params[rng_.below(std::uint32_t(params.size()))];
      Command c = make(CommandKind::kSetParam, t);
      c.name = std::string(p.name);
      const float pick = rng_.uniform();
      // The ends of the range (an open end just inside it) or between; a toggle on or off.
      const float lo = p.lo_open ? p.lo + 1e-3f * (p.hi - p.lo) : p.lo;
      c.value = pick < 0.3f ? lo : pick < 0.6f || p.kind == core::ParamKind::kToggle ? p.hi : rng_.uniform(lo, p.hi);
      out.push_back(c);
    }
  }

 private:
  core::Vec3 position() {
    return {rng_.uniform(-2.0f, 2.0f), rng_.uniform(0.2f, 3.0f), rng_.uniform(-2.0f, 2.0f)};
  }
  void brush(std::vector<Command>& out, double t, double dt) {
    const core::Vec3 a = position(), b = position();
    const int n = 4 + int(rng_.below(20));
    for (int k = 0; k <= n; ++k) {
      const float s = float(k) / float(n);
      Command c = make(k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend, t + dt * s);
      c.position = a + (b - a) * s;
      c.direction = {rng_.uniform(-1, 1), rng_.uniform(-1, 1), -1.0f};
      c.joystick = {rng_.uniform(-1, 1), rng_.uniform(-1, 1)};
      c.pressure = rng_.uniform();
      out.push_back(c);
    }
    out.push_back(make(CommandKind::kBrushEnd, t + dt));
  }
  void tool(std::vector<Command>& out, double t, CommandKind kind) {
    Command c = make(kind, t);
    c.on = rng_.uniform() < 0.7f;
    if (c.on) c.position = position();
    out.push_back(c);
  }
  core::SplitMix64& rng_;
};

bool finite_sketch(const sketch3d::Sketch& s, const core::Box3& volume, std::size_t& outside) {
  const core::ParticleView3D v = s.view();
  bool finite = true;
  outside = 0;
  for (std::uint32_t i = 0; i < v.count; ++i) {
    if (v.flags && !(v.flags[i] & v.active_mask)) continue;
    const float x = v.x[i], y = v.y[i], z = v.z[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) finite = false;
    else if (x < volume.lo.x || y < volume.lo.y || z < volume.lo.z || x > volume.hi.x ||
             y > volume.hi.y || z > volume.hi.z)
      ++outside;
  }
  return finite;
}

/// What a soak counted.
struct Tally {
  std::size_t commands = 0, undos = 0, redos = 0, refused = 0;
  std::uint64_t nan = 0, escapes = 0, over_cap = 0;
};

/// The first failure's streams, replayable with `flowsculpt render`.
void keep_streams(const session::History<sph2d::ShapeEngine>& liquid,
                  const session::History<sketch3d::Sketch>& sketch) {
  const auto s2 = io::save_command_stream("soak-2d.jsonl", liquid.commands());
  const auto s3 = io::save_command_stream("soak-3d.jsonl", sketch.commands());
  std::printf("  streams: soak-2d.jsonl %s, soak-3d.jsonl %s\n",
              s2.ok() ? "written" : s2.error().message.c_str(),
              s3.ok() ? "written" : s3.error().message.c_str());
}

/// Undoes one more action than the redo ring keeps, then redoes them all: the ring has held
/// its most (the warm-up waits for this once).
template <class Model>
void fill_redo_ring(session::History<Model>& h, Tally& n) {
  const std::size_t ring = session::HistoryOptions{}.max_redo_snapshots;
  for (std::size_t u = 0; u <= ring; ++u) n.undos += h.undo().ok();
  for (std::size_t u = 0; u <= ring; ++u) n.redos += h.redo().ok();
}

/// When the soak's memory is judged from. Each History keeps up to 73 copies of its engine
/// (HistoryOptions: the snapshot ring, the base, the redo ring), so memory follows the content.
/// The warm-up lasts 5 minutes (at most half the run) and until both engines are at their caps
/// (the liquid is poured to its cap and not reset during the warm-up; the sketch within 5% of
/// its capacity), then a whole ring of actions more in each History (every snapshot it holds
/// was taken at full content), then one burst of undos and redos has filled both redo rings:
/// the most either History holds from then on.
class WarmUp {
 public:
  explicit WarmUp(std::size_t capacity_3d) : capacity_3d_(capacity_3d) {}

  /// Whether the content is at its most; the first time it is, the redo burst.
  bool full(session::History<sph2d::ShapeEngine>& liquid, session::History<sketch3d::Sketch>& sketch,
            Tally& n) {
    const std::size_t ring = session::HistoryOptions{}.max_snapshots;
    if (!liquid_from_ && liquid.engine().solver().count() >= liquid.engine().max_particles())
      liquid_from_ = liquid.action_count();
    if (!sketch_from_ && sketch.engine().engine().active_count() * 20 >= capacity_3d_ * 19)
      sketch_from_ = sketch.action_count();
    const bool rings = liquid_from_ && sketch_from_ && liquid.action_count() >= *liquid_from_ + ring &&
                       sketch.action_count() >= *sketch_from_ + ring;
    if (rings && !redo_filled_) {
      redo_filled_ = true;
      fill_redo_ring(liquid, n);
      fill_redo_ring(sketch, n);
    }
    return rings;
  }

 private:
  std::size_t capacity_3d_;
  std::optional<std::size_t> liquid_from_, sketch_from_;  // action counts when each was full
  bool redo_filled_ = false;
};

/// Prints the summary and the verdict: passed with no NaN, escape or count over its cap and,
/// where memory is judged (growth ≥ 0), RSS within 5% of its value at the warm-up's end.
bool report(const Tally& n, double warm_up, std::size_t rss_warm, std::size_t rss_peak,
            double growth) {
  std::printf("\n%zu commands (%zu refused with a reason), %zu undos, %zu redos; non-finite checks %llu, "
              "escapes %llu, over cap %llu; RSS after warm-up (%.0f s) %.1f MB, peak %.1f MB "
              "(%+.1f%%)\n",
              n.commands, n.refused, n.undos, n.redos, static_cast<unsigned long long>(n.nan),
              static_cast<unsigned long long>(n.escapes), static_cast<unsigned long long>(n.over_cap),
              warm_up, double(rss_warm) / 1048576.0, double(rss_peak) / 1048576.0,
              rss_warm ? 100.0 * (double(rss_peak) / double(rss_warm) - 1.0) : 0.0);
  const bool judged = growth >= 0.0;
  if (!judged) std::printf("(memory not judged: runs under 10 minutes are still warming up)\n");
  const bool ok = n.nan == 0 && n.escapes == 0 && n.over_cap == 0 && (!judged || growth <= 0.05);
  std::printf("%s\n", ok ? "soak: passed" : "soak: FAILED");
  return ok;
}

}  // namespace

int run_soak(const SoakArgs& args) {
  auto fail = [](const std::string& m) {
    std::fprintf(stderr, "flowsculpt soak: %s\n", m.c_str());
    return 1;
  };
  core::set_thread_count(args.threads);
  // The 2D liquid: the heart scene at a few thousand particles (the operators, not the
  // resolution, are what a soak exercises).
  auto scenes = io::shipped("scenes");
  if (!scenes) return fail(scenes.error().message);
  auto scene = io::load_scene(scenes.value() + "/heart.json");
  if (!scene) return fail(scene.error().message);
  sph2d::SceneDesc desc = scene.value().scene;
  desc.spacing *= std::sqrt(20000.0f / float(args.particles_2d));
  sph2d::ShapeEngine liquid(desc);
  session::History<sph2d::ShapeEngine> liquid_history(liquid);

  sketch3d::EngineParams engine;
  engine.capacity = args.capacity_3d;
  auto created = sketch3d::Sketch::create(engine, {}, args.seed);
  if (!created) return fail(created.error().message);
  sketch3d::Sketch sketch = std::move(created).value();
  sketch.set_preset_loader(preset_loader(scenes.value() + "/sketch-swirl.json"));
  session::History<sketch3d::Sketch> sketch_history(sketch);

  core::SplitMix64 rng(args.seed);
  Liquid2D liquid_cmds(liquid, rng);
  Sketch3D sketch_cmds(rng);
  std::FILE* log = args.log.empty() ? nullptr : std::fopen(args.log.c_str(), "w");
  if (!args.log.empty() && !log) return fail(args.log + ": cannot write");
  if (log) std::fprintf(log, "wall_s,sim2d_s,sim3d_s,particles2d,particles3d,rss_mb,commands,undos\n");
  std::printf("flowsculpt soak: %.1f min, seed %llu, 2D %u particles (cap %u), 3D capacity %zu, "
              "checks every %.0f s\n", args.minutes, static_cast<unsigned long long>(args.seed),
              liquid.solver().count(), liquid.max_particles(), args.capacity_3d, args.check_seconds);
  std::printf("%8s %9s %9s %9s %9s %9s %9s %7s\n", "wall [s]", "2D [s]", "3D [s]", "2D part.",
              "3D part.", "RSS [MB]", "commands", "undos");

  const auto start = Clock::now();
  // Memory is judged after the warm-up (WarmUp), on runs of 10 minutes or more (a shorter run
  // is still filling its caches and its History: it reports the growth, unjudged).
  WarmUp warm(args.capacity_3d);
  const double total = args.minutes * 60.0, min_warm_up = std::min(300.0, total / 12.0);
  double warm_up = total / 2.0;
  const bool judge_memory = total >= 600.0;
  const core::Box3 volume = sketch.engine().params().volume;
  double next_check = 0.0;
  std::size_t rss_warm = 0, rss_peak_after = 0;
  Tally n;
  bool failed_once = false;
  std::vector<Command> batch;
  constexpr double kFrame = 1.0 / 30.0;  // one studio frame of simulated time per round
  for (;;) {
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (wall >= next_check || wall >= total) {
      const sph2d::Solver& s = liquid.solver();
      const std::uint32_t bad2d = sph2d::count_escaped_or_invalid(s);
      std::size_t outside3d = 0;
      const bool finite3d = finite_sketch(sketch, volume, outside3d);
      const std::size_t n3d = sketch.engine().active_count();
      n.nan += !finite3d;
      n.escapes += bad2d + outside3d;
      n.over_cap += (s.count() > liquid.max_particles()) + (n3d > args.capacity_3d);
      const std::size_t rss = resident_bytes();
      const bool full = rss_warm == 0 && warm.full(liquid_history, sketch_history, n);
      if (wall >= min_warm_up && rss_warm == 0 && full) warm_up = wall;
      if (wall >= warm_up && rss_warm == 0) rss_warm = rss;
      if (rss_warm) rss_peak_after = std::max(rss_peak_after, rss);
      std::printf("%8.0f %9.1f %9.1f %9u %9zu %9.1f %9zu %7zu\n", wall, liquid.time(),
                  sketch.time(), s.count(), n3d, double(rss) / 1048576.0, n.commands, n.undos);
      if (bad2d || outside3d || !finite3d) {
        // Keep what led here: both live streams, replayable with `flowsculpt render`.
        std::printf("  FAILED: 2D escaped or non-finite %u, 3D outside the volume %zu, 3D %s\n",
                    bad2d, outside3d, finite3d ? "finite" : "NOT FINITE");
        if (!failed_once) failed_once = true, keep_streams(liquid_history, sketch_history);
      }
      std::fflush(stdout);
      if (log)
        std::fprintf(log, "%.1f,%.3f,%.3f,%u,%zu,%.2f,%zu,%zu\n", wall, liquid.time(), sketch.time(),
                     s.count(), n3d, double(rss) / 1048576.0, n.commands, n.undos), std::fflush(log);
      next_check += args.check_seconds;
      if (wall >= total) break;
    }
    // One round: a few Commands for each engine, sometimes an undo or redo, then one frame.
    const double t2 = liquid_history.time(), t3 = sketch_history.time();
    batch.clear();
    liquid_cmds.due(batch, t2);
    if (rss_warm == 0) liquid_cmds.fill(batch, t2, liquid);
    if (rng.uniform() < 0.3f) liquid_cmds.next(batch, t2);
    if (rss_warm == 0)  // warming up: the liquid stays at its cap once there
      std::erase_if(batch, [](const Command& c) { return c.kind == CommandKind::kReset; });
    for (const Command& c : batch) n.refused += !liquid_history.record(c).ok(), ++n.commands;
    batch.clear();
    if (rng.uniform() < 0.4f) sketch_cmds.next(batch, t3, kFrame);
    for (const Command& c : batch) n.refused += !sketch_history.record(c).ok(), ++n.commands;
    const float u = rng.uniform();
    if (u < 0.01f) n.undos += liquid_history.undo().ok();
    else if (u < 0.02f) n.undos += sketch_history.undo().ok();
    else if (u < 0.025f) n.redos += liquid_history.redo().ok();  // nothing to redo: an error, fine
    else if (u < 0.03f) n.redos += sketch_history.redo().ok();
    liquid_history.advance_to(liquid_history.time() + kFrame);
    sketch_history.advance_to(sketch_history.time() + kFrame);
  }
  if (log) std::fclose(log);
  const double growth = rss_warm ? double(rss_peak_after) / double(rss_warm) - 1.0 : 0.0;
  return report(n, warm_up, rss_warm, rss_peak_after, judge_memory ? growth : -1.0) ? 0 : 1;
}

}  // namespace flowsculpt::cli
