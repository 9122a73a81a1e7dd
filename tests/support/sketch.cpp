#include "support/sketch.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace flowsculpt::test {

sketch3d::EngineParams small_volume() {
  sketch3d::EngineParams e;
  e.volume = {{-1, 0, -1}, {1, 2, 1}};
  return e;
}

sketch3d::Sketch make_sketch(const sketch3d::EngineParams& params, const sketch3d::Preset& preset) {
  auto s = sketch3d::Sketch::create(params, preset);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(s).value();
}

std::vector<sketch3d::ParticleInit> straight_stroke(sketch3d::Brush& brush, double t_end,
                                                    core::Vec3 end) {
  std::vector<sketch3d::ParticleInit> out;
  sketch3d::TipSample a, b;
  b.time = t_end;
  b.position = end;
  (void)brush.begin_stroke(a, out);
  (void)brush.add_sample(b, out);
  (void)brush.end_stroke(out);
  return out;
}

}  // namespace flowsculpt::test
