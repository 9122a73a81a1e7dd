#pragma once
/// Autosave and crash detection for the studio (docs/command-stream.md, "Sessions, undo and
/// autosave"): session files (io/command_stream.hpp) in the XDG state folder.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "session/history.hpp"

namespace flowsculpt::io {

/// $XDG_STATE_HOME/flowsculpt, or $HOME/.local/state/flowsculpt; empty when neither is set.
std::string xdg_state_dir();

/// Autosave to `dir`/autosave.jsonl (a session file) and crash detection with the marker
/// `dir`/running, which exists while a studio runs and is removed by finish() on a clean exit.
/// The clock is injected (seconds of wall time, any origin): nothing here reads the time.
class Autosaver {
 public:
  /// Looks for the marker a previous run left (read it with crashed_session()). Creates
  /// nothing yet. The autosave is `dir/<name>.jsonl`; Autosavers of one run with different
  /// names share the marker `dir/running` (one per mode of the studio).
  explicit Autosaver(std::string dir = xdg_state_dir(), double interval_s = 60.0,
                     const std::string& name = "autosave");

  /// Creates `dir` (and parents) and the marker; the first autosave is due interval_s after
  /// `now`. Error names the path.
  core::Status start(double now);
  /// Writes the session (made by `make` only then) when interval_s passed since the last
  /// save (or start) and `revision` differs from the saved one. Returns true when it wrote.
  /// A failed write keeps the previous autosave and is retried on the next call.
  core::Result<bool> maybe_save(double now, std::uint64_t revision,
                                const std::function<session::Session()>& make);
  /// Clean exit: removes the marker (the autosave file stays).
  void finish();

  /// When the previous run did not exit cleanly (its marker was there at construction) and
  /// left an autosave: that session, to offer to restore. nullopt otherwise. A corrupt
  /// autosave gives load_session()'s error (file and line); the file is kept.
  core::Result<std::optional<session::Session>> crashed_session() const;

  const std::string& autosave_path() const { return autosave_; }
  const std::string& marker_path() const { return marker_; }

 private:
  std::string dir_, autosave_, marker_;
  double interval_;
  bool crashed_ = false;
  double last_ = 0.0;
  std::optional<std::uint64_t> saved_revision_;
};

}  // namespace flowsculpt::io
