#include "sketch3d/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/hash.hpp"
#include "core/simd.hpp"

namespace flowsculpt::sketch3d {
namespace {

namespace simd = core::simd;

using core::Vec3;
using simd::any;
using simd::f8;

// Grid sums are fixed point, 2⁻²⁰ m/s per unit, summed in int64: exact and independent of the
// order of summation, hence of the thread count. Speeds are clamped to ±1000 m/s for the grid
// only, so one particle's value fits an int32 and 2³² particles in one cell cannot overflow.
constexpr double kFixedScale = 1048576.0;
constexpr float kFixedScaleF = 1048576.0f;
constexpr float kMaxGridSpeed = 1000.0f;
constexpr std::size_t kMaxCells = std::size_t(1) << 21;
constexpr float kCosHalfAngle = 0.86602540f;  // cos 30°
constexpr std::size_t kChunk = 256;           // particles per work item of the update
constexpr std::uint8_t kStopped = kFrozen | kSettled;

template <class F>
FS_INLINE simd::int_of<F> to_fixed(F v) {
  F c = v < -kMaxGridSpeed ? F{} - kMaxGridSpeed : v;
  c = c > kMaxGridSpeed ? F{} + kMaxGridSpeed : c;
  return simd::trunc_int(c * kFixedScaleF);
}

/// Mean velocity component from a fixed-point sum over `count` particles.
float mean_of(std::int64_t sum, std::int64_t count) {
  return count > 0 ? float(double(sum) / kFixedScale / double(count)) : 0.0f;
}

/// θ = acos(c) for c in [cos 30°, 1], as 2·asin(√((1 − c)/2)) with the asin series to s⁷
/// (error < 2e-7 rad for θ <= 30°). Plain arithmetic, so both update paths and every
/// platform get the same bits (libm's acosf may differ between machines).
template <class F>
FS_INLINE F cone_angle(F cos_theta) {
  F h = (1.0f - cos_theta) * 0.5f;
  h = h > 0.0f ? h : F{};
  const F s = simd::sqrt(h), s2 = s * s;
  return 2.0f * (s * (1.0f + s2 * (1.0f / 6.0f + s2 * (3.0f / 40.0f + s2 * (15.0f / 336.0f)))));
}

struct GridDims {
  int nx, ny, nz;  // interior cells per axis
  std::size_t cells() const { return std::size_t(nx + 2) * std::size_t(ny + 2) * (nz + 2); }
};

GridDims grid_dims(const EngineParams& p) {
  const auto cells_along = [&](float lo, float hi) {
    return std::max(1, int(std::ceil((hi - lo) / p.cell_size)));
  };
  return {cells_along(p.volume.lo.x, p.volume.hi.x), cells_along(p.volume.lo.y, p.volume.hi.y),
          cells_along(p.volume.lo.z, p.volume.hi.z)};
}

/// Cell along one axis, 1..n (0 and n + 1 are the ghost layers). Clamping before the
/// conversion keeps it defined for any coordinate; outside the volume it is a border cell.
template <class F>
FS_INLINE auto axis_cell(F v, float lo, float inv_cell, int n) {
  F c = (v - lo) * inv_cell;
  c = c > 0.0f ? c : F{};
  c = c < float(n - 1) ? c : F{} + float(n - 1);
  return simd::trunc_int(c) + 1;
}

/// Linear index (ghost layers included) of the grid cell holding (x, y, z).
template <class F>
FS_INLINE auto cell_index(Vec3 lo, float inv_cell, const GridDims& d, F x, F y, F z) {
  return (axis_cell(z, lo.z, inv_cell, d.nz) * (d.ny + 2) + axis_cell(y, lo.y, inv_cell, d.ny)) *
             (d.nx + 2) +
         axis_cell(x, lo.x, inv_cell, d.nx);
}

/// A hand sphere ready for [seed001 eq.2]: u = Δp/Δt.
struct Hand {
  float cx, cy, cz, ux, uy, uz, radius, strength;
};
/// A blow cone ready for [seed001 eq.3]: unit axis.
struct Cone {
  float ax, ay, az, dx, dy, dz, range, strength;
};

/// Everything one step's update reads besides the particles.
struct StepContext {
  float dt, w_prev, w_grid, w_ext, w_noise;
  bool settling;
  float diffusion_time, wake_speed2;
  core::Box3 volume;
  float inv_cell;
  GridDims dims;
  CurlParams noise;
  float noise_time;
  SimdWidth width;
  std::size_t hand_count, cone_count;
  Hand hands[kMaxInfluences];
  Cone cones[kMaxInfluences];

