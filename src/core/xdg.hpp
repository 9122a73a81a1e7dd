#pragma once
/// XDG base directories (the freedesktop.org Base Directory Specification), for flowsculpt's
/// own state and data: autosave, user presets.
#include <string>

namespace flowsculpt::core {

/// `$<var>/flowsculpt` when var is set to an absolute path (the spec: relative ones are
/// invalid and ignored), else `$HOME/<home_default>/flowsculpt`; empty when neither is set.
/// E.g. xdg_app_dir("XDG_STATE_HOME", ".local/state").
std::string xdg_app_dir(const char* var, const char* home_default);

}  // namespace flowsculpt::core
