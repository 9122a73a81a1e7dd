// The blow detector in a real room (issue 18, items 1, 2 and 4; docs/blowing.md "Conditions"):
// noise beds that must become floor (pink, brown, hum, fan-like, water-like around 1 kHz,
// the real running tap and exercise bike), soft hiss blows without rumble, loud blows with
// rumble, speech over the beds, whispering. The beds and blows are synthesized here with the
// project's seeded RNG (core/random.hpp) and RBJ biquads (Bristow-Johnson 2005), so every run
// hears the same samples; real recordings come from ../shared/data/audio and Debian packages
// and are skipped with a message when absent. What the tests print is the table of
// docs/blowing.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "input/audio/audio_file.hpp"
#include "input/audio/blow_calibration.hpp"
#include "input/audio/blow_detector.hpp"

#include "support/files.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt::input::audio;
using flowsculpt::core::SplitMix64;

namespace {

constexpr int kRate = 16000;
const std::string kShared = FLOWSCULPT_SHARED_DATA_DIR "/audio";
const std::string kSphinx = "/usr/share/pocketsphinx/test/data";
constexpr double kPi = std::numbers::pi;

// --- synthesis ------------------------------------------------------------------------------

/// Roughly Gaussian white noise of unit variance (Irwin–Hall: four uniforms).
struct White {
  SplitMix64 rng;
  explicit White(std::uint64_t seed) : rng(seed) {}
  float operator()() {
    float s = 0.0f;
    for (int k = 0; k < 4; ++k) s += rng.uniform();
    return (s - 2.0f) * 1.7320508f;
  }
};

/// A biquad of the RBJ audio-EQ cookbook (Bristow-Johnson 2005), direct form I.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  enum Type { kLow, kHigh, kBand };
  static Biquad make(Type t, double hz, double q) {
    const double w = 2.0 * kPi * hz / kRate, c = std::cos(w), al = std::sin(w) / (2.0 * q);
    Biquad f;
    double n0, n1, n2;
    if (t == kLow) n0 = (1 - c) / 2, n1 = 1 - c, n2 = (1 - c) / 2;
    else if (t == kHigh) n0 = (1 + c) / 2, n1 = -(1 + c), n2 = (1 + c) / 2;
    else n0 = al, n1 = 0, n2 = -al;
    const double a0 = 1 + al;
    f.b0 = n0 / a0, f.b1 = n1 / a0, f.b2 = n2 / a0, f.a1 = -2 * c / a0, f.a2 = (1 - al) / a0;
    return f;
  }
  float operator()(float x) {
    const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1, x1 = x, y2 = y1, y1 = y;
    return float(y);
  }
};

/// Pink-like noise: white through one-pole low-passes an octave apart, summed (−3 dB/octave
/// within 30 Hz..8 kHz to about 1 dB).
struct Pink {
  White w;
  double state[9] = {};
  explicit Pink(std::uint64_t seed) : w(seed) {}
  float operator()() {
    const float x = w();
    double s = 0.0;
    for (int k = 0; k < 9; ++k) {
      const double fc = 30.0 * std::pow(2.0, k), a = std::exp(-2.0 * kPi * fc / kRate);
      state[k] = a * state[k] + (1 - a) * x;
      s += state[k] * std::sqrt(fc / 30.0) * 0.35;
    }
    return float(s);
  }
};

/// Brown noise: leaky integral of white (corner 20 Hz).
struct Brown {
  White w;
  double y = 0.0;
  explicit Brown(std::uint64_t seed) : w(seed) {}
  float operator()() {
    y = 0.992 * y + 0.08 * w();
    return float(y);
  }
};

/// A slow random gain in dB: the sum of two sines of incommensurate periods and random phases,
/// `depth_db` peak to peak.
struct SlowGain {
  double f1, f2, p1, p2, depth;
  SlowGain(SplitMix64& r, double lo_hz, double hi_hz, double depth_db)
      : f1(lo_hz), f2(hi_hz), p1(2 * kPi * r.uniform()), p2(2 * kPi * r.uniform()), depth(depth_db) {}
  float at(double t) const {
    const double db = 0.25 * depth * (std::sin(2 * kPi * f1 * t + p1) + std::sin(2 * kPi * f2 * t + p2));
    return float(std::pow(10.0, db / 20.0));
  }
};

