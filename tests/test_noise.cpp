// Curl noise of seed 001 §3 (eq. 1): the analytic derivatives against finite differences, the
// value range, a divergence-free velocity field, and batch kernels that match the scalar path
// bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/hash.hpp"
#include "sketch3d/noise.hpp"
#include "support/text.hpp"

namespace {

using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;

struct Points {
  std::vector<float> x, y, z, w;
};

Points random_points(std::size_t n, float extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    p.x.push_back(u(rng));
    p.y.push_back(u(rng));
    p.z.push_back(u(rng));
    p.w.push_back(u(rng));
  }
  return p;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<SimdWidth> available_widths() {
  std::vector<SimdWidth> widths{SimdWidth::x8};
  if (simd_width_available(SimdWidth::x16)) widths.push_back(SimdWidth::x16);
  return widths;
}

TEST(Simplex4, GradientMatchesCentralDifferences) {
  const Points p = random_points(4000, 4.0f, 1);
  // Gradient scale: RMS of |∇N| over the same points.
  double sum2 = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    float g[4];
    simplex4(p.x[i], p.y[i], p.z[i], p.w[i], g);
    for (float ga : g) sum2 += double(ga) * ga;
  }
  const double scale = std::sqrt(sum2 / double(p.x.size()));
  ASSERT_GT(scale, 0.5);

  double worst = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    float g[4], unused[4];
    simplex4(p.x[i], p.y[i], p.z[i], p.w[i], g);
    for (int a = 0; a < 4; ++a) {
      float lo[4] = {p.x[i], p.y[i], p.z[i], p.w[i]}, hi[4] = {p.x[i], p.y[i], p.z[i], p.w[i]};
      lo[a] -= 3e-3f;
      hi[a] += 3e-3f;
      const double step = double(hi[a]) - double(lo[a]);  // the step floats actually took
      const double fd = (double(simplex4(hi[0], hi[1], hi[2], hi[3], unused)) -
                         double(simplex4(lo[0], lo[1], lo[2], lo[3], unused))) /
                        step;
      worst = std::max(worst, std::abs(fd - double(g[a])));
    }
  }
  EXPECT_LE(worst, 1e-3 * scale) << "gradient scale " << scale;
}

TEST(Simplex4, StaysInUnitRangeWithZeroMean) {
  const Points p = random_points(1 << 20, 2000.0f, 2);
  double sum = 0.0, sum2 = 0.0;
  float lo = 0.0f, hi = 0.0f;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    float g[4];
    const float n = simplex4(p.x[i], p.y[i], p.z[i], p.w[i], g);
    lo = std::min(lo, n), hi = std::max(hi, n);
    sum += n, sum2 += double(n) * n;
  }
  const double count = double(p.x.size());
  EXPECT_GE(lo, -1.0f);
  EXPECT_LE(hi, 1.0f);
  EXPECT_LT(hi - lo, 2.0f);
  EXPECT_GT(hi - lo, 1.5f) << "the normalization should use most of the range";
  EXPECT_NEAR(sum / count, 0.0, 2e-3);  // standard error ≈ 0.25/√count ≈ 2.5e-4
  EXPECT_GT(std::sqrt(sum2 / count), 0.15);
}

TEST(Simplex4, BatchMatchesScalarBitForBit) {
  const Points p = random_points(1037, 40.0f, 3);  // not a multiple of 8 or 16: partial tail
  const std::size_t n = p.x.size();
  for (const SimdWidth width : available_widths()) {
    std::vector<float> v(n), gx(n), gy(n), gz(n), gw(n);
    simplex4_batch(p.x.data(), p.y.data(), p.z.data(), p.w.data(), n, v.data(), gx.data(),
                   gy.data(), gz.data(), gw.data(), width);
    int mismatches = 0;
    for (std::size_t i = 0; i < n; ++i) {
      float g[4];
      const float s = simplex4(p.x[i], p.y[i], p.z[i], p.w[i], g);
      mismatches += !same_bits(s, v[i]) || !same_bits(g[0], gx[i]) || !same_bits(g[1], gy[i]) ||
                    !same_bits(g[2], gz[i]) || !same_bits(g[3], gw[i]);
    }
    EXPECT_EQ(mismatches, 0) << "width " << int(width);
  }
}

/// Central-difference Jacobian J[a][b] = ∂v_a/∂x_b of the curl field at p.
void jacobian(const CurlParams& params, Vec3 p, float t, float h, double (&J)[3][3]) {
  for (int b = 0; b < 3; ++b) {
    Vec3 lo = p, hi = p;
    (&lo.x)[b] -= h;
    (&hi.x)[b] += h;
    const double step = double((&hi.x)[b]) - double((&lo.x)[b]);
    const Vec3 vl = curl(params, lo, t), vh = curl(params, hi, t);
    for (int a = 0; a < 3; ++a) J[a][b] = (double((&vh.x)[a]) - double((&vl.x)[a])) / step;
  }
}

