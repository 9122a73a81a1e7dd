#include "support/play.hpp"

#include <gtest/gtest.h>

#include "session/player.hpp"

namespace flowsculpt::test {

void play(sph2d::ShapeEngine& engine, const std::vector<core::Command>& commands, double t_end,
          const std::string& source) {
  session::Player p(engine, commands, source);
  p.advance_to(t_end);
  EXPECT_TRUE(p.warnings().empty()) << p.warnings().front();
}

}  // namespace flowsculpt::test
