#include "input/audio/features.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include "core/error.hpp"

namespace flowsculpt::input::audio {

namespace {

// FFTW's planner is not thread-safe (fftwf_execute is): plans are made and destroyed under
// this lock. It guards FFTW's own global state, not ours.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

constexpr float kBandLo = 60.0f, kBandHi = 7000.0f;  // level, flatness, ratios [Hz]
constexpr float kHighSplit = 3000.0f, kLowSplit = 200.0f;
constexpr float kSubBandHz = 400.0f, kSubBandTop = 4000.0f;  // local flatness
constexpr float kPitchLo = 70.0f, kPitchHi = 400.0f;         // harmonicity lags
constexpr float kCepstrumTop = 2000.0f;  // harmonics of voice are strongest below [Hz]
constexpr int kChangeBands = kBands;     // log-spaced bands for spectral change
constexpr int kChangeLag = 3;            // blocks back for spectral change
constexpr float kEps = 1e-20f;

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};

}  // namespace

float band_edge_hz(int b, int rate) {
  const float top = std::min(kBandHi, 0.45f * float(rate));
  return kBandLo * std::pow(top / kBandLo, float(b) / kChangeBands);
}

struct FeatureExtractor::Impl {
  int rate = 0;
  FeatureParams params;
  std::size_t block = 0, window = 0, nfft = 0, bins = 0;
  std::vector<float> history;  // last `window` samples, oldest first
  std::vector<float> hann;
  std::unique_ptr<float, FftwFree> time_buf;
  std::unique_ptr<fftwf_complex, FftwFree> spec_buf;
  fftwf_plan forward = nullptr, inverse = nullptr;
  std::vector<float> power, white, noise;  // noise: per bin, from set_noise()
  std::size_t band_lo = 0, band_hi = 0, high_lo = 0, low_hi = 0, sub_top = 0, sub_width = 0;
  std::size_t lag_lo = 0, lag_hi = 0, cep_top = 0;
  std::size_t change_edges[kChangeBands + 1] = {};
  float change_hist[kChangeLag + 1][kChangeBands] = {};  // band levels [dB], ring
  std::size_t change_pos = 0, blocks = 0;
  float last_sample = 0.0f;

  std::size_t bin_of(float hz) const {
    return std::min(bins - 1, std::size_t(std::lround(hz * float(nfft) / float(rate))));
  }
};

FeatureExtractor::FeatureExtractor(int rate, FeatureParams params)
    : impl_(std::make_unique<Impl>()) {
  FS_ASSERT(rate >= 8000, "FeatureExtractor needs a rate of 8 kHz or more");
  FS_ASSERT(params.block_ms >= 2.0f && params.block_ms <= 20.0f, "block_ms must be in [2, 20]");
  FS_ASSERT(params.window_ms >= params.block_ms && params.window_ms <= 100.0f,
            "window_ms must be in [block_ms, 100]");
  Impl& m = *impl_;
  m.rate = rate;
  m.params = params;
  m.block = std::size_t(std::lround(params.block_ms * float(rate) / 1000.0f));
  m.window = std::size_t(std::lround(params.window_ms * float(rate) / 1000.0f));
  m.nfft = 1;
  while (m.nfft < 2 * m.window) m.nfft *= 2;
  m.bins = m.nfft / 2 + 1;
  m.history.assign(m.window, 0.0f);
  // Asymmetric window: a sin² rise over the first 3/4 and a cos² fall over the last 1/4, so
  // the newest samples weigh more than in a Hann window (a quicker onset) while the ends
  // still taper smoothly.
  m.hann.resize(m.window);
  const double rise = 0.75 * double(m.window), fall = double(m.window) - rise;
  for (std::size_t i = 0; i < m.window; ++i) {
    const double x = double(i) + 0.5;
    const double s = x < rise ? std::sin(0.5 * std::numbers::pi * x / rise)
                              : std::cos(0.5 * std::numbers::pi * (x - rise) / fall);
    m.hann[i] = float(s * s);
  }
  m.time_buf.reset(static_cast<float*>(fftwf_malloc(sizeof(float) * m.nfft)));
  m.spec_buf.reset(static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * m.bins)));
  {
    std::lock_guard lock(planner_mutex());
    m.forward =
        fftwf_plan_dft_r2c_1d(int(m.nfft), m.time_buf.get(), m.spec_buf.get(), FFTW_ESTIMATE);
    m.inverse =
        fftwf_plan_dft_c2r_1d(int(m.nfft), m.spec_buf.get(), m.time_buf.get(), FFTW_ESTIMATE);
  }
  FS_ASSERT(m.forward && m.inverse, "FFTW could not make a plan");
  m.power.assign(m.bins, 0.0f);
  m.white.assign(m.bins, 0.0f);
  m.noise.assign(m.bins, 0.0f);
  const float nyq = 0.45f * float(rate);
  m.band_lo = m.bin_of(kBandLo);
  m.band_hi = m.bin_of(std::min(kBandHi, nyq));
  m.high_lo = m.bin_of(std::min(kHighSplit, 0.8f * nyq));
  m.low_hi = m.bin_of(kLowSplit);
  m.sub_top = m.bin_of(std::min(kSubBandTop, nyq));
  m.sub_width = std::max<std::size_t>(4, m.bin_of(kSubBandHz));
  m.cep_top = m.bin_of(std::min(kCepstrumTop, nyq));
  for (int b = 0; b <= kChangeBands; ++b) m.change_edges[b] = m.bin_of(band_edge_hz(b, rate));
  m.lag_lo = std::size_t(std::floor(float(rate) / kPitchHi));
  m.lag_hi = std::size_t(std::ceil(float(rate) / kPitchLo));
}