  template <class F>
  FS_INLINE auto cell(F x, F y, F z) const {
    return cell_index(volume.lo, inv_cell, dims, x, y, z);
  }
};

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// ---------------------------------------------------------------------------------------------
// Reference update: one function, plain loops, one thread, scalar noise. The fast path below
// must give the same bits.

void reference_update(const StepContext& c, Particles& p, std::vector<std::int64_t>& sums) {
  const std::size_t n = p.size();
  // [seed001 §3.1] grid: sum the velocities of the moving particles per cell.
  sums.assign(c.dims.cells() * 4, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if ((p.flags[i] & (kActive | kStopped)) != kActive) continue;
    std::int64_t* s = &sums[std::size_t(c.cell(p.x[i], p.y[i], p.z[i])) * 4];
    s[0] += to_fixed(p.vx[i]);
    s[1] += to_fixed(p.vy[i]);
    s[2] += to_fixed(p.vz[i]);
    s[3] += 1;
  }
  const int sy = c.dims.nx + 2, sz = sy * (c.dims.ny + 2);
  const float t_end = c.diffusion_time;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t f = p.flags[i];
    if (!(f & kActive)) continue;
    const float x = p.x[i], y = p.y[i], z = p.z[i];
    // Mean velocity of the moving particles in the cell and its 26 neighbours, from the sums
    // made before any particle moved.
    const int cell = c.cell(x, y, z);
    std::int64_t box[4] = {0, 0, 0, 0};
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          for (int k = 0; k < 4; ++k)
            box[k] += sums[std::size_t(cell + dz * sz + dy * sy + dx) * 4 + k];
    const float gx = mean_of(box[0], box[3]), gy = mean_of(box[1], box[3]),
                gz = mean_of(box[2], box[3]);
    // External velocity: hand spheres ([seed001 eq.2]), then blow cones ([seed001 eq.3]).
    float ex = 0.0f, ey = 0.0f, ez = 0.0f;
    for (std::size_t h = 0; h < c.hand_count; ++h) {
      const Hand& s = c.hands[h];
      const float dx = s.cx - x, dy = s.cy - y, dz = s.cz - z;
      const float dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (dist < s.radius) {
        const float w = (1.0f - dist / s.radius) * s.strength;
        ex += s.ux * w;
        ey += s.uy * w;
        ez += s.uz * w;
      }
    }
    for (std::size_t k = 0; k < c.cone_count; ++k) {
      const Cone& s = c.cones[k];
      const float dx = x - s.ax, dy = y - s.ay, dz = z - s.az;
      const float dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (dist < s.range && dist > 0.0f) {
        const float cos_theta = (dx * s.dx + dy * s.dy + dz * s.dz) / dist;
        if (cos_theta > kCosHalfAngle) {
          const float theta = cone_angle(cos_theta);
          const float w = ((1.0f - dist / s.range) * (1.0f - theta / kConeHalfAngle)) * s.strength;
          ex += (dx / dist) * w;
          ey += (dy / dist) * w;
          ez += (dz / dist) * w;
        }
      }
    }
    // Waking ([seed001 §4.3], [seed001 §4.6]): a touch wakes and restarts the age; moving neighbours wake frozen
    // (not settled) particles.
    if (ex != 0.0f || ey != 0.0f || ez != 0.0f) {
      f &= std::uint8_t(~kStopped);
      p.age[i] = 0.0f;
    } else if ((f & kStopped) == kFrozen && gx * gx + gy * gy + gz * gz > c.wake_speed2) {
      f &= std::uint8_t(~kFrozen);
    }
    if (f & kStopped) {
      p.flags[i] = f;
      continue;
    }
    const Vec3 noise = curl(c.noise, {x, y, z}, c.noise_time);
    // Settling ([seed001 §4.3]): the noise fades as (1 − age/T)², whose zero slope at T lets the
    // smoothed velocity arrive at ~0 when the particle settles.
    float fade = 1.0f;
    if (c.settling) {
      fade = 1.0f - p.age[i] / t_end;
      fade = fade > 0.0f ? fade * fade : 0.0f;
    }
    const float damp = 1.0f - p.kd[i];
    // v_sum ([seed001 §3.2]) and [seed001 eq.4].
    float vx = damp * (((c.w_prev * p.vx[i] + c.w_grid * gx) + c.w_ext * ex) +
                       c.w_noise * (fade * noise.x));
    float vy = damp * (((c.w_prev * p.vy[i] + c.w_grid * gy) + c.w_ext * ey) +
                       c.w_noise * (fade * noise.y));
    float vz = damp * (((c.w_prev * p.vz[i] + c.w_grid * gz) + c.w_ext * ez) +
                       c.w_noise * (fade * noise.z));
    const Vec3 next{x + vx * c.dt, y + vy * c.dt, z + vz * c.dt};
    const float age = p.age[i] + c.dt;
    if (c.settling && age >= t_end) {
      f |= kSettled;
      vx = vy = vz = 0.0f;
    }
    if (!c.volume.contains(next)) f &= std::uint8_t(~kActive);
    p.x[i] = next.x, p.y[i] = next.y, p.z[i] = next.z;
    p.vx[i] = vx, p.vy[i] = vy, p.vz[i] = vz;
    p.age[i] = age;
    p.flags[i] = f;
  }
}

// ---------------------------------------------------------------------------------------------
// Fast update: 8-lane kernels over chunks of kChunk particles (AVX2 or pairs of SSE registers:
// GCC 12 compiles these mask-heavy kernels worse for AVX-512, measured), the noise through
// curl_batch at its best width.

using I = simd::i8;
constexpr std::size_t kWidth = std::size_t(simd::kWidth<f8>);

/// The chunk's grid means, external velocities and noise, kept between the two passes.
struct ChunkScratch {
  float gx[kChunk], gy[kChunk], gz[kChunk];
  float ex[kChunk], ey[kChunk], ez[kChunk];
  float nx[kChunk], ny[kChunk], nz[kChunk];
};

__attribute__((target_clones("avx2", "default"))) void update_chunk(const StepContext& c,
                                                                    Particles& p, const float* mean,
                                                                    std::size_t begin,
                                                                    std::size_t end) {
  using F = f8;
  ChunkScratch s;
  const I active = I{} + int(kActive), frozen = I{} + int(kFrozen), stopped = I{} + int(kStopped);
  bool any_awake = false;
  // Pass 1: grid mean, external velocity, waking.
  for (std::size_t i = begin; i < end; i += kWidth) {
    const std::size_t count = std::min(kWidth, end - i), o = i - begin;
    I flags = simd::load_bytes<F>(&p.flags[i], count);
    if (!any(flags & active)) continue;  // pass 2 skips the block too
    const F x = simd::load_first<F>(&p.x[i], count), y = simd::load_first<F>(&p.y[i], count),
            z = simd::load_first<F>(&p.z[i], count);
    const I cell = c.cell(x, y, z);
    F gx, gy, gz;
    for (std::size_t k = 0; k < kWidth; ++k) {
      const float* m = mean + std::size_t(cell[k]) * 4;
      gx[k] = m[0], gy[k] = m[1], gz[k] = m[2];
    }
    F ex{}, ey{}, ez{};
    for (std::size_t h = 0; h < c.hand_count; ++h) {
      const Hand& sph = c.hands[h];
      const F dx = sph.cx - x, dy = sph.cy - y, dz = sph.cz - z;
      const F dist = simd::sqrt(dx * dx + dy * dy + dz * dz);
      const I in = dist < sph.radius;
      if (!any(in)) continue;
      const F w = (1.0f - dist / sph.radius) * sph.strength;
      ex = in ? ex + sph.ux * w : ex;
      ey = in ? ey + sph.uy * w : ey;
      ez = in ? ez + sph.uz * w : ez;
    }
    for (std::size_t k = 0; k < c.cone_count; ++k) {
      const Cone& cone = c.cones[k];
      const F dx = x - cone.ax, dy = y - cone.ay, dz = z - cone.az;
      const F dist = simd::sqrt(dx * dx + dy * dy + dz * dz);
      const F cos_theta = (dx * cone.dx + dy * cone.dy + dz * cone.dz) / dist;
      const I in = (dist < cone.range) & (dist > 0.0f) & (cos_theta > kCosHalfAngle);
      if (!any(in)) continue;
      const F theta = cone_angle(cos_theta);
      const F w = ((1.0f - dist / cone.range) * (1.0f - theta / kConeHalfAngle)) * cone.strength;
      ex = in ? ex + (dx / dist) * w : ex;
      ey = in ? ey + (dy / dist) * w : ey;
      ez = in ? ez + (dz / dist) * w : ez;
    }
    const I is_active = (flags & active) != 0;
    const I touched = is_active & ((ex != 0.0f) | (ey != 0.0f) | (ez != 0.0f));
    const I grid_wake =
        is_active & ((flags & stopped) == frozen) & ((gx * gx + gy * gy + gz * gz) > c.wake_speed2);
    flags = touched ? flags & ~stopped : flags;
    flags = grid_wake ? flags & ~frozen : flags;
    if (any(touched))
      simd::store_first(&p.age[i], touched ? F{} : simd::load_first<F>(&p.age[i], count), count);
    simd::store_bytes<F>(&p.flags[i], flags, count);
    any_awake = any_awake || any((flags & (active | stopped)) == active);
    simd::store_first(s.gx + o, gx), simd::store_first(s.gy + o, gy), simd::store_first(s.gz + o, gz);
    simd::store_first(s.ex + o, ex), simd::store_first(s.ey + o, ey), simd::store_first(s.ez + o, ez);
  }
  if (!any_awake) return;
  curl_batch(c.noise, c.noise_time, &p.x[begin], &p.y[begin], &p.z[begin], end - begin, s.nx, s.ny,
             s.nz, c.width);
  // Pass 2: v_sum, [seed001 eq.4], Euler step, settling, volume.
  const F t_end = F{} + c.diffusion_time;
  const core::Box3& b = c.volume;
  for (std::size_t i = begin; i < end; i += kWidth) {
    const std::size_t count = std::min(kWidth, end - i), o = i - begin;
    I flags = simd::load_bytes<F>(&p.flags[i], count);
    const I awake = (flags & (active | stopped)) == active;
    if (!any(awake)) continue;
    const F x = simd::load_first<F>(&p.x[i], count), y = simd::load_first<F>(&p.y[i], count),
            z = simd::load_first<F>(&p.z[i], count);
    const F age = simd::load_first<F>(&p.age[i], count);
    const F vx0 = simd::load_first<F>(&p.vx[i], count), vy0 = simd::load_first<F>(&p.vy[i], count),
            vz0 = simd::load_first<F>(&p.vz[i], count);
    F fade = F{} + 1.0f;
    if (c.settling) {
      fade = 1.0f - age / t_end;
      fade = fade > 0.0f ? fade * fade : F{};
    }
    const F damp = 1.0f - simd::load_first<F>(&p.kd[i], count);
    F vx = damp * (((c.w_prev * vx0 + c.w_grid * simd::load_first<F>(s.gx + o)) +
                    c.w_ext * simd::load_first<F>(s.ex + o)) +
                   c.w_noise * (fade * simd::load_first<F>(s.nx + o)));
    F vy = damp * (((c.w_prev * vy0 + c.w_grid * simd::load_first<F>(s.gy + o)) +
                    c.w_ext * simd::load_first<F>(s.ey + o)) +
                   c.w_noise * (fade * simd::load_first<F>(s.ny + o)));
    F vz = damp * (((c.w_prev * vz0 + c.w_grid * simd::load_first<F>(s.gz + o)) +
                    c.w_ext * simd::load_first<F>(s.ez + o)) +
                   c.w_noise * (fade * simd::load_first<F>(s.nz + o)));
    const F nx = x + vx * c.dt, ny = y + vy * c.dt, nz = z + vz * c.dt;
    const F next_age = age + c.dt;
    if (c.settling) {
      const I settle = awake & (next_age >= t_end);
      flags = settle ? flags | int(kSettled) : flags;
      vx = settle ? F{} : vx, vy = settle ? F{} : vy, vz = settle ? F{} : vz;
    }
    const I inside = (nx >= b.lo.x) & (nx <= b.hi.x) & (ny >= b.lo.y) & (ny <= b.hi.y) &
                     (nz >= b.lo.z) & (nz <= b.hi.z);
    flags = (awake & ~inside) ? flags & ~active : flags;
    simd::store_first(&p.x[i], awake ? nx : x, count);
    simd::store_first(&p.y[i], awake ? ny : y, count);
    simd::store_first(&p.z[i], awake ? nz : z, count);
    simd::store_first(&p.vx[i], awake ? vx : vx0, count);
    simd::store_first(&p.vy[i], awake ? vy : vy0, count);
    simd::store_first(&p.vz[i], awake ? vz : vz0, count);
    simd::store_first(&p.age[i], awake ? next_age : age, count);
    simd::store_bytes<F>(&p.flags[i], flags, count);
  }
}

/// Adds the fixed-point velocities of the moving particles in [begin, end) to their cells'
/// sums; widens [lo, hi) to the cells touched. Particles are sorted by cell, so runs of one
/// cell are summed in registers and written once.
__attribute__((target_clones("avx2", "default"))) void scatter(const StepContext& c,
                                                               const Particles& p,
                                                               std::size_t begin, std::size_t end,
                                                               std::int64_t* sums, std::size_t& lo,
                                                               std::size_t& hi) {
  using F = f8;
  const I moving = I{} + int(kActive), mask = I{} + int(kActive | kStopped);
  std::size_t run = 0;
  std::int64_t acc[4] = {0, 0, 0, 0};
  const auto flush = [&] {
    std::int64_t* s = sums + run * 4;
    for (int k = 0; k < 4; ++k) s[k] += acc[k], acc[k] = 0;
  };
  for (std::size_t i = begin; i < end; i += kWidth) {
    const std::size_t count = std::min(kWidth, end - i);
    const I flags = simd::load_bytes<F>(&p.flags[i], count);
    const I take = (flags & mask) == moving;
    if (!any(take)) continue;
    const I cell = c.cell(simd::load_first<F>(&p.x[i], count), simd::load_first<F>(&p.y[i], count),
                          simd::load_first<F>(&p.z[i], count));
    const I qx = to_fixed(simd::load_first<F>(&p.vx[i], count)),
            qy = to_fixed(simd::load_first<F>(&p.vy[i], count)),
            qz = to_fixed(simd::load_first<F>(&p.vz[i], count));
    for (std::size_t k = 0; k < kWidth; ++k) {
      if (!take[k]) continue;
      const std::size_t at = std::size_t(cell[k]);
      if (at != run) {
        flush();
        run = at;
        lo = std::min(lo, at), hi = std::max(hi, at + 1);
      }
      acc[0] += qx[k], acc[1] += qy[k], acc[2] += qz[k], acc[3] += 1;
    }
  }
  flush();
}

/// [seed001 §3.1] grid for the fast path: per-thread fixed-point sums of the moving particles'
/// velocities, then the 27-cell box sum as three separable passes (x, y, z) and the mean.
/// Only the cell range the particles touched (plus the filter's reach) is processed; every
/// buffer is zero outside it between steps.
void build_grid(const StepContext& c, const Particles& p, detail::GridScratch& g) {
  const std::size_t cells = c.dims.cells(), n = p.size();
  const std::size_t sy = std::size_t(c.dims.nx + 2), sz = sy * std::size_t(c.dims.ny + 2);
  const int threads = omp_get_max_threads();
  if (g.sums.size() != std::size_t(threads) * cells * 4)
    g.sums.assign(std::size_t(threads) * cells * 4, 0);
  g.ranges.assign(std::size_t(threads) * 2, 0);
  for (int t = 0; t < threads; ++t) g.ranges[std::size_t(t) * 2] = cells;

  const std::size_t chunks = (n + kChunk - 1) / kChunk;
#pragma omp parallel
  {
    const std::size_t t = std::size_t(omp_get_thread_num());
    std::int64_t* sums = g.sums.data() + t * cells * 4;
    std::size_t lo = cells, hi = 0;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < chunks; ++k)
      scatter(c, p, k * kChunk, std::min(n, (k + 1) * kChunk), sums, lo, hi);
    g.ranges[t * 2] = lo, g.ranges[t * 2 + 1] = hi;
  }
  std::size_t lo = cells, hi = 0;
  for (int t = 0; t < threads; ++t)
    lo = std::min(lo, g.ranges[std::size_t(t) * 2]),
    hi = std::max(hi, g.ranges[std::size_t(t) * 2 + 1]);

