#include "session/param_set.hpp"

#include "core/param_table.hpp"
#include "sketch3d/preset.hpp"
#include "sph2d/params.hpp"

namespace flowsculpt::session {

core::Result<std::vector<ParamSet>> parse_param_sets(std::span<const std::string> texts) {
  std::vector<ParamSet> out;
  for (const std::string& text : texts) {
    auto a = core::parse_assignment(text);
    if (!a) return core::Error{"--set " + text + ": " + a.error().message};
    ParamSet set;
    set.command = core::Command{.kind = core::CommandKind::kSetParam, .value = a.value().value,
                                .name = a.value().name};
    const core::ParamInfo* row = core::find(sph2d::shape_params(), a.value().name);
    if (!row) {
      row = core::find(sketch3d::float_params(), a.value().name);
      set.engine = Engine::kSketch;
    }
    if (!row)
      return core::Error{"--set " + text + ": " +
                         core::unknown_param(a.value().name,
                                             "a 2D parameter " + core::name_list(sph2d::shape_params()) +
                                                 "; or a 3D sketch parameter " +
                                                 core::name_list(sketch3d::float_params()))
                             .message};
    if (auto st = core::check(*row, a.value().value); !st)
      return core::Error{"--set " + text + ": " + st.error().message};
    out.push_back(std::move(set));
  }
  return out;
}

core::Result<std::vector<core::Command>> param_commands(std::span<const ParamSet> sets,
                                                        Engine engine) {
  std::vector<core::Command> out;
  for (const ParamSet& s : sets) {
    if (s.engine != engine)
      return core::Error{"--set " + s.command.name + ": " +
                         (s.engine == Engine::kSketch
                              ? "a 3D sketch parameter; this is a 2D scene"
                              : "a 2D liquid parameter; this is a 3D sketch scene")};
    out.push_back(s.command);
  }
  return out;
}

}  // namespace flowsculpt::session
