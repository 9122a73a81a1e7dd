#include "io/xdg.hpp"

#include <cstdlib>
#include <fstream>

namespace flowsculpt::io {

namespace fs = std::filesystem;

namespace {
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}
fs::path home() {
  const std::string h = env("HOME");
  return h.empty() ? fs::temp_directory_path() : fs::path(h);
}
}  // namespace

fs::path xdg_user_dir(std::string_view key, std::string_view fallback) {
  const std::string var = "XDG_" + std::string(key) + "_DIR";
  if (std::string v = env(var.c_str()); !v.empty() && fs::path(v).is_absolute()) return v;
  std::string config = env("XDG_CONFIG_HOME");
  const fs::path dirs = (config.empty() || !fs::path(config).is_absolute() ? home() / ".config" : fs::path(config)) /
                        "user-dirs.dirs";
  std::ifstream in(dirs);
  std::string line;
  while (std::getline(in, line)) {
    // XDG_PICTURES_DIR="$HOME/Pictures" (the format xdg-user-dirs writes; '#' starts a comment)
    if (line.rfind(var + "=", 0) != 0) continue;
    std::string value = line.substr(var.size() + 1);
    if (value.size() < 2 || value.front() != '"' || value.back() != '"') continue;
    value = value.substr(1, value.size() - 2);
    while (value.size() > 1 && value.back() == '/') value.pop_back();
    fs::path p = value;
    if (value.rfind("$HOME", 0) == 0) p = value.size() > 6 ? home() / value.substr(6) : home();
    if (p.is_absolute() && p != home()) return p;  // "$HOME/" alone means "disabled": fall back
  }
  return home() / std::string(fallback);
}

std::string xdg_app_dir(const char* var, const char* home_default) {
  if (const std::string base = env(var); !base.empty() && base[0] == '/') return base + "/flowsculpt";
  if (const std::string h = env("HOME"); !h.empty()) return h + "/" + home_default + "/flowsculpt";
  return {};
}

}  // namespace flowsculpt::io