void scale_to(std::vector<float>& x, double rms_dbfs) {
  double s = 0;
  for (float v : x) s += double(v) * v;
  const double rms = std::sqrt(s / double(std::max<std::size_t>(1, x.size())));
  const float g = rms > 0 ? float(std::pow(10.0, rms_dbfs / 20.0) / rms) : 0.0f;
  for (float& v : x) v *= g;
}

enum class Bed { kPink, kBrown, kHum, kFan, kWater };
const char* bed_name(Bed b) {
  const char* n[] = {"pink", "brown", "hum 50 Hz", "fan-like", "water-like 1 kHz"};
  return n[int(b)];
}

/// A noise bed of `seconds` at `dbfs` RMS.
std::vector<float> make_bed(Bed kind, double seconds, double dbfs, std::uint64_t seed) {
  const std::size_t n = std::size_t(seconds * kRate);
  std::vector<float> x(n);
  SplitMix64 r(seed * 7919 + 17);
  Pink pink(seed);
  Brown brown(seed);
  White white(seed + 99);
  switch (kind) {
    case Bed::kPink:
      for (float& v : x) v = pink();
      break;
    case Bed::kBrown:
      for (float& v : x) v = brown();
      break;
    case Bed::kHum: {
      // Mains hum: 50 Hz and its harmonics to 400 Hz, band-limited, the phase of each
      // drifting slowly; a little noise under it.
      Biquad lp = Biquad::make(Biquad::kLow, 450.0, 0.7);
      double ph[8] = {};
      for (double& p : ph) p = 2 * kPi * r.uniform();
      for (std::size_t i = 0; i < n; ++i) {
        const double t = double(i) / kRate;
        double s = 0;
        for (int h = 1; h <= 8; ++h) s += std::sin(2 * kPi * 50.0 * h * t + ph[h - 1] + 0.3 * std::sin(0.1 * h * t)) / h;
        x[i] = lp(float(s)) + 0.02f * white();
      }
      break;
    }
    case Bed::kFan: {
      // A fan: low-passed broadband air noise, a blade-pass tone at 120 Hz with harmonics,
      // both swelling ±2 dB over seconds.
      Biquad lp = Biquad::make(Biquad::kLow, 1800.0, 0.7);
      const SlowGain g(r, 0.13, 0.31, 4.0);
      for (std::size_t i = 0; i < n; ++i) {
        const double t = double(i) / kRate;
        const double tone = 0.3 * std::sin(2 * kPi * 120 * t) + 0.12 * std::sin(2 * kPi * 240 * t + 1);
        x[i] = g.at(t) * (lp(pink()) + float(tone) * 0.2f);
      }
      break;
    }
    case Bed::kWater: {
      // Water filling a sink: noise band-passed around 1 kHz whose centre glides 700..1400 Hz
      // over seconds, level swelling ±4 dB slowly, with a fast bubbling flutter (an 8–20 Hz
      // random envelope, 30%).
      Biquad lp_env = Biquad::make(Biquad::kLow, 14.0, 0.7);
      const SlowGain g(r, 0.07, 0.23, 8.0);
      const double p = 2 * kPi * r.uniform();
      Biquad bp = Biquad::make(Biquad::kBand, 1000.0, 1.2);
      for (std::size_t i = 0; i < n; ++i) {
        const double t = double(i) / kRate;
        if (i % 64 == 0) {
          const double fc = 1000.0 * std::pow(2.0, 0.5 * std::sin(2 * kPi * 0.05 * t + p));
          Biquad nb = Biquad::make(Biquad::kBand, fc, 1.2);
          bp.b0 = nb.b0, bp.b1 = nb.b1, bp.b2 = nb.b2, bp.a1 = nb.a1, bp.a2 = nb.a2;
        }
        const float flutter = 1.0f + 0.3f * std::clamp(4.0f * lp_env(white()), -1.0f, 1.0f);
        x[i] = g.at(t) * flutter * bp(white());
      }
      break;
    }
  }
  scale_to(x, dbfs);
  return x;
}

