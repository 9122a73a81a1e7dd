#pragma once
/// The studio's simulation thread: it owns one engine (through a Model), applies the Commands
/// the UI queues through its session::History (which records them, and undoes and redoes on
/// request), advances at a fixed step paced by the wall clock and publishes a copy of what the renderer needs through a triple buffer. The UI
/// thread only pushes Commands and reads the newest published frame: it never waits on the
/// simulation (the queue's lock is held for a push or a swap, never during a step).
#include "core/noncopyable.hpp"
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/triple_buffer.hpp"
#include "session/history.hpp"

namespace flowsculpt::studio {

/// Fixed simulation step of both modes [s of simulated time per tick], run in real time.
inline constexpr double kTick = 1.0 / 60.0;

/// What the runner tells the UI along with each frame.
struct RunInfo {
  bool ready = false;           ///< the engine exists (it is built on the sim thread)
  double time = 0.0;            ///< simulated time of the frame [s]
  std::uint64_t ticks = 0;      ///< ticks simulated so far
  float ticks_per_s = 0.0f;     ///< measured over the last second of wall time
  bool clock_paused = false;    ///< the clock stands (Shape mode pause)
  std::string last_refusal;     ///< the latest refused Command and why ("" if none)
  bool can_undo = false, can_redo = false;
  std::uint64_t revision = 0;   ///< History::revision() of the frame
};

/// What the UI queues: a Command, an undo or redo request, or a session to replay (restore).
struct Request {
  enum class Kind : std::uint8_t { kCommand, kUndo, kRedo, kReplay, kOpen, kTask, kScript } kind = Kind::kCommand;
  core::Command command{};
  std::shared_ptr<const session::Session> session{};  ///< kReplay
  std::function<void(const void* model)> task{};       ///< kTask: reads the model (e.g. an export copy)
  std::shared_ptr<const std::vector<core::Command>> script{};  ///< kScript
};

/// Model requirements (ShapeModel, SketchModel): `using Frame = ...;`
/// `core::Status apply(const core::Command&)` (History::record), `void tick()` (advance one
/// kTick of simulated time, or the engine's own fixed step), `double time()`,
/// `void publish(Frame&) const`, and the History's `undo()`, `redo()`, `can_undo()`,
/// `can_redo()`, `revision()`, `replay(const session::Session&)`, `open(const
/// session::Session&)` and `session::Session session() const`.
template <class Model>
class SimRunner : core::NonCopyable {
 public:
  using Frame = typename Model::Frame;
  struct Published {
    RunInfo info;
    Frame frame;
  };
  using Factory = std::function<core::Result<std::unique_ptr<Model>>()>;

  /// Starts the thread; the engine is built there by `factory` (a slow settle never blocks
  /// the window). The runner starts inactive: set_active(true) lets it run.
  explicit SimRunner(Factory factory) : thread_([this, f = std::move(factory)] { run(f); }) {}
  ~SimRunner() { stop(); }

