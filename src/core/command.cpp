#include "core/command.hpp"

namespace flowsculpt::core {

std::string_view to_string(CommandKind kind) { return name_of(kCommandKindNames, kind); }

std::string_view to_string(CommandTarget target) {
  switch (target) {
    case CommandTarget::kNone: return "none";
    case CommandTarget::kControl: return "control";
    case CommandTarget::kLasso: return "lasso";
    case CommandTarget::kFluid: return "fluid";
  }
  return "?";
}

}  // namespace flowsculpt::core