/// A blow laid into `x` from `start` for `dur` [s] at `dbfs` RMS (of its sustained part):
/// `soft` is a hiss without rumble (white noise high-passed at 1 kHz and low-passed at 4.5
/// kHz: centroid about 2.6 kHz, as a blow heard from half a metre), else a near-mic blow
/// (pink turbulence up to 4 kHz over a strong wind rumble below 200 Hz on the membrane).
/// The envelope rises over rise_s (raised cosine), falls over 60 ms and wanders ±1.5 dB.
struct BlowSpec {
  double start, dur, dbfs;
  bool soft;
  double rise_s = 0.02;
};
void add_blow(std::vector<float>& x, const BlowSpec& b, std::uint64_t seed) {
  const std::size_t n = std::size_t(b.dur * kRate), at = std::size_t(b.start * kRate);
  std::vector<float> s(n);
  SplitMix64 r(seed);
  White w(seed + 5);
  Brown rumble(seed + 11);
  Pink pink(seed + 3);
  Biquad hp = Biquad::make(Biquad::kHigh, 1000.0, 0.7), hp2 = Biquad::make(Biquad::kHigh, 1000.0, 0.7);
  Biquad lp = Biquad::make(Biquad::kLow, 4500.0, 0.7), lp2 = Biquad::make(Biquad::kLow, 4000.0, 0.7);
  Biquad rlp = Biquad::make(Biquad::kLow, 200.0, 0.7);
  const SlowGain g(r, 1.1, 2.7, 3.0);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = b.soft ? lp(hp2(hp(w()))) : lp2(pink()) + 3.0f * rlp(rumble());
  scale_to(s, b.dbfs);
  const double fall = 0.06;
  for (std::size_t i = 0; i < n && at + i < x.size(); ++i) {
    const double t = double(i) / kRate;
    double e = 1.0;
    if (t < b.rise_s) e = 0.5 - 0.5 * std::cos(kPi * t / b.rise_s);
    if (t > b.dur - fall) e = std::max(0.0, (b.dur - t) / fall);
    x[at + i] += float(e) * g.at(t) * s[i];
  }
}

std::vector<float> read_mono_16k(const std::string& path) {
  auto clip = read_audio_file(path);
  if (!clip.ok() || clip.value().rate != kRate) return {};
  return std::move(clip).value().samples;
}

void write_raw(const fs::path& path, const std::vector<float>& x) {
  std::ofstream out(path, std::ios::binary);
  for (float v : x) {
    const auto q = std::int16_t(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f));
    const char b[2] = {char(q & 0xff), char((q >> 8) & 0xff)};
    out.write(b, 2);
  }
}

// --- scoring --------------------------------------------------------------------------------

struct Result {
  std::size_t blocks = 0, on = 0;       // scored blocks, blowing among them
  double longest_s = 0.0;               // longest segment
  std::vector<double> latencies;        // per blow [s]
};

std::vector<BlowFrame> run(const std::vector<float>& x, const BlowParams& p = {}) {
  return analyze(AudioClip{kRate, x}, p);
}

/// Blow blocks after `skip_s` and the longest segment (of those ending after it).
Result false_blows(const std::vector<BlowFrame>& f, double skip_s) {
  Result r;
  const double block = BlowParams{}.features.block_ms / 1000.0;
  for (const BlowFrame& b : f)
    if (b.t > skip_s) ++r.blocks, r.on += b.blowing;
  for (const BlowSegment& s : segments(f, block))
    if (s.end > skip_s) r.longest_s = std::max(r.longest_s, s.end - s.start);
  return r;
}

/// Recall of the blows' blocks from 30 ms after their start to their fall, and the latency
/// of each (end of its first blowing block − its start; +inf when missed).
Result recall(const std::vector<BlowFrame>& f, const std::vector<BlowSpec>& blows) {
  Result r;
  const double block = BlowParams{}.features.block_ms / 1000.0;
  for (const BlowSpec& b : blows) {
    double lat = INFINITY;
    for (const BlowFrame& x : f) {
      if (x.t - block >= b.start + 0.03 && x.t <= b.start + b.dur - 0.06) ++r.blocks, r.on += x.blowing;
      if (x.blowing && x.t > b.start && x.t <= b.start + b.dur && !std::isfinite(lat)) lat = x.t - b.start;
    }
    r.latencies.push_back(lat);
  }
  return r;
}

double pct(std::size_t a, std::size_t b) { return b ? 100.0 * double(a) / double(b) : 0.0; }

double p90(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, v.size() * 9 / 10)];
}

std::vector<BlowSpec> blow_train(double first, double seconds, double dbfs, bool soft, SplitMix64& r) {
  std::vector<BlowSpec> out;
  for (double t = first; t + 1.5 < seconds;) {
    const double dur = soft ? 0.3 + 0.3 * r.uniform_double() : 0.5 + 1.0 * r.uniform_double();
    out.push_back({t, dur, dbfs, soft});
    t += dur + 1.6 + 1.0 * r.uniform_double();
  }
  return out;
}

