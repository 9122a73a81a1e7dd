#include "core/xdg.hpp"

#include <cstdlib>

namespace flowsculpt::core {

std::string xdg_app_dir(const char* var, const char* home_default) {
  const char* base = std::getenv(var);
  if (base && base[0] == '/') return std::string(base) + "/flowsculpt";
  const char* home = std::getenv("HOME");
  if (home && home[0] != '\0') return std::string(home) + "/" + home_default + "/flowsculpt";
  return {};
}

}  // namespace flowsculpt::core