  float* mean = g.mean.data();
  const auto ip = [](std::size_t v) { return std::ptrdiff_t(v); };
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t cell = ip(g.mean_lo); cell < ip(g.mean_hi); ++cell)
    for (int k = 0; k < 4; ++k) mean[std::size_t(cell) * 4 + std::size_t(k)] = 0.0f;
  g.mean_lo = g.mean_hi = 0;
  if (lo >= hi) return;  // nothing moves

  // Output ranges of the z, y and x passes: each reaches one layer further than the next.
  // The ghost z layers hold no particles, so every sum there is zero and no pass needs to
  // write them; inside, the x pass covers what the y pass reads, and the y pass what the z
  // pass reads (sums stay zero outside the range they were written in).
  const std::size_t reach = sz + sy + 1;
  const std::size_t z_lo = std::max(sz, lo > reach ? lo - reach : 0);
  const std::size_t z_hi = std::min(cells - sz, hi + reach);
  const std::size_t y_lo = std::max(sz, z_lo - sz), y_hi = std::min(cells - sz, z_hi + sz);
  const std::size_t x_lo = y_lo - sy, x_hi = y_hi + sy;

  // x pass over every thread's sums (integer adds: any order gives the same result).
  std::int64_t* box = g.box.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t cell = ip(x_lo); cell < ip(x_hi); ++cell) {
    std::int64_t acc[4] = {0, 0, 0, 0};
    for (int t = 0; t < threads; ++t) {
      const std::int64_t* s = g.sums.data() + (std::size_t(t) * cells + std::size_t(cell)) * 4;
      for (int k = 0; k < 4; ++k) acc[k] += s[k - 4] + s[k] + s[k + 4];
    }
    for (int k = 0; k < 4; ++k) box[std::size_t(cell) * 4 + k] = acc[k];
  }
  // The scatter's cells are free again; thread 0's block holds the y pass.