FeatureExtractor::~FeatureExtractor() {
  if (!impl_) return;
  std::lock_guard lock(planner_mutex());
  if (impl_->forward) fftwf_destroy_plan(impl_->forward);
  if (impl_->inverse) fftwf_destroy_plan(impl_->inverse);
}

FeatureExtractor::FeatureExtractor(FeatureExtractor&&) noexcept = default;
FeatureExtractor& FeatureExtractor::operator=(FeatureExtractor&& other) noexcept {
  if (this != &other) {
    FeatureExtractor dying(std::move(*this));  // destroys our plans under the lock
    impl_ = std::move(other.impl_);
  }
  return *this;
}

int FeatureExtractor::rate() const { return impl_->rate; }

void FeatureExtractor::set_noise(const std::array<float, kBands>& band_noise) {
  Impl& m = *impl_;
  for (int b = 0; b < kChangeBands; ++b) {
    const std::size_t lo = m.change_edges[b], hi = std::max(m.change_edges[b + 1], lo + 1);
    const float per_bin = band_noise[std::size_t(b)] / float(hi - lo);
    for (std::size_t k = lo; k < hi; ++k) m.noise[k] = per_bin;
  }
}
std::size_t FeatureExtractor::block_size() const { return impl_->block; }

void FeatureExtractor::reset() {
  std::fill(impl_->history.begin(), impl_->history.end(), 0.0f);
  impl_->last_sample = 0.0f;
  impl_->blocks = 0;
  impl_->change_pos = 0;
}

