#include "core/command.hpp"

namespace flowsculpt::core {

std::string_view to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStrokeBegin: return "stroke_begin";
    case CommandKind::kStrokeExtend: return "stroke_extend";
    case CommandKind::kStrokeEnd: return "stroke_end";
    case CommandKind::kAttract: return "attract";
    case CommandKind::kFlow: return "flow";
    case CommandKind::kSelect: return "select";
    case CommandKind::kScale: return "scale";
    case CommandKind::kViscosityBegin: return "viscosity_begin";
    case CommandKind::kViscosity: return "viscosity";
    case CommandKind::kTouch: return "touch";
    case CommandKind::kReset: return "reset";
    case CommandKind::kSetParam: return "set";
    case CommandKind::kBrushBegin: return "brush_begin";
    case CommandKind::kBrushExtend: return "brush_extend";
    case CommandKind::kBrushEnd: return "brush_end";
    case CommandKind::kHand: return "hand";
    case CommandKind::kBlow: return "blow";
    case CommandKind::kErase: return "erase";
    case CommandKind::kFreeze: return "freeze";
    case CommandKind::kPause: return "pause";
    case CommandKind::kPreset: return "preset";
    case CommandKind::kEmit: return "emit";
  }
  return "?";
}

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