#pragma omp parallel for schedule(static)
  for (int t = 0; t < threads; ++t)
    std::fill(g.sums.data() + (std::size_t(t) * cells + lo) * 4,
              g.sums.data() + (std::size_t(t) * cells + hi) * 4, 0);
  std::int64_t* ysum = g.sums.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t cell = ip(y_lo); cell < ip(y_hi); ++cell)
    for (int k = 0; k < 4; ++k) {
      const std::size_t at = std::size_t(cell) * 4 + std::size_t(k);
      ysum[at] = box[at - sy * 4] + box[at] + box[at + sy * 4];
    }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t cell = ip(z_lo); cell < ip(z_hi); ++cell) {
    std::int64_t acc[4];
    for (int k = 0; k < 4; ++k) {
      const std::size_t at = std::size_t(cell) * 4 + std::size_t(k);
      acc[k] = ysum[at - sz * 4] + ysum[at] + ysum[at + sz * 4];
    }
    for (int k = 0; k < 3; ++k) mean[std::size_t(cell) * 4 + k] = mean_of(acc[k], acc[3]);
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t cell = ip(y_lo); cell < ip(y_hi); ++cell)
    for (int k = 0; k < 4; ++k) ysum[std::size_t(cell) * 4 + std::size_t(k)] = 0;
  g.mean_lo = z_lo, g.mean_hi = z_hi;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