// --- the conditions -------------------------------------------------------------------------

// Stationary and slowly varying beds become floor: ≤ 1% blow blocks after the first 1.5 s and
// no segment longer than 1.5 s.
TEST(BlowCorpus, StationaryBedsBecomeFloor) {
  struct Case { Bed bed; double seconds, dbfs; };
  const Case cases[] = {
      {Bed::kPink, 20, -50}, {Bed::kPink, 20, -25},   {Bed::kBrown, 20, -40},
      {Bed::kBrown, 20, -25}, {Bed::kHum, 10, -40},   {Bed::kHum, 10, -25},
      {Bed::kFan, 30, -35},  {Bed::kFan, 30, -25},    {Bed::kWater, 120, -30},
      {Bed::kWater, 30, -45},
  };
  std::printf("| bed | level [dBFS] | length [s] | blow blocks after 1.5 s | longest segment [s] |\n"
              "|---|---|---|---|---|\n");
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    const Result r = false_blows(run(make_bed(c.bed, c.seconds, c.dbfs, seed++)), 1.5);
    std::printf("| %s | %.0f | %.0f | %zu of %zu (%.2f%%) | %.3f |\n", bed_name(c.bed), c.dbfs,
                c.seconds, r.on, r.blocks, pct(r.on, r.blocks), r.longest_s);
    EXPECT_LE(double(r.on), 0.01 * double(r.blocks)) << bed_name(c.bed) << " " << c.dbfs;
    EXPECT_LE(r.longest_s, 1.5) << bed_name(c.bed) << " " << c.dbfs;
  }
}

/// A rhythmic machine (an exercise bike's flywheel, a washing machine's drum, footsteps): a
/// steady bed of pink noise under whooshes of low-passed noise (rumble up to 800 Hz) that
/// swell by `depth_db` for `duty` of each period at `hz` (the period jittering ±3%), each
/// whoosh rising and falling over a quarter of its length (raised cosine).
struct Rhythm {
  double hz, depth_db, duty, dbfs;
};
std::vector<float> make_rhythm(const Rhythm& c, double seconds, std::uint64_t seed) {
  const std::size_t n = std::size_t(seconds * kRate);
  std::vector<float> x(n);
  SplitMix64 r(seed * 131 + 7);
  Pink bed(seed), whoosh(seed + 1);
  Biquad lp = Biquad::make(Biquad::kLow, 800.0, 0.7);
  const double lift = std::pow(10.0, c.depth_db / 20.0) - 1.0;
  double start = 0.3 * r.uniform_double(), period = 1.0 / c.hz;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / kRate;
    if (t >= start + period) start += period, period = (1.0 + 0.06 * (r.uniform_double() - 0.5)) / c.hz;
    const double len = c.duty * period, u = (t - start) / len, edge = 0.25;
    double e = 0.0;
    if (u < edge) e = 0.5 - 0.5 * std::cos(kPi * u / edge);
    else if (u < 1.0 - edge) e = 1.0;
    else if (u < 1.0) e = 0.5 + 0.5 * std::cos(kPi * (u - 1.0 + edge) / edge);
    x[i] = bed() * 0.5f + float(lift * e) * lp(whoosh()) * 0.5f;
  }
  scale_to(x, c.dbfs);
  return x;
}

// Rhythmic beds, level swinging at 0.5–3 Hz with several depths and duty cycles: ≤ 1% blow
// blocks after the first 1.5 s (the first whooshes, before the swing is learnt, included).
// Whooshes as long as a blow (0.5 Hz at duty 0.5: 1 s each) are reported only.
TEST(BlowCorpus, RhythmicBedsBecomeFloor) {
  struct Case { Rhythm r; bool asserted; };
  const Case cases[] = {
      {{0.5, 12, 0.15, -35}, true}, {{1.0, 10, 0.2, -30}, true},  {{1.0, 15, 0.1, -40}, true},
      {{1.5, 12, 0.5, -35}, true},  {{2.0, 12, 0.3, -25}, true},  {{2.0, 20, 0.2, -50}, true},
      {{3.0, 8, 0.5, -50}, true},   {{3.0, 20, 0.3, -45}, true},  {{1.0, 6, 0.5, -30}, true},
      {{0.5, 10, 0.5, -30}, false},
  };
  std::printf("| rhythm [Hz] | depth [dB] | duty | level [dBFS] | blow blocks after 1.5 s | longest [s] |\n"
              "|---|---|---|---|---|---|\n");
  std::uint64_t seed = 500;
  for (const Case& c : cases) {
    const Result r = false_blows(run(make_rhythm(c.r, 30.0, seed++)), 1.5);
    std::printf("| %.1f | %.0f | %.2f | %.0f | %zu of %zu (%.2f%%)%s | %.3f |\n", c.r.hz, c.r.depth_db,
                c.r.duty, c.r.dbfs, r.on, r.blocks, pct(r.on, r.blocks), c.asserted ? "" : " (reported)",
                r.longest_s);
    if (c.asserted) {
      EXPECT_LE(double(r.on), 0.01 * double(r.blocks)) << c.r.hz << " Hz " << c.r.dbfs;
    }
  }
}

