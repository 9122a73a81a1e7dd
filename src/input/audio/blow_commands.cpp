#include "input/audio/blow_commands.hpp"

#include <cmath>

namespace flowsculpt::input::audio {

std::vector<core::Command> blow_commands(std::span<const BlowFrame> frames,
                                         const BlowCommandOptions& o) {
  std::vector<core::Command> out;
  float sent = 0.0f;
  double last_t = -1e300;
  for (const BlowFrame& f : frames) {
    // A strength that has decayed below min_change is sent as the stop (0).
    const float v = f.strength < o.min_change ? 0.0f : f.strength;
    const bool stop = v == 0.0f && sent != 0.0f;
    const bool change =
        v != 0.0f && std::abs(v - sent) >= o.min_change && f.t - last_t >= o.min_interval_s - 1e-9;
    if (!stop && !change) continue;
    core::Command c;
    c.t = f.t + o.t_offset;
    c.kind = core::CommandKind::kBlow;
    c.value = v;
    c.position = o.apex;
    c.direction = o.axis;
    out.push_back(c);
    sent = v;
    last_t = f.t;
  }
  // A clip that ends mid-blow stops the blow at its last block (a render goes on silently).
  if (sent != 0.0f && !frames.empty()) {
    core::Command c = out.back();
    c.t = frames.back().t + o.t_offset;
    c.value = 0.0f;
    out.push_back(c);
  }
  return out;
}

}  // namespace flowsculpt::input::audio
