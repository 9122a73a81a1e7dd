#include "support/commands.hpp"

namespace flowsculpt::test {

using core::Command;
using core::CommandKind;

Command command(double t, CommandKind kind) {
  Command c;
  c.t = t;
  c.kind = kind;
  return c;
}

Command stroke(double t, CommandKind kind, core::Vec2 p, core::CommandTarget target) {
  Command c = command(t, kind);
  c.point = p;
  c.target = target;
  return c;
}

Command on_off(double t, CommandKind kind, bool on) {
  Command c = command(t, kind);
  c.on = on;
  return c;
}

Command valued(double t, CommandKind kind, float value) {
  Command c = command(t, kind);
  c.value = value;
  return c;
}

Command set_param(double t, const std::string& name, float value) {
  Command c = valued(t, CommandKind::kSetParam, value);
  c.name = name;
  return c;
}

Command brush(double t, CommandKind kind, core::Vec3 pos) {
  Command c = command(t, kind);
  c.position = pos;
  c.direction = {0, 0, -1};
  return c;
}

}  // namespace flowsculpt::test
