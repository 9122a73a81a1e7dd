#pragma once
/// Where flowsculpt keeps and puts files on a freedesktop.org system: the XDG Base Directory
/// Specification (its own state and data: autosave, user presets) and the user directories of
/// xdg-user-dirs (Pictures, Videos, Documents: exports). The one place that reads the
/// environment for paths; everything below io takes folders as arguments.
#include <filesystem>
#include <string>
#include <string_view>

namespace flowsculpt::io {

/// `$<var>/flowsculpt` when var is set to an absolute path (the spec: relative ones are
/// invalid and ignored), else `$HOME/<home_default>/flowsculpt`; empty when neither is set.
/// E.g. xdg_app_dir("XDG_STATE_HOME", ".local/state").
std::string xdg_app_dir(const char* var, const char* home_default);

/// The XDG user directory `key` ("PICTURES", "VIDEOS", "DOCUMENTS"): $XDG_<key>_DIR if set,
/// else the entry in $XDG_CONFIG_HOME/user-dirs.dirs (~/.config when unset; "$HOME/..." is
/// expanded), else $HOME/`fallback`. Relative or empty results fall back too.
std::filesystem::path xdg_user_dir(std::string_view key, std::string_view fallback);

}  // namespace flowsculpt::io