  /// UI thread: queues a Command. Its t is the simulated time the UI saw; the sim thread
  /// applies it at its own current time (≥ that) and records it with that time, so the
  /// recorded stream replays exactly.
  void push(core::Command command) { push(Request{.kind = Request::Kind::kCommand, .command = std::move(command)}); }
  /// UI thread: queues undo / redo of the last action (in order with the Commands).
  void push_undo() { push(Request{.kind = Request::Kind::kUndo}); }
  void push_redo() { push(Request{.kind = Request::Kind::kRedo}); }
  /// UI thread: queues a session to replay into the History (restore after a crash).
  void push_replay(session::Session s) {
    push(Request{.kind = Request::Kind::kReplay, .session = std::make_shared<const session::Session>(std::move(s))});
  }
  /// UI thread: queues a session to open in place of the current work (History::open).
  void push_open(session::Session s) {
    push(Request{.kind = Request::Kind::kOpen, .session = std::make_shared<const session::Session>(std::move(s))});
  }
  /// UI thread: plays `commands` (times from 0, non-decreasing) as a script: each is applied
  /// once the model's simulated time reaches its t (relative to the time it was queued),
  /// recorded like the user's own, so it can be undone. Replaces a script still playing.
  void push_script(std::vector<core::Command> commands) {
    auto shared = std::make_shared<const std::vector<core::Command>>(std::move(commands));
    push(Request{.kind = Request::Kind::kScript, .script = std::move(shared)});
  }
  /// UI thread: runs `task` on the sim thread between two ticks, with the model (read only),
  /// in order with the Commands. Keep it short (copy what you need, work elsewhere).
  void push_task(std::function<void(const Model&)> task) {
    push(Request{.kind = Request::Kind::kTask,
                 .task = [t = std::move(task)](const void* m) { t(*static_cast<const Model*>(m)); }});
  }
  void push(Request request) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(request));
    }
    wake_.notify_one();
  }

  /// UI thread: the newest session the sim thread published (at most ~0.5 s old; nullptr
  /// before the first change) and its History revision. The lock is held for a pointer copy.
  std::pair<std::shared_ptr<const session::Session>, std::uint64_t> latest_session() const {
    std::lock_guard lock(mutex_);
    return {session_, session_revision_};
  }

  /// UI thread: an inactive runner (the other mode) keeps its state and sleeps.
  void set_active(bool active) {
    active_.store(active);
    wake_.notify_one();
  }
  /// Shape mode's pause: the clock stands (Commands still apply).
  void set_clock_paused(bool paused) { clock_paused_.store(paused); }
  bool clock_paused() const { return clock_paused_.load(); }

  /// UI thread: takes the newest frame if one came; front() is the latest taken.
  bool acquire() { return buffer_.acquire(); }
  const Published& front() const { return buffer_.front(); }
  /// Set when the engine could not be built (the UI shows it).
  std::string failure() const {
    std::lock_guard lock(mutex_);
    return failure_;
  }

  /// Stops and joins the thread (idempotent). Afterwards model() is safe to read.
  void stop() {
    stop_.store(true);
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }
  /// The model (and its History); read only after stop(). nullptr when it could not be built.
  const Model* model() const { return model_.get(); }

 private:
  void run(const Factory& factory) {
    auto made = factory();
    if (!made) {
      std::lock_guard lock(mutex_);
      failure_ = made.error().message;
      return;
    }
    model_ = std::move(made).value();
    Model* model = model_.get();
    using Clock = std::chrono::steady_clock;
    const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kTick));
    auto next = Clock::now();
    auto rate_t0 = next;
    std::uint64_t ticks = 0, rate_ticks = 0;
    float rate = 0.0f;
    std::string refusal;
    std::vector<Request> batch;
    std::shared_ptr<const std::vector<core::Command>> script;
    std::size_t script_next = 0;
    double script_t0 = 0.0;
    std::uint64_t published_revision = model->revision();
    auto session_t0 = next;
    while (!stop_.load()) {
      {
        std::unique_lock lock(mutex_);
        if (!active_.load() && queue_.empty()) {
          wake_.wait(lock, [&] { return stop_.load() || active_.load() || !queue_.empty(); });
          next = Clock::now();
        }
        batch.swap(queue_);
      }
      for (Request& r : batch) {
        switch (r.kind) {
          case Request::Kind::kCommand: {
            core::Command& c = r.command;
            c.t = model->time();
            if (core::Status st = model->apply(c); !st)
              refusal = std::string(core::to_string(c.kind)) + ": " + st.error().message;
            break;
          }
          case Request::Kind::kUndo:
            if (model->can_undo()) (void)model->undo();
            break;
          case Request::Kind::kRedo:
            if (model->can_redo()) (void)model->redo();
            break;
          case Request::Kind::kReplay:
            if (const std::size_t refused = model->replay(*r.session); refused > 0)
              refusal = "restore: " + std::to_string(refused) + " Commands refused";
            break;
          case Request::Kind::kOpen:
            script.reset();  // a playing script belongs to the work being replaced
            if (const std::size_t refused = model->open(*r.session); refused > 0)
              refusal = "open: " + std::to_string(refused) + " Commands refused";
            break;
          case Request::Kind::kTask:
            r.task(static_cast<const void*>(model));
            break;
          case Request::Kind::kScript:
            script = r.script;
            script_next = 0;
            script_t0 = model->time();
            break;
        }
      }
      batch.clear();
      // The script's Commands that are due by now, at their own times.
      while (script && script_next < script->size() && (*script)[script_next].t + script_t0 <= model->time() + 1e-9) {
        core::Command c = (*script)[script_next++];
        c.t = model->time();
        if (core::Status st = model->apply(c); !st)
          refusal = "script: " + std::string(core::to_string(c.kind)) + ": " + st.error().message;
      }
      if (script && script_next >= script->size()) script.reset();
      const bool paused = clock_paused_.load();
      if (active_.load() && !paused) {
        model->tick();
        ++ticks;
        ++rate_ticks;
      }
      const auto now = Clock::now();
      if (now - rate_t0 >= std::chrono::seconds(1)) {
        rate = float(double(rate_ticks) / std::chrono::duration<double>(now - rate_t0).count());
        rate_t0 = now;
        rate_ticks = 0;
      }
      Published& out = buffer_.back();
      out.info = {true, model->time(), ticks, rate, paused, refusal,
                  model->can_undo(), model->can_redo(), model->revision()};
      // The session for autosave: copied when the stream changed, at most twice a second.
      if (model->revision() != published_revision && now - session_t0 >= std::chrono::milliseconds(500)) {
        auto s = std::make_shared<const session::Session>(model->session());
        published_revision = model->revision();
        session_t0 = now;
        std::lock_guard lock(mutex_);
        session_ = std::move(s);
        session_revision_ = published_revision;
      }
      model->publish(out.frame);
      buffer_.publish();
      // Real-time pacing; when the engine cannot keep up, simulated time runs slower (no
      // catch-up spiral).
      next += tick;
      if (now > next + 4 * tick) next = now;
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, next, [&] { return stop_.load(); });
    }
  }

  core::TripleBuffer<Published> buffer_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Request> queue_;
  std::string failure_;
  std::shared_ptr<const session::Session> session_;
  std::uint64_t session_revision_ = 0;
  std::unique_ptr<Model> model_;
  std::atomic<bool> active_{false}, stop_{false}, clock_paused_{false};
  std::thread thread_;  // last: starts after every other member is built
};

}  // namespace flowsculpt::studio