TEST(CurlNoise, VelocityIsDivergenceFree) {
  const CurlParams params;  // 3 octaves, l = 2, p = 0.5, L = 0.5 m
  const Points p = random_points(3000, 3.0f, 4);
  const float h = 1e-3f * params.scale;
  double div_sum = 0.0, grad_sum = 0.0, trace_of_gradient_field = 0.0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    double J[3][3];
    jacobian(params, {p.x[i], p.y[i], p.z[i]}, p.w[i], h, J);
    double frob = 0.0;
    for (auto& row : J)
      for (double e : row) frob += e * e;
    div_sum += std::abs(J[0][0] + J[1][1] + J[2][2]);
    grad_sum += std::sqrt(frob);
    // Control: the same measurement on the gradient field ∇N (not solenoidal) is large.
    float lo_g[4], hi_g[4];
    simplex4(p.x[i] - 1e-3f, p.y[i], p.z[i], p.w[i], lo_g);
    simplex4(p.x[i] + 1e-3f, p.y[i], p.z[i], p.w[i], hi_g);
    trace_of_gradient_field += std::abs(double(hi_g[0]) - lo_g[0]) / 2e-3;
  }
  const double count = double(p.x.size());
  const double mean_div = div_sum / count, mean_grad = grad_sum / count;
  EXPECT_GT(mean_grad, 0.0);
  EXPECT_LE(mean_div, 1e-3 * mean_grad)
      << "mean |div v| " << mean_div << ", mean |∇v| " << mean_grad;
  EXPECT_GT(trace_of_gradient_field / count, 0.3) << "the measurement must see divergence";
}

TEST(CurlNoise, RmsSpeedIsTheSpeedParameterAndIsotropic) {
  for (const int octaves : {1, 3, 5}) {
    CurlParams params;
    params.octaves = octaves;
    params.speed = 0.25f;
    const Points p = random_points(200000, 200.0f, 5);
    double s[3] = {}, s2[3] = {}, cross = 0.0;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      const Vec3 v = curl(params, {p.x[i], p.y[i], p.z[i]}, p.w[i]);
      const double c[3] = {v.x, v.y, v.z};
      for (int a = 0; a < 3; ++a) s[a] += c[a], s2[a] += c[a] * c[a];
      cross += c[0] * c[1];
    }
    const double count = double(p.x.size());
    const double ms = (s2[0] + s2[1] + s2[2]) / count;
    EXPECT_NEAR(std::sqrt(ms), params.speed, 0.05 * params.speed) << octaves << " octaves";
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(s2[a] / count, ms / 3.0, 0.05 * ms) << "axis " << a;
      EXPECT_NEAR(s[a] / count, 0.0, 0.01 * params.speed) << "axis " << a;
    }
    EXPECT_NEAR(cross / count, 0.0, 0.02 * ms) << "components must be uncorrelated";
  }
}

TEST(CurlNoise, VorticityScaleStretchesTheField) {
  // Eq. 1 evaluates N at x·l^i/L: doubling L and the position gives the very same velocity.
  CurlParams small, large;
  small.scale = 0.3f;
  large.scale = 0.6f;
  const Points p = random_points(500, 4.0f, 6);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const Vec3 a = curl(small, {p.x[i], p.y[i], p.z[i]}, p.w[i]);
    const Vec3 b = curl(large, {2.0f * p.x[i], 2.0f * p.y[i], 2.0f * p.z[i]}, p.w[i]);
    ASSERT_EQ(a, b) << "point " << i;
  }
}

TEST(CurlNoise, BatchMatchesScalarBitForBit) {
  CurlParams params;
  params.octaves = 4;
  params.persistence = 0.6f;
  const Points p = random_points(2053, 5.0f, 7);
  const std::size_t n = p.x.size();
  for (const SimdWidth width : available_widths()) {
    std::vector<float> vx(n), vy(n), vz(n);
    curl_batch(params, 1.75f, p.x.data(), p.y.data(), p.z.data(), n, vx.data(), vy.data(),
               vz.data(), width);
    int mismatches = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = curl(params, {p.x[i], p.y[i], p.z[i]}, 1.75f);
      mismatches += !same_bits(v.x, vx[i]) || !same_bits(v.y, vy[i]) || !same_bits(v.z, vz[i]);
    }
    EXPECT_EQ(mismatches, 0) << "width " << int(width);
  }
}

TEST(CurlNoise, SameInputsGiveTheRecordedField) {
  // The field is a pure function of its inputs, identical on every ISA and build: recorded
  // sessions replay to the same picture. This digest changes only when the noise is changed
  // on purpose.
  const CurlParams params;
  flowsculpt::core::Hasher hash;
  for (int i = 0; i < 1000; ++i) {  // points from integer arithmetic: no library RNG involved
    const Vec3 p{float(i % 17) * 0.31f - 2.5f, float(i % 23) * 0.27f - 3.0f,
                 float(i % 29) * 0.19f - 2.7f};
    hash.value(curl(params, p, float(i % 7) * 0.5f));
  }
  EXPECT_EQ(hash.digest(), 15590953301094512867ull);
}

TEST(CurlNoise, ValidateNamesTheField) {
  using flowsculpt::test::fails_naming;
  EXPECT_TRUE(validate(CurlParams{}).ok());
  EXPECT_TRUE(fails_naming(validate(CurlParams{.octaves = 0}), "octaves"));
  EXPECT_TRUE(fails_naming(validate(CurlParams{.scale = 0.0f}), "scale"));
  EXPECT_TRUE(fails_naming(validate(CurlParams{.persistence = std::nanf("")}), "persistence"));
}

}  // namespace
