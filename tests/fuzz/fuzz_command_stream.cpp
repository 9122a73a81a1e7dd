// libFuzzer entry point for the command stream reader (io/command_stream). Build and run:
// tests/fuzz/README.md. Any input must give either commands or one error line naming the
// file; commands must also survive a write and a second read, bit for bit.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "io/command_stream.hpp"
#include "session/commands.hpp"

namespace {

bool same_bits(const flowsculpt::core::Command& a, const flowsculpt::core::Command& b) {
  const auto f = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  if (std::bit_cast<std::uint64_t>(a.t) != std::bit_cast<std::uint64_t>(b.t) || a.kind != b.kind ||
      a.target != b.target || a.on != b.on || f(a.value) != f(b.value) ||
      f(a.point.x) != f(b.point.x) || f(a.point.y) != f(b.point.y) || a.name != b.name ||
      a.points.size() != b.points.size() || f(a.position.x) != f(b.position.x) ||
      f(a.position.y) != f(b.position.y) || f(a.position.z) != f(b.position.z) ||
      f(a.direction.x) != f(b.direction.x) || f(a.direction.y) != f(b.direction.y) ||
      f(a.direction.z) != f(b.direction.z) || f(a.joystick.x) != f(b.joystick.x) ||
      f(a.joystick.y) != f(b.joystick.y) || f(a.pressure) != f(b.pressure)) {
    return false;
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (f(a.points[i].x) != f(b.points[i].x) || f(a.points[i].y) != f(b.points[i].y)) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = flowsculpt::fuzz;
  using namespace flowsculpt::io;
  auto r = parse_command_stream(fuzz::as_text(data, size), "fuzz.jsonl");
  if (fuzz::failed_in_one_line(r, "fuzz.jsonl:")) {
    return 0;
  }
  std::string again;
  for (const auto& c : r.value()) {
    // The reader must accept only what the writer's check accepts.
    fuzz::require(flowsculpt::session::validate_command(c).ok());
    again += to_json_line(c);
    again += '\n';
  }
  auto back = parse_command_stream(again, "again.jsonl");
  fuzz::require(back.ok() && back.value().size() == r.value().size());
  for (std::size_t i = 0; i < back.value().size(); ++i) {
    fuzz::require(same_bits(back.value()[i], r.value()[i]));
  }
  return 0;
}