core::Status validate(const EngineParams& p) {
  if (core::Status s = validate(p.noise); !s.ok()) return s;
  const auto bad = [](const std::string& what) { return core::Error{"sketch3d engine: " + what}; };
  const core::Box3& v = p.volume;
  if (!finite(v.lo) || !finite(v.hi) || !(v.lo.x < v.hi.x && v.lo.y < v.hi.y && v.lo.z < v.hi.z))
    return bad("volume must be a finite box with lo < hi on every axis");
  if (!(p.cell_size > 0.0f && std::isfinite(p.cell_size)))
    return bad("cell_size must be a positive length [m]");
  const auto weight_ok = [](float w) { return w >= 0.0f && std::isfinite(w); };
  if (!weight_ok(p.w_prev)) return bad("w_prev must be >= 0");
  if (!weight_ok(p.w_grid)) return bad("w_grid must be >= 0");
  if (!weight_ok(p.w_external)) return bad("w_external must be >= 0");
  if (!weight_ok(p.w_noise)) return bad("w_noise must be >= 0");
  if (!(p.w_prev + p.w_grid < 1.0f))
    return bad("w_prev + w_grid must be < 1, or speeds grow without bound");
  if (p.capacity < 1 || p.capacity > 0xffffffffu) return bad("capacity must be in [1, 2^32)");
  if (!(p.diffusion_time > 0.0f && std::isfinite(p.diffusion_time)))
    return bad("diffusion_time must be > 0 [s]");
  if (!(p.wake_speed > 0.0f && std::isfinite(p.wake_speed)))
    return bad("wake_speed must be > 0 [m/s]");
  if (p.reorder_interval < 1) return bad("reorder_interval must be >= 1");
  if (!simd_width_available(p.simd)) return bad("simd x16 needs an AVX-512 (x86-64-v4) CPU");
  const double cells = (double((v.hi.x - v.lo.x) / p.cell_size) + 3.0) *
                       (double((v.hi.y - v.lo.y) / p.cell_size) + 3.0) *
                       (double((v.hi.z - v.lo.z) / p.cell_size) + 3.0);
  if (cells > double(kMaxCells))
    return bad("cell_size " + std::to_string(p.cell_size) + " m gives about " +
               std::to_string(std::llround(cells)) + " grid cells over the volume; at most " +
               std::to_string(kMaxCells) + " (use a larger cell)");
  return {};
}