/// The real beds: the running tap, the room and the exercise bike become floor (≤ 1%, no
/// segment over 1.5 s). The bike's flywheel whooshes are rumble bursts of 30–250 ms rising
/// 10–13 dB out of the bed, shaped like a near-mic blow; the swing (blow_detector.hpp) holds
/// all but the first ones of a run off (0.92%, with little margin: docs/blowing.md).
TEST(BlowCorpus, RealTapAndBikeBecomeFloor) {
  int found = 0;
  for (const char* name : {"running-tap.wav", "exercise-bike.wav", "room-noise.wav"}) {
    const std::string path = kShared + "/" + name;
    if (!fs::exists(path)) continue;
    auto clip = read_audio_file(path);
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    const Result r = false_blows(analyze(clip.value()), 1.5);
    std::printf("| %s (real) | %zu of %zu (%.2f%%) | %.3f |\n", name, r.on, r.blocks, pct(r.on, r.blocks), r.longest_s);
    EXPECT_LE(double(r.on), 0.01 * double(r.blocks)) << name;
    EXPECT_LE(r.longest_s, 1.5) << name;
    ++found;
  }
  if (!found) GTEST_SKIP() << "real recordings absent: " << kShared << " (see ../shared/data/README.md)";
}

// A bed that swells within a few seconds still becomes floor, and a blow over it is found.
// Blows: recall of their blocks after the first 30 ms, per condition, and onset latency.
struct BlowCase {
  const char* name;
  Bed bed;
  double bed_dbfs, blow_dbfs;
  bool soft;
  bool asserted = true;  ///< false: reported only (docs/blowing.md says why)
};

std::vector<double> g_latencies;  // of every asserted blow, for the p90 gate

void check_blows(const BlowCase& c, std::uint64_t seed, double min_recall) {
  const double seconds = 24.0;
  std::vector<float> x = make_bed(c.bed, seconds, c.bed_dbfs, seed);
  SplitMix64 r(seed + 1000);
  const std::vector<BlowSpec> blows = blow_train(2.0, seconds, c.blow_dbfs, c.soft, r);
  for (std::size_t k = 0; k < blows.size(); ++k) add_blow(x, blows[k], seed * 31 + k);
  const auto frames = run(x);
  const Result rc = recall(frames, blows);
  std::string lat;
  std::size_t missed = 0;
  for (double l : rc.latencies) {
    if (!std::isfinite(l)) ++missed;
    else if (c.asserted) g_latencies.push_back(l);
  }
  std::printf("| %s %s %.0f dBFS | %s %.0f dBFS%s | %zu | %.1f%% | %zu | %.0f |\n", c.soft ? "soft" : "loud",
              c.name, c.blow_dbfs, bed_name(c.bed), c.bed_dbfs, c.asserted ? "" : " (reported)", blows.size(),
              pct(rc.on, rc.blocks), missed, 1000.0 * p90(rc.latencies));
  if (!c.asserted) return;
  EXPECT_GE(double(rc.on), min_recall * double(rc.blocks)) << c.name << " " << c.blow_dbfs << " over " << bed_name(c.bed);
  // Between the blows, nothing.
  std::size_t between = 0, n = 0;
  for (const BlowFrame& f : frames) {
    bool near = f.t < 1.5;
    for (const BlowSpec& b : blows) near = near || (f.t > b.start && f.t < b.start + b.dur + 0.25);
    if (!near) ++n, between += f.blowing;
  }
  EXPECT_LE(double(between), 0.01 * double(n)) << c.name << " " << c.blow_dbfs << ": blowing between blows";
}

