#include "io/autosave.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <span>

#include "core/atomic_file.hpp"
#include "io/xdg.hpp"
#include "io/command_stream.hpp"

namespace flowsculpt::io {

std::string xdg_state_dir() { return io::xdg_app_dir("XDG_STATE_HOME", ".local/state"); }

Autosaver::Autosaver(std::string dir, double interval_s, const std::string& name)
    : dir_(std::move(dir)),
      autosave_(dir_ + "/" + name + ".jsonl"),
      marker_(dir_ + "/running"),
      interval_(interval_s) {
  struct stat st{};
  crashed_ = !dir_.empty() && ::stat(marker_.c_str(), &st) == 0;
}

core::Status Autosaver::start(double now) {
  if (dir_.empty())
    return core::Error{"autosave: no state folder (neither XDG_STATE_HOME nor HOME is set)"};
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) return core::Error{dir_ + ": cannot create folder: " + ec.message()};
  const std::string text = "flowsculpt is running (removed on a clean exit)\n";
  if (auto st = core::write_file_atomic(marker_, std::span<const char>(text)); !st) return st;
  last_ = now;
  return {};
}

core::Result<bool> Autosaver::maybe_save(double now, std::uint64_t revision,
                                         const std::function<session::Session()>& make) {
  if (now - last_ < interval_ || saved_revision_ == revision) return false;
  if (auto st = save_session(autosave_, make()); !st) return st.error();
  last_ = now;
  saved_revision_ = revision;
  return true;
}

void Autosaver::finish() {
  std::error_code ec;
  std::filesystem::remove(marker_, ec);
}

core::Result<std::optional<session::Session>> Autosaver::crashed_session() const {
  if (!crashed_) return std::optional<session::Session>{};
  std::error_code ec;
  if (!std::filesystem::exists(autosave_, ec)) return std::optional<session::Session>{};
  auto s = load_session(autosave_);
  if (!s) return s.error();
  return std::optional<session::Session>(std::move(s).value());
}

}  // namespace flowsculpt::io