SketchEngine::SketchEngine() {
  FS_ASSERT(set_params(EngineParams{}).ok(), "defaults must be valid");
}

core::Result<SketchEngine> SketchEngine::create(const EngineParams& params) {
  SketchEngine engine;
  if (core::Status s = engine.set_params(params); !s.ok()) return s.error();
  return engine;
}

core::Status SketchEngine::set_params(const EngineParams& params) {
  if (core::Status s = validate(params); !s.ok()) return s;
  params_ = params;
  const GridDims d = grid_dims(params_);
  detail::GridScratch& g = grid_;
  if (d.nx != g.nx || d.ny != g.ny || d.nz != g.nz) {
    g.nx = d.nx, g.ny = d.ny, g.nz = d.nz;
    g.sums.clear();  // sized by the thread count at the next step
    g.box.assign(d.cells() * 4, 0);
    g.mean.assign(d.cells() * 4, 0.0f);
    g.mean_lo = g.mean_hi = 0;
  }
  return {};
}

core::Status SketchEngine::add(const ParticleInit& particle) { return add({&particle, 1}); }

core::Status SketchEngine::add(std::span<const ParticleInit> batch) {
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const ParticleInit& q = batch[k];
    if (!finite(q.position) || !finite(q.velocity) || !(q.damping >= 0.0f && q.damping <= 1.0f))
      return core::Error{"sketch3d engine: particle " + std::to_string(k) +
                         " of the batch has a non-finite position or velocity or a damping "
                         "outside [0, 1]; nothing was added"};
  }
  if (particles_.size() + batch.size() > params_.capacity) particles_.compact();
  if (particles_.size() + batch.size() > params_.capacity)
    return core::Error{"sketch3d engine: cannot add " + std::to_string(batch.size()) +
                       " particles: " + std::to_string(particles_.size()) + " of the capacity of " +
                       std::to_string(params_.capacity) +
                       " are in use (erase particles or raise EngineParams::capacity)"};
  const std::size_t need = particles_.size() + batch.size();
  if (need > particles_.x.capacity())
    particles_.reserve(std::max(need, particles_.x.capacity() + particles_.x.capacity() / 2));
  for (const ParticleInit& q : batch) {
    particles_.push(q);
    if (!params_.volume.contains(q.position)) particles_.flags.back() &= std::uint8_t(~kActive);
  }
  return {};
}