// Soft hiss blows without rumble (recall ≥ 90% of their blocks after the first 30 ms), loud
// blows with rumble (≥ 98%), and the onset latency over all of them (p90 ≤ 50 ms): one test,
// since ctest runs each test in its own process.
TEST(BlowCorpus, SoftAndLoudBlowsRecallAndLatency) {
  const BlowCase soft[] = {
      {"hiss", Bed::kPink, -65, -50, true},  {"hiss", Bed::kPink, -65, -45, true},
      {"hiss", Bed::kPink, -65, -40, true},  {"hiss", Bed::kPink, -65, -35, true},
      {"hiss", Bed::kFan, -50, -45, true},   {"hiss", Bed::kFan, -45, -40, true},
      {"hiss", Bed::kWater, -55, -40, true}, {"hiss", Bed::kHum, -40, -45, true},
      // Water at −50 dBFS whose band glides up to 1.4 kHz covers the hiss's own bands: the
      // blow is then only a few dB over it there (docs/blowing.md).
      {"hiss", Bed::kWater, -50, -40, true, false},
      {"hiss", Bed::kBrown, -45, -40, true},
  };
  const BlowCase loud[] = {
      {"blow", Bed::kPink, -50, -30, false},  {"blow", Bed::kPink, -40, -20, false},
      {"blow", Bed::kFan, -35, -20, false},   {"blow", Bed::kWater, -35, -20, false},
      {"blow", Bed::kHum, -30, -15, false},   {"blow", Bed::kBrown, -35, -20, false},
  };
  g_latencies.clear();
  std::printf("| blow | bed | blows | recall after 30 ms | missed | latency p90 [ms] |\n|---|---|---|---|---|---|\n");
  std::uint64_t seed = 100;
  for (const BlowCase& c : soft) check_blows(c, seed++, 0.90);
  seed = 200;
  for (const BlowCase& c : loud) check_blows(c, seed++, 0.98);
  const double l = p90(g_latencies);
  std::printf("onset latency over %zu asserted blows: p90 %.0f ms\n", g_latencies.size(), 1000.0 * l);
  EXPECT_LE(l, 0.050 + 1e-9);
}

// A real blow held for 6 s stays one blow; a noise that comes in like a blow ends at the limit.
TEST(BlowCorpus, ALongBlowStaysOneAndNoneOutlastsTheLimit) {
  std::vector<float> x = make_bed(Bed::kPink, 24.0, -55, 7);
  add_blow(x, {2.0, 6.0, -25, false}, 8);
  add_blow(x, {11.0, 12.0, -25, false}, 9);  // 12 s: a fan switched on, say
  const BlowParams p;
  const auto frames = run(x, p);
  const auto segs = segments(frames, p.features.block_ms / 1000.0);
  ASSERT_GE(segs.size(), 2u);
  EXPECT_LT(segs[0].start, 2.06);
  EXPECT_GT(segs[0].end, 7.9) << "the 6 s blow broke up";
  for (const BlowSegment& s : segs) EXPECT_LE(s.end - s.start, double(p.max_blow_s) + 0.01);
  std::size_t late = 0;
  for (const BlowFrame& f : frames) late += f.blowing && f.t > 11.0 + p.max_blow_s + 0.1;
  EXPECT_EQ(late, 0u) << "after the limit the noise is floor";
}

// --- speech over the beds; whispering ----------------------------------------------------------

std::vector<float> speech_16k() {
  std::vector<float> s;
  for (const char* f : {"librivox/sense_and_sensibility_01_austen_64kb-0870.wav",
                        "librivox/sense_and_sensibility_01_austen_64kb-0920.wav"}) {
    const std::vector<float> x = read_mono_16k(kSphinx + "/" + f);
    s.insert(s.end(), x.begin(), x.end());
  }
  return s;
}