BlockFeatures FeatureExtractor::process(std::span<const float> block) {
  Impl& m = *impl_;
  FS_ASSERT(block.size() == m.block, "FeatureExtractor::process needs block_size() samples");
  BlockFeatures out;

  // Zero-crossing rate of the block.
  int crossings = 0;
  float prev = m.last_sample;
  for (float s : block) {
    if ((s >= 0.0f) != (prev >= 0.0f)) ++crossings;
    prev = s;
  }
  m.last_sample = prev;
  out.zcr = float(crossings) * float(m.rate) / float(m.block);

  // Slide the window.
  std::move(m.history.begin() + std::ptrdiff_t(m.block), m.history.end(), m.history.begin());
  std::copy(block.begin(), block.end(), m.history.end() - std::ptrdiff_t(m.block));

  float* t = m.time_buf.get();
  double mean = 0.0;
  for (float s : m.history) mean += s;
  mean /= double(m.window);
  for (std::size_t i = 0; i < m.window; ++i) t[i] = (m.history[i] - float(mean)) * m.hann[i];
  std::fill(t + m.window, t + m.nfft, 0.0f);
  fftwf_execute(m.forward);
  const fftwf_complex* X = m.spec_buf.get();
  // Power per bin, scaled so that Σ over a band is the band's mean square (Parseval, one-sided).
  double wsum2 = 0.0;
  for (float w : m.hann) wsum2 += double(w) * w;
  const float scale = float(2.0 / (wsum2 * double(m.nfft)));
  for (std::size_t k = 0; k < m.bins; ++k)
    m.power[k] = (X[k][0] * X[k][0] + X[k][1] * X[k][1]) * scale;

  // Level, flatness and band ratios over [band_lo, band_hi].
  double total = 0.0, high = 0.0, low = 0.0, logsum = 0.0, moment = 0.0;
  const double hz_per_bin = double(m.rate) / double(m.nfft);
  for (std::size_t k = m.band_lo; k <= m.band_hi; ++k) {
    const double p = m.power[k];
    total += p;
    moment += p * double(k) * hz_per_bin;
    if (k >= m.high_lo) high += p;
    if (k < m.low_hi) low += p;
    logsum += std::log(p + double(kEps));
  }
  const double nband = double(m.band_hi - m.band_lo + 1);
  out.level_db = float(10.0 * std::log10(total + 1e-12));

  // Spectral change: RMS difference of log-spaced band levels against kChangeLag blocks ago,
  // the bands floored 30 dB under the loudest so that empty bands do not count.
  {
    float* now = m.change_hist[m.change_pos];
    float top = -300.0f;
    for (int b = 0; b < kChangeBands; ++b) {
      double e = 0.0;
      for (std::size_t k = m.change_edges[b];
           k < std::max(m.change_edges[b + 1], m.change_edges[b] + 1); ++k)
        e += m.power[k];
      out.band_power[std::size_t(b)] = float(e);
      now[b] = float(10.0 * std::log10(e + 1e-12));
      top = std::max(top, now[b]);
    }
    for (int b = 0; b < kChangeBands; ++b) now[b] = std::max(now[b], top - 30.0f);
    ++m.blocks;
    if (m.blocks > std::size_t(kChangeLag)) {
      // Shape only: each vector's mean level is taken out (a blow that swells is steady).
      const float* then = m.change_hist[(m.change_pos + 1) % (kChangeLag + 1)];
      double mean_now = 0.0, mean_then = 0.0;
      for (int b = 0; b < kChangeBands; ++b) mean_now += now[b], mean_then += then[b];
      mean_now /= kChangeBands, mean_then /= kChangeBands;
      double d2 = 0.0;
      for (int b = 0; b < kChangeBands; ++b) {
        const double d = (double(now[b]) - mean_now) - (double(then[b]) - mean_then);
        d2 += d * d;
      }
      out.spectral_change_db = float(std::sqrt(d2 / kChangeBands));
    }
    m.change_pos = (m.change_pos + 1) % (kChangeLag + 1);
  }
  if (total <= 1e-12) return out;  // digital silence: nothing else is defined
  out.flatness = float(std::exp(logsum / nband) / (total / nband));
  out.high_ratio = float(high / total);
  out.low_ratio = float(low / total);
  out.centroid_hz = float(moment / total);

  // Local flatness: energy-weighted mean over sub-bands of GM/AM, each sub-band's linear
  // trend of log power removed first (a steep but smooth slope is not "tonal").
  double lf_num = 0.0, lf_den = 0.0;
  for (std::size_t b0 = m.band_lo; b0 + m.sub_width <= m.sub_top + 1; b0 += m.sub_width) {
    const std::size_t w = m.sub_width;
    double s = 0.0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < w; ++k) {
      const double p = m.power[b0 + k], y = std::log(p + 1e-14), x = double(k);
      m.white[b0 + k] = float(y);
      s += p, sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    if (s <= 0.0) continue;
    const double n = double(w);
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
    double am = 0.0;  // arithmetic mean of the detrended power; its geometric mean is 1
    for (std::size_t k = 0; k < w; ++k)
      am += std::exp(double(m.white[b0 + k]) - (icpt + slope * double(k)));
    lf_num += s * (n / am);
    lf_den += s;
  }
  out.local_flatness = lf_den > 0.0 ? float(lf_num / lf_den) : 0.0f;

  // Harmonicity: cepstral peak of the log power spectrum in band_lo..sub_top, its linear
  // trend (the spectral tilt: low-pass breath, brown noise) removed first.
  {
    const std::size_t a = m.band_lo, b = m.cep_top, n = b - a + 1;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = a; k <= b; ++k) {
      // Spectral subtraction (Boll 1979): 1.5 × the noise off, at least 5% of the power left.
      const double pk = std::max(double(m.power[k]) - 1.5 * double(m.noise[k]), 0.05 * double(m.power[k]));
      const double x = double(k - a), y = std::log(pk + 1e-14);
      m.white[k] = float(y);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double dn = double(n);
    const double slope = (dn * sxy - sx * sy) / (dn * sxx - sx * sx), icpt = (sy - slope * sx) / dn;
    double energy = 0.0;
    fftwf_complex* S = m.spec_buf.get();
    for (std::size_t k = 0; k < m.bins; ++k) S[k][0] = 0.0f, S[k][1] = 0.0f;
    for (std::size_t k = a; k <= b; ++k) {
      const float l = float(double(m.white[k]) - (icpt + slope * double(k - a)));
      S[k][0] = l;
      energy += double(l) * l;
    }
    fftwf_execute(m.inverse);  // t[q] = 2 Σ_k L(k) cos(2π k q / nfft) (plus the k = 0 term, 0)
    if (energy > 0.0) {
      // Normalized so that a pure log-spectral ripple L = A cos(2π k q0/nfft) over the N bins
      // reads 1 at q0 (t[q0] = N A, 2 N Σ L² = N² A²); a noise periodogram reads ~1/√N.
      const double norm = 1.0 / std::sqrt(2.0 * dn * energy);
      float best = 0.0f;
      std::size_t best_lag = 0;
      for (std::size_t q = m.lag_lo; q <= m.lag_hi; ++q) {
        const float c = t[q];
        if (c <= t[q - 1] || c < t[q + 1]) continue;  // local maxima only
        const float rho = float(double(c) * norm);
        if (rho > best) best = rho, best_lag = q;
      }
      out.harmonicity = std::min(1.0f, best);
      out.pitch_hz = best_lag ? float(m.rate) / float(best_lag) : 0.0f;
    }
  }
  return out;
}

}  // namespace flowsculpt::input::audio