std::size_t SketchEngine::erase(core::Vec3 center, float radius) {
  std::size_t erased = 0;
  const float r2 = radius * radius;
  Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    const float dx = p.x[i] - center.x, dy = p.y[i] - center.y, dz = p.z[i] - center.z;
    if (dx * dx + dy * dy + dz * dz <= r2) {
      p.flags[i] &= std::uint8_t(~kActive);
      ++erased;
    }
  }
  return erased;
}

std::size_t SketchEngine::recolor(core::Vec3 center, float radius, core::Rgba8 color,
                                  float strength) {
  return sketch3d::recolor(particles_, center, radius, color, strength);
}

void SketchEngine::adjust_colors(const HsbAdjust& a) { sketch3d::adjust_colors(particles_, a); }

void SketchEngine::freeze() {
  Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    p.flags[i] |= kFrozen;
    p.vx[i] = p.vy[i] = p.vz[i] = 0.0f;
  }
}

void SketchEngine::unfreeze() {
  for (std::uint8_t& f : particles_.flags) f &= std::uint8_t(~kFrozen);
}

std::size_t SketchEngine::active_count() const {
  return std::size_t(std::count_if(particles_.flags.begin(), particles_.flags.end(),
                                   [](std::uint8_t f) { return (f & kActive) != 0; }));
}

core::Status SketchEngine::step(float dt, const Influences& influences) {
  return run_step(dt, influences, false);
}

core::Status SketchEngine::step_reference(float dt, const Influences& influences) {
  return run_step(dt, influences, true);
}

core::Status SketchEngine::run_step(float dt, const Influences& in, bool reference) {
  if (!(dt > 0.0f && std::isfinite(dt)))
    return core::Error{"sketch3d engine: step dt must be a positive number of seconds"};
  for (const HandSphere& h : in.hands)
    if (!finite(h.position) || !finite(h.previous) || !(h.radius > 0.0f) ||
        !std::isfinite(h.radius) || !(h.strength >= 0.0f) || !std::isfinite(h.strength))
      return core::Error{
          "sketch3d engine: a hand sphere needs finite positions, radius > 0 "
          "and strength >= 0"};
  for (const BlowCone& b : in.blows)
    if (!finite(b.apex) || !finite(b.axis) || !(dot(b.axis, b.axis) > 0.0f) || !(b.range > 0.0f) ||
        !std::isfinite(b.range) || !(b.strength >= 0.0f) || !std::isfinite(b.strength))
      return core::Error{
          "sketch3d engine: a blow cone needs a finite apex, a non-zero axis, "
          "range > 0 and strength >= 0"};
  if (in.hands.size() > kMaxInfluences || in.blows.size() > kMaxInfluences)
    return core::Error{"sketch3d engine: at most " + std::to_string(kMaxInfluences) +
                       " hand spheres and " + std::to_string(kMaxInfluences) + " blow cones"};
  if (paused_) return {};

  if (steps_ % std::uint64_t(params_.reorder_interval) == 0) reorder();
  StepContext c{dt,
                params_.w_prev,
                params_.w_grid,
                params_.w_external,
                params_.w_noise,
                params_.settling,
                params_.diffusion_time,
                params_.wake_speed * params_.wake_speed,
                params_.volume,
                1.0f / params_.cell_size,
                {grid_.nx, grid_.ny, grid_.nz},
                params_.noise,
                float(noise_time_),
                params_.simd,
                in.hands.size(),
                in.blows.size(),
                {},
                {}};
  for (std::size_t k = 0; k < in.hands.size(); ++k) {
    const HandSphere& h = in.hands[k];
    // Δp/Δt of [seed001 eq.2].
    c.hands[k] = {h.position.x,
                  h.position.y,
                  h.position.z,
                  (h.position.x - h.previous.x) / dt,
                  (h.position.y - h.previous.y) / dt,
                  (h.position.z - h.previous.z) / dt,
                  h.radius,
                  h.strength};
  }
  for (std::size_t k = 0; k < in.blows.size(); ++k) {
    const BlowCone& b = in.blows[k];
    const float len = length(b.axis);
    c.cones[k] = {b.apex.x,       b.apex.y,       b.apex.z, b.axis.x / len,
                  b.axis.y / len, b.axis.z / len, b.range,  b.strength};
  }

  if (reference) {
    reference_update(c, particles_, grid_.box);
  } else {
    build_grid(c, particles_, grid_);
    const std::size_t n = particles_.size(), chunks = (n + kChunk - 1) / kChunk;
    const float* mean = grid_.mean.data();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < chunks; ++k)
      update_chunk(c, particles_, mean, k * kChunk, std::min(n, (k + 1) * kChunk));
  }
  noise_time_ += double(dt) * double(params_.noise.speed) / double(params_.noise.scale);
  ++steps_;
  return {};
}

}  // namespace flowsculpt::sketch3d