TEST(BlowCorpus, SpeechOverBeds) {
  std::vector<float> speech = speech_16k();
  if (speech.empty()) GTEST_SKIP() << "pocketsphinx-testdata absent (scripts/install-deps.sh)";
  scale_to(speech, -30.0);
  // 2 s of the bed alone first, with the recording's own background under it (its first
  // 0.2 s, tiled forwards and backwards so that no click joins the tiles): the first word
  // then comes after a pause, as when someone starts talking, and no new noise comes in
  // with it.
  const std::size_t tile = std::size_t(0.2 * kRate);
  std::vector<float> lead;
  for (int k = 0; k < 10; ++k)
    for (std::size_t i = 0; i < tile; ++i) lead.push_back(speech[k % 2 ? tile - 1 - i : i]);
  speech.insert(speech.begin(), lead.begin(), lead.end());
  const double seconds = double(speech.size()) / kRate;
  struct Case { Bed bed; double dbfs; };
  const Case cases[] = {{Bed::kPink, -45}, {Bed::kBrown, -40}, {Bed::kHum, -40},
                        {Bed::kFan, -40},  {Bed::kWater, -40}, {Bed::kWater, -35}};
  std::printf("| speech −30 dBFS over | blow blocks after 1.5 s |\n|---|---|\n");
  std::uint64_t seed = 300;
  for (const Case& c : cases) {
    std::vector<float> x = make_bed(c.bed, seconds, c.dbfs, seed++);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += speech[i];
    const Result r = false_blows(run(x), 1.5);
    std::printf("| %s %.0f dBFS | %zu of %zu (%.2f%%) |\n", bed_name(c.bed), c.dbfs, r.on, r.blocks,
                pct(r.on, r.blocks));
    EXPECT_LE(double(r.on), 0.02 * double(r.blocks)) << bed_name(c.bed);
  }
}

TEST(BlowCorpus, WhisperingIsMeasured) {
  if (!flowsculpt::test::on_path("espeak-ng")) GTEST_SKIP() << "espeak-ng absent";
  const fs::path d = flowsculpt::test::fresh_temp_dir("blow_corpus");
  const char* lines[] = {"She sells sea shells, softly, so she says.",
                         "Please hold the brush still while I freeze the sketch.",
                         "Fifty five fish swim south for the winter."};
  std::size_t on = 0, total = 0;
  int k = 0;
  for (const char* line : lines) {
    const std::string path = (d / ("whisper" + std::to_string(k++) + ".wav")).string();
    const std::string cmd = "espeak-ng -v en+whisper -w " + path + " \"" + line + "\" >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "espeak-ng could not whisper";
    auto clip = read_audio_file(path);
    ASSERT_TRUE(clip.ok());
    const auto f = analyze(clip.value());
    std::size_t n = 0;
    for (const BlowFrame& b : f) n += b.blowing;
    std::printf("whisper \"%s\": %zu of %zu blocks blowing (%.1f%%)\n", line, n, f.size(), pct(n, f.size()));
    on += n, total += f.size();
  }
  std::printf("whispering: %zu of %zu blocks blowing (%.1f%%) — reported, not a gate\n", on, total,
              pct(on, total));
  EXPECT_GT(total, 0u);
}

// --- calibration ---------------------------------------------------------------------------------

/// A calibration recording: 3 s of a fan bed, a soft blow at 3.5–5.5 s, a sentence at 6–11 s.
std::vector<float> calibration_recording() {
  std::vector<float> x = make_bed(Bed::kFan, 11.5, -45, 41);
  add_blow(x, {3.5, 2.0, -38, true}, 42);
  std::vector<float> s = speech_16k();
  if (s.size() > std::size_t(5 * kRate)) s.resize(std::size_t(5 * kRate));
  scale_to(s, -30.0);
  for (std::size_t i = 0; i < s.size(); ++i) x[std::size_t(6 * kRate) + i] += s[i];
  return x;
}

TEST(BlowCalibration, AdaptsToTheRoomAndTheSentenceStaysQuiet) {
  if (speech_16k().empty()) GTEST_SKIP() << "pocketsphinx-testdata absent (scripts/install-deps.sh)";
  const AudioClip clip{kRate, calibration_recording()};
  auto c = calibrate(clip, {});
  ASSERT_TRUE(c.ok()) << c.error().message;
  std::printf("calibration: quiet %.1f dB, blow %.1f dB -> on %.1f, off %.1f, full %.1f; blow %.0f%%, "
              "sentence %.1f%%\n", c.value().quiet_snr_db, c.value().blow_snr_db, c.value().on_snr_db,
              c.value().off_snr_db, c.value().full_snr_db, 100.0 * c.value().blow_recall,
              100.0 * c.value().speech_blowing);
  // The sentence's first word over the fan reads 1.2–1.5% at every threshold (docs/blowing.md):
  // the calibration must not make it worse while it keeps the soft blow.
  EXPECT_LE(c.value().speech_blowing, 0.02f);
  EXPECT_GE(c.value().blow_recall, 0.9f);
  BlowParams p;
  apply(c.value(), p);
  EXPECT_TRUE(validate(p).ok());
  // No blow in the blow span: one clear error.
  CalibrationSpans bad;
  bad.blow[0] = 0.5, bad.blow[1] = 2.5, bad.quiet[1] = 0.5;
  bad.quiet[0] = 0.0;
  auto none = calibrate(clip, bad);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("quiet span"), std::string::npos) << none.error().message;
  CalibrationSpans quiet_blow;
  quiet_blow.blow[0] = 1.0, quiet_blow.blow[1] = 3.0, quiet_blow.quiet[1] = 1.0;
  auto nothing = calibrate(clip, quiet_blow);
  ASSERT_FALSE(nothing.ok());
  EXPECT_NE(nothing.error().message.find("no blow heard"), std::string::npos) << nothing.error().message;
  double span[2];
  EXPECT_TRUE(parse_span("3-6.5", span));
  EXPECT_EQ(span[1], 6.5);
  EXPECT_FALSE(parse_span("6-3", span));
  EXPECT_FALSE(parse_span("3..6", span));
}

TEST(BlowCalibration, SavedAtomicallyLoadedAndABadFileIsOneLine) {
  flowsculpt::test::ScratchDir dir("blow_cal");
  BlowCalibration c;
  c.on_snr_db = 8.5f, c.off_snr_db = 5.0f, c.full_snr_db = 30.0f, c.blow_recall = 0.9f;
  const std::string path = calibration_path((dir.path() / "cfg").string());
  ASSERT_TRUE(save_calibration(path, c).ok());
  auto back = load_calibration(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().on_snr_db, 8.5f);
  EXPECT_EQ(back.value().full_snr_db, 30.0f);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"cfg"});
  BlowParams p;
  EXPECT_EQ(apply_saved_calibration((dir.path() / "cfg").string(), p), "using calibration " + path);
  EXPECT_EQ(p.on_snr_db, 8.5f);
  {
    std::ofstream out(path);
    out << "{\n  \"version\": 1,\n  \"on_snr_db\": 8,\n  \"off_snr_db\": 9,\n  \"full_snr_db\": 30\n}\n";
  }
  BlowParams q;
  const std::string line = apply_saved_calibration((dir.path() / "cfg").string(), q);
  EXPECT_EQ(line.rfind(path + ":4:17: off_snr_db:", 0), 0u) << line;
  EXPECT_NE(line.find("using the defaults"), std::string::npos) << line;
  EXPECT_EQ(q.on_snr_db, BlowParams{}.on_snr_db);
  EXPECT_EQ(apply_saved_calibration((dir.path() / "none").string(), q), "");
}

TEST(BlowCalibration, TheCliCalibratesFromAFileAndBlowUsesIt) {
  if (speech_16k().empty()) GTEST_SKIP() << "pocketsphinx-testdata absent (scripts/install-deps.sh)";
  flowsculpt::test::ScratchDir dir("blow_cli_cal");
  const fs::path rec = dir.path() / "calibration.raw";
  write_raw(rec, calibration_recording());
  ::setenv("XDG_CONFIG_HOME", (dir.path() / "config").c_str(), 1);
  using flowsculpt::test::run_cli;
  const auto r = run_cli("blow --calibrate " + rec.string() + " --quiet 0-3 --blow 3-6 --speech 6-11");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path saved = dir.path() / "config" / "flowsculpt" / "blow.json";
  EXPECT_TRUE(fs::exists(saved)) << r.output;
  EXPECT_NE(r.output.find("saved " + saved.string()), std::string::npos) << r.output;
  const auto used = run_cli("blow " + rec.string());
  EXPECT_EQ(used.code, 0);
  EXPECT_NE(used.output.find("using calibration " + saved.string()), std::string::npos);
  const auto ignored = run_cli("blow --no-calibration " + rec.string());
  EXPECT_EQ(ignored.output.find("using calibration"), std::string::npos);
  const auto bad = run_cli("blow --calibrate " + rec.string() + " --blow 6-3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--blow must be START-END in seconds, got \"6-3\""), std::string::npos) << bad.output;
  { std::ofstream(saved) << "{\"version\": 2}"; }
  const auto broken = run_cli("blow " + rec.string());
  EXPECT_EQ(broken.code, 0) << "a bad calibration file is not fatal";
  EXPECT_NE(broken.output.find("blow.json:1:13: version:"), std::string::npos) << broken.output;
  ::unsetenv("XDG_CONFIG_HOME");
}

}  // namespace