namespace flowsculpt::sketch3d {

void SketchEngine::reorder() {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const GridDims d{grid_.nx, grid_.ny, grid_.nz};
  const float inv_cell = 1.0f / params_.cell_size;
  const Vec3 lo = params_.volume.lo;
  // Stable counting sort by cell, inactive particles left out: one histogram per block of
  // particles, an exclusive prefix over (cell, block), then each block scatters its particles
  // in index order. The result is the unique stable order, whatever the number of blocks.
  const std::size_t cells = d.cells();
  const int blocks = omp_get_max_threads();
  const std::size_t per = (n + std::size_t(blocks) - 1) / std::size_t(blocks);
  cell_start_.assign(std::size_t(blocks) * cells, 0);
  const auto cell_of = [&](std::size_t i) {
    return std::size_t(cell_index(lo, inv_cell, d, p.x[i], p.y[i], p.z[i]));
  };
#pragma omp parallel for schedule(static)
  for (int b = 0; b < blocks; ++b) {
    std::uint32_t* h = cell_start_.data() + std::size_t(b) * cells;
    for (std::size_t i = std::size_t(b) * per, e = std::min(n, i + per); i < e; ++i)
      if (p.flags[i] & kActive) ++h[cell_of(i)];
  }
  std::uint32_t m = 0;
  for (std::size_t cell = 0; cell < cells; ++cell)
    for (int b = 0; b < blocks; ++b) {
      std::uint32_t& h = cell_start_[std::size_t(b) * cells + cell];
      const std::uint32_t count = h;
      h = m;
      m += count;
    }
  order_.resize(m);
#pragma omp parallel for schedule(static)
  for (int b = 0; b < blocks; ++b) {
    std::uint32_t* h = cell_start_.data() + std::size_t(b) * cells;
    for (std::size_t i = std::size_t(b) * per, e = std::min(n, i + per); i < e; ++i)
      if (p.flags[i] & kActive) order_[h[cell_of(i)]++] = std::uint32_t(i);
  }
  // Gather each field through one scratch array: the old field's storage becomes the scratch.
  const std::uint32_t* order = order_.data();
  for (std::vector<float>* field : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.kd, &p.age}) {
    gather_.resize(m);
    const float* src = field->data();
    float* dst = gather_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < m; ++k) dst[k] = src[order[k]];
    field->swap(gather_);
  }
  // Colours go through the same float scratch as bits, then back.
  gather_.resize(m);
  const std::uint32_t* rgba = p.rgba.data();
  float* bits = gather_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < m; ++k) std::memcpy(&bits[k], &rgba[order[k]], sizeof(float));
  p.rgba.resize(m);
  std::memcpy(p.rgba.data(), gather_.data(), m * sizeof(float));
  gather_flags_.resize(m);
  const std::uint8_t* flags = p.flags.data();
  std::uint8_t* out = gather_flags_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < m; ++k) out[k] = flags[order[k]];
  p.flags.swap(gather_flags_);
}

std::uint64_t SketchEngine::state_hash() const {
  core::Hasher h;
  const Particles& p = particles_;
  h.value(p.size());
  for (const std::vector<float>* f : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.kd, &p.age})
    h.span(std::span<const float>(*f));
  h.span(std::span<const std::uint32_t>(p.rgba));
  h.span(std::span<const std::uint8_t>(p.flags));
  h.value(noise_time_);
  h.value(steps_);
  h.value(paused_);
  return h.digest();
}

double SketchEngine::bytes_per_particle() const {
  const Particles& p = particles_;
  if (p.size() == 0) return 0.0;
  std::size_t bytes = p.rgba.capacity() * sizeof(std::uint32_t) + p.flags.capacity();
  for (const std::vector<float>* f : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.kd, &p.age})
    bytes += f->capacity() * sizeof(float);
  bytes += order_.capacity() * sizeof(std::uint32_t) + gather_.capacity() * sizeof(float) +
           gather_flags_.capacity();
  return double(bytes) / double(p.size());
}

std::size_t SketchEngine::grid_bytes() const {
  const detail::GridScratch& g = grid_;
  return (g.sums.capacity() + g.box.capacity()) * sizeof(std::int64_t) +
         g.mean.capacity() * sizeof(float) + g.ranges.capacity() * sizeof(std::size_t) +
         cell_start_.capacity() * sizeof(std::uint32_t);
}

}  // namespace flowsculpt::sketch3d
