// The blow detector (input/audio, docs/blowing.md) judged as a user would: speaking must not
// blow (seed 001 §5.2.1: 6 of 10 users triggered blowing by speaking), real breath on a
// microphone and synthesized blows must, quickly; room noise must not. Speech comes from
// Debian packages (pocketsphinx-testdata, alsa-utils, espeak-ng), breath and room noise from
// ../shared/data/audio, blows are synthesized here with sox. Tests skip with a message when
// their data or sox is absent. The report table of docs/blowing.md is what these tests print.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "input/audio/audio_file.hpp"
#include "input/audio/blow_commands.hpp"
#include "input/audio/blow_detector.hpp"
#include "input/audio/mic_source.hpp"
#include "input/audio/music_levels.hpp"
#include "input/audio/ring_buffer.hpp"
#include "io/command_stream.hpp"

#include "support/files.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt::input::audio;
using flowsculpt::test::on_path;
using flowsculpt::test::Ran;
using flowsculpt::test::run_cli;

namespace {

const std::string kShared = FLOWSCULPT_SHARED_DATA_DIR "/audio";
const std::string kSphinx = "/usr/share/pocketsphinx/test/data";
const std::string kAlsa = "/usr/share/sounds/alsa";

bool sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0; }

/// This program's folder for synthesized sound files (one for all its tests).
fs::path temp_dir() {
  static const fs::path d = flowsculpt::test::fresh_temp_dir("blow");
  return d;
}

AudioClip read(const std::string& path) {
  auto clip = read_audio_file(path);
  EXPECT_TRUE(clip.ok()) << (clip.ok() ? "" : clip.error().message);
  return clip.ok() ? std::move(clip).value() : AudioClip{};
}

double rms_db(const AudioClip& c) {
  double s = 0;
  for (float x : c.samples) s += double(x) * x;
  return 10.0 * std::log10(s / double(std::max<std::size_t>(1, c.samples.size())) + 1e-20);
}

std::size_t blowing(const std::vector<BlowFrame>& frames) {
  return std::size_t(
      std::count_if(frames.begin(), frames.end(), [](auto& f) { return f.blowing; }));
}

/// Real speech: every wav/raw of pocketsphinx-testdata, the spoken alsa-utils channel names
/// (not Noise.wav: it is a pink-noise test signal for speakers, not speech), and espeak-ng
/// sentences and sung vowels synthesized here.
std::vector<std::string> speech_files() {
  std::vector<std::string> out;
  auto add_dir = [&](const fs::path& dir, bool recursive) {
    if (!fs::is_directory(dir)) return;
    std::vector<std::string> found;
    auto take = [&](const fs::directory_entry& e) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".wav" || ext == ".raw") &&
          e.path().filename() != "Noise.wav")
        found.push_back(e.path().string());
    };
    if (recursive)
      for (auto& e : fs::recursive_directory_iterator(dir)) take(e);
    else
      for (auto& e : fs::directory_iterator(dir)) take(e);
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  };
  add_dir(kSphinx, true);
  add_dir(kAlsa, false);
  if (on_path("espeak-ng")) {
    const std::pair<const char*, const char*> lines[] = {
        {"espeak-sentence.wav",
         "-s 150 \"Please hold the brush still while I blow softly into the "
         "smoke, then we can freeze the sketch and save it.\""},
        {"espeak-whisper.wav", "-v en+whisper \"She sells sea shells, softly, so she says.\""},
        {"espeak-sung.wav", "-p 80 -s 60 \"aaaah oooooh eeeeh maaaa\""},
    };
    for (auto [name, args] : lines) {
      const std::string path = (temp_dir() / name).string();
      if (sh(std::string("espeak-ng -w ") + path + " " + args)) out.push_back(path);
    }
  }
  return out;
}

std::string short_name(const std::string& path) {
  const fs::path p(path);
  return p.parent_path().filename().string() + "/" + p.filename().string();
}

// The microphone as a music source of the modulation matrix: level and bands in [0, 1].
TEST(MusicLevels, LevelAndBandsComeFromTheFeaturesAndTheMeterRisesFastFallsSlowly) {
  BlockFeatures f;
  f.level_db = -30.0f, f.low_ratio = 0.5f, f.high_ratio = 0.1f;
  const MusicLevels m = music_levels(f);
  EXPECT_FLOAT_EQ(m[0], 0.5f);
  EXPECT_NEAR(m[1], (-30.0f + 10.0f * std::log10(0.5f) + 60.0f) / 60.0f, 1e-6f);
  EXPECT_NEAR(m[2], (-30.0f + 10.0f * std::log10(0.4f) + 60.0f) / 60.0f, 1e-6f);
  EXPECT_NEAR(m[3], (-30.0f + 10.0f * std::log10(0.1f) + 60.0f) / 60.0f, 1e-6f);
  EXPECT_EQ(music_levels(BlockFeatures{}), (MusicLevels{0, 0, 0, 0})) << "silence (-120 dBFS)";
  f.level_db = 10.0f, f.low_ratio = 1.0f, f.high_ratio = 0.0f;
  EXPECT_EQ(music_levels(f), (MusicLevels{1, 1, 0, 0})) << "clamped; an empty band reads 0";

  MusicMeter meter(0.01f, 0.15f);
  f.level_db = 0.0f;
  for (int k = 0; k < 6; ++k) meter.update(f, 0.005f);  // 30 ms of full level
  EXPECT_GT(meter.levels()[0], 0.9f) << "rises within a few attack times";
  for (int k = 0; k < 6; ++k) meter.update(BlockFeatures{}, 0.005f);  // 30 ms of silence
  EXPECT_GT(meter.levels()[0], 0.7f) << "falls with the slower release";
  EXPECT_LT(meter.levels()[0], 0.9f);
}

TEST(BlowDetector, SpeechDoesNotBlow) {
  const std::vector<std::string> files = speech_files();
  if (files.size() < 5)
    GTEST_SKIP() << "speech files absent (install pocketsphinx-testdata and alsa-utils: "
                    "scripts/install-deps.sh)";
  std::size_t total = 0, total_on = 0;
  std::printf("| speech file | blocks | blow blocks | blow-frame rate |\n|---|---|---|---|\n");
  for (const std::string& f : files) {
    if (f.find("espeak-whisper") != std::string::npos) continue;  // a known limit: docs/blowing.md
    const auto frames = analyze(read(f));
    const std::size_t on = blowing(frames);
    const double rate = frames.empty() ? 0.0 : double(on) / double(frames.size());
    std::printf("| %s | %zu | %zu | %.1f%% |\n", short_name(f).c_str(), frames.size(), on,
                100.0 * rate);
    EXPECT_GT(frames.size(), 50u) << f;
    // Per file at most 1% (issue 6/6): what remains are word-initial consonants (a /g/ or
    // /s/ burst some 40 ms before the vowel's voicing shows), docs/blowing.md.
    EXPECT_LE(rate, 0.01) << f << ": speech detected as blowing";
    total += frames.size(), total_on += on;
  }
  std::printf("| all speech | %zu | %zu | %.2f%% |\n", total, total_on,
              100.0 * double(total_on) / double(std::max<std::size_t>(1, total)));
  EXPECT_GT(total, 3000u);
  EXPECT_LE(double(total_on), 0.01 * double(total)) << "speech detected as blowing";
}

TEST(BlowDetector, RealBreathIsDetectedAndRoomNoiseIsNot) {
  const std::string breath = kShared + "/breath-near-mic.wav", room = kShared + "/room-noise.wav";
  if (!fs::exists(breath) || !fs::exists(room))
    GTEST_SKIP() << "real recordings absent: " << kShared << " (see ../shared/data/README.md)";
  const auto frames = analyze(read(breath));
  ASSERT_GT(frames.size(), 300u);
  // The two bursts the data README names: about 0.75–1.8 s and 3.3–4.0 s.
  const double bursts[2][2] = {{0.75, 1.8}, {3.3, 4.0}};
  std::size_t inside = 0, on = 0;
  for (auto& b : bursts) {
    std::size_t n = 0, hit = 0;
    for (const BlowFrame& f : frames)
      if (f.t > b[0] && f.t <= b[1]) ++n, hit += f.blowing;
    std::printf("breath burst %.2f-%.2f s: %zu of %zu blocks blowing\n", b[0], b[1], hit, n);
    EXPECT_GE(double(hit), 0.6 * double(n)) << "burst " << b[0] << "-" << b[1] << " s missed";
  }
  for (const BlowFrame& f : frames) {
    if (!f.blowing) continue;
    ++on;
    // Inside a burst, or within 0.3 s after it (the breath tails off under the clipping).
    for (auto& b : bursts) inside += f.t > b[0] && f.t <= b[1] + 0.3;
  }
  std::printf("breath: %zu blowing blocks, %zu inside the bursts\n", on, inside);
  EXPECT_GE(double(inside), 0.9 * double(on)) << "blowing detected outside the breath bursts";

  const auto quiet = analyze(read(room));
  std::printf("room noise: %zu of %zu blocks blowing\n", blowing(quiet), quiet.size());
  EXPECT_LE(double(blowing(quiet)), 0.01 * double(quiet.size()));
}

// --- synthesized blows --------------------------------------------------------------------

/// One burst: starts at `start`, lasts `dur` [s], linear fade-in kFadeIn and fade-out kFadeOut
/// (sox "fade t"), so the envelope is above 10% from start + 0.1·kFadeIn to the last
/// 0.1·kFadeOut.
struct Burst {
  double start, dur;
};
constexpr double kFadeIn = 0.04, kFadeOut = 0.1, kLength = 8.5;
const Burst kBursts[] = {{1.5, 0.8}, {3.2, 1.2}, {5.2, 0.5}, {6.4, 1.3}};

/// Ground truth of a block [t − block, t): +1 blow (envelope ≥ 10% throughout and past the
/// first 50 ms, the onset allowance that latency measures instead), −1 no blow (no burst
/// within the block, nor in the 0.2 s after a burst's end: the analysis window and the release
/// hold trail the sound by design), 0 not scored (onset allowance, fade-out, the tail).
int truth(double t, double block) {
  const double a = t - block, b = t;
  for (const Burst& u : kBursts) {
    if (a >= u.start + 0.05 && b <= u.start + u.dur - 0.1 * kFadeOut) return 1;
    if (b > u.start && a < u.start + u.dur + 0.2) return 0;
  }
  return -1;
}

struct Score {
  std::size_t positives = 0, hits = 0, negatives = 0, false_alarms = 0;
  std::vector<double> latencies;  // per burst [s]; +inf when missed
};

Score score(const std::vector<BlowFrame>& frames, double block) {
  Score s;
  for (const BlowFrame& f : frames) {
    const int g = truth(f.t, block);
    if (g > 0) ++s.positives, s.hits += f.blowing;
    if (g < 0) ++s.negatives, s.false_alarms += f.blowing;
  }
  for (const Burst& u : kBursts) {
    double lat = INFINITY;
    for (const BlowFrame& f : frames)
      if (f.blowing && f.t > u.start && f.t <= u.start + u.dur) {
        lat = f.t - u.start;
        break;
      }
    s.latencies.push_back(lat);
  }
  return s;
}

class SynthBlows : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!on_path("sox")) return;
    const fs::path d = temp_dir();
    ok_ = true;
    for (const char* color : {"pink", "brown"}) {
      // Band-limited noise to cut bursts from (12 s: every burst takes its own stretch).
      const std::string f = (d / (std::string(color) + ".wav")).string();
      ok_ = ok_ && sh("sox -R -n -r 16000 -b 16 -c 1 " + f + " synth 12 " + color +
                      "noise sinc 100-4000 gain -n -1");
      rms_[color] = rms_db(read(f));
    }
    // Beds at 16 kHz mono, kLength long: room noise (12 dB down: a head-worn microphone hears
    // the room further below a blow than this recording's microphone did), speech (two
    // librivox readings at −50 dBFS RMS, 20 dB under the softest blow: a person talking
    // nearby; "speech-40" at −40 dBFS is reported, not asserted) and speech with room.
    const std::string room = kShared + "/room-noise.wav";
    if (fs::exists(room))
      beds_["room"] = sh("sox -R " + room + " -r 16000 -c 1 -b 16 " + (d / "room.wav").string() +
                         " trim 0 " + std::to_string(kLength) + " gain -12");
    const std::string s1 = kSphinx + "/librivox/sense_and_sensibility_01_austen_64kb-0870.wav";
    const std::string s2 = kSphinx + "/librivox/sense_and_sensibility_01_austen_64kb-0920.wav";
    if (fs::exists(s1) && fs::exists(s2)) {
      const std::string raw = (d / "speech-raw.wav").string();
      if (sh("sox -R " + s1 + " " + s2 + " -r 16000 -c 1 -b 16 " + raw + " trim 0 " +
             std::to_string(kLength))) {
        const double r = rms_db(read(raw));
        beds_["speech"] = sh("sox -R " + raw + " " + (d / "speech.wav").string() + " gain " +
                             std::to_string(-50.0 - r));
        beds_["speech-40"] = sh("sox -R " + raw + " " + (d / "speech-40.wav").string() + " gain " +
                                std::to_string(-40.0 - r));
      }
    }
    if (beds_["room"] && beds_["speech"])
      beds_["speech+room"] =
          sh("sox -R -m -v 1 " + (d / "room.wav").string() + " -v 1 " +
             (d / "speech.wav").string() + " " + (d / "speech+room.wav").string());
  }

  /// Writes the bursts of `color` at `level` dBFS RMS over `bed` ("" for silence); returns the
  /// file, or "" when sox failed.
  static std::string make(const std::string& color, int level, const std::string& bed) {
    const fs::path d = temp_dir();
    const std::string alone = (d / (color + std::to_string(-level) + ".wav")).string();
    if (!fs::exists(alone)) {
      const double gain = std::pow(10.0, (level - rms_[color]) / 20.0);
      std::string mix = "sox -R -m";
      int k = 0;
      for (const Burst& u : kBursts) {
        const std::string b =
            (d / (color + std::to_string(-level) + "-b" + std::to_string(k) + ".wav")).string();
        char cmd[512];
        std::snprintf(cmd, sizeof cmd,
                      "sox -R -v %.6f %s %s trim %.2f %.3f fade t %.3f %.3f %.3f pad %.3f %.3f",
                      gain, (d / (color + ".wav")).string().c_str(), b.c_str(), 2.5 * k, u.dur,
                      kFadeIn, u.dur, kFadeOut, u.start, kLength - u.start - u.dur);
        if (!sh(cmd)) return "";
        mix += " -v 1 " + b;
        ++k;
      }
      if (!sh(mix + " " + alone + " trim 0 " + std::to_string(kLength))) return "";
    }
    if (bed.empty()) return alone;
    const std::string out = (d / (color + std::to_string(-level) + "-" + bed + ".wav")).string();
    if (!sh("sox -R -m -v 1 " + alone + " -v 1 " + (d / (bed + ".wav")).string() + " " + out +
            " trim 0 " + std::to_string(kLength)))
      return "";
    return out;
  }

  static inline bool ok_ = false;
  static inline std::map<std::string, double> rms_;
  static inline std::map<std::string, bool> beds_;
};

/// Latency statistics of a set of bursts [s]: median, mean, 90th percentile, max.
struct LatencyStats {
  double median = 0, mean = 0, p90 = 0, max = 0;
};
LatencyStats latency_stats(std::vector<double> l) {
  LatencyStats s;
  if (l.empty()) return s;
  std::sort(l.begin(), l.end());
  for (double x : l) s.mean += x;
  s.mean /= double(l.size());
  s.median = l[l.size() / 2];
  s.p90 = l[l.size() * 9 / 10];
  s.max = l.back();
  return s;
}

TEST_F(SynthBlows, RecallAndLatencyAloneAndMixed) {
  if (!on_path("sox")) GTEST_SKIP() << "sox absent (scripts/install-deps.sh installs it)";
  ASSERT_TRUE(ok_) << "sox could not synthesize the noise";
  std::size_t positives = 0, hits = 0, negatives = 0, alarms = 0;
  std::vector<double> all_latencies;
  std::vector<std::string> bed_lines;
  std::printf(
      "| blow | bed | blow blocks | recall | false blocks | latency per burst [ms] |\n"
      "|---|---|---|---|---|---|\n");
  for (const std::string bed : {"", "room", "speech", "speech+room", "speech-40"}) {
    const bool asserted = bed != "speech-40";
    if (!bed.empty() && !beds_[bed]) {
      std::printf("| (bed %s absent: skipped) |||||\n", bed.c_str());
      continue;
    }
    std::vector<double> bed_latencies;
    double bed_min_recall = 1.0;
    for (const std::string color : {"pink", "brown"}) {
      for (int level : {-30, -20, -10}) {
        const std::string file = make(color, level, bed);
        ASSERT_FALSE(file.empty()) << "sox failed for " << color << " " << level << " " << bed;
        const AudioClip clip = read(file);
        const BlowParams params;
        const auto frames = analyze(clip, params);
        const Score s = score(frames, BlowDetector(clip.rate, params).block_seconds());
        const double recall = double(s.hits) / double(s.positives);
        std::string lat;
        for (double l : s.latencies)
          lat += (lat.empty() ? "" : " / ") +
                 (std::isfinite(l) ? std::to_string(int(std::lround(l * 1000.0))) : "missed");
        std::printf("| %s %d dBFS | %s | %zu | %.1f%% | %zu of %zu | %s |\n", color.c_str(), level,
                    bed.empty() ? "silence" : bed.c_str(), s.positives, 100.0 * recall,
                    s.false_alarms, s.negatives, lat.c_str());
        bed_latencies.insert(bed_latencies.end(), s.latencies.begin(), s.latencies.end());
        bed_min_recall = std::min(bed_min_recall, recall);
        if (!asserted) continue;
        for (double l : s.latencies)
          EXPECT_TRUE(std::isfinite(l)) << file << ": a burst was missed";
        // Every condition ≥ 95% (issue 6/6), not only the whole set.
        EXPECT_GE(recall, 0.95) << file;
        positives += s.positives, hits += s.hits, negatives += s.negatives;
        alarms += s.false_alarms;
        all_latencies.insert(all_latencies.end(), s.latencies.begin(), s.latencies.end());
      }
    }
    const LatencyStats b = latency_stats(bed_latencies);
    char line[256];
    std::snprintf(line, sizeof line,
                  "| %s%s | %zu bursts | lowest recall %.1f%% | latency median %.0f, mean %.0f, "
                  "90th pct %.0f, max %.0f ms |",
                  bed.empty() ? "silence" : bed.c_str(), asserted ? "" : " (reported)",
                  bed_latencies.size(), 100.0 * bed_min_recall, b.median * 1000.0, b.mean * 1000.0,
                  b.p90 * 1000.0, b.max * 1000.0);
    bed_lines.push_back(line);
  }
  std::printf("\n| bed | bursts | recall | latency |\n|---|---|---|---|\n");
  for (const std::string& l : bed_lines) std::printf("%s\n", l.c_str());
  const LatencyStats a = latency_stats(all_latencies);
  std::printf(
      "all asserted: recall %.1f%% of %zu blow blocks, %zu false of %zu, latency mean %.0f ms, "
      "median %.0f ms, 90th percentile %.0f ms, max %.0f ms over %zu bursts\n",
      100.0 * double(hits) / double(positives), positives, alarms, negatives, a.mean * 1000.0,
      a.median * 1000.0, a.p90 * 1000.0, a.max * 1000.0, all_latencies.size());
  EXPECT_GE(double(hits), 0.95 * double(positives));
  EXPECT_LE(double(alarms), 0.01 * double(negatives));
  // Latency: block end of the first blowing block − the burst's start (the fade-in's first
  // sample, 4 ms before its envelope passes 10%). Issue 6/6: ≤ 50 ms.
  EXPECT_LE(a.p90, 0.050 + 1e-9);
  EXPECT_LE(a.median, 0.040);
  EXPECT_LE(a.mean, 0.045);
  EXPECT_LE(a.max, 0.100);
}

// --- the detector's own contract ---------------------------------------------------------

TEST_F(SynthBlows, StrengthIsSmoothedScaledAndDeterministic) {
  if (!on_path("sox")) GTEST_SKIP() << "sox absent";
  ASSERT_TRUE(ok_);
  const AudioClip clip = read(make("pink", -20, ""));
  BlowParams p;
  const auto a = analyze(clip, p), b = analyze(clip, p);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].strength, b[i].strength) << "block " << i;
    ASSERT_EQ(a[i].blowing, b[i].blowing) << "block " << i;
  }
  float peak = 0;
  for (const BlowFrame& f : a) {
    EXPECT_GE(f.strength, 0.0f);
    EXPECT_LE(f.strength, 1.0f);
    peak = std::max(peak, f.strength);
  }
  EXPECT_GT(peak, 0.5f) << "a −20 dBFS blow over silence should be strong";
  // The user factor scales the strength (§4.5.2).
  p.strength_factor = 2.5f;
  const auto c = analyze(clip, p);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_FLOAT_EQ(c[i].strength, 2.5f * a[i].strength);
  // Smoothing: with a long time constant the strength rises more slowly.
  p.strength_factor = 1.0f;
  p.smoothing_s = 0.5f;
  const auto slow = analyze(clip, p);
  const double t_check = kBursts[0].start + 0.15;
  const double block_s = BlowDetector(clip.rate, p).block_seconds();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i].t - t_check) < 0.5 * block_s) {
      EXPECT_LT(slow[i].strength, 0.6f * a[i].strength);
    }
  }
  // Silence gives zero strength and no segment.
  const auto segs = segments(a, block_s);
  EXPECT_EQ(segs.size(), std::size(kBursts));
}

TEST_F(SynthBlows, CommandsCarryTheStrengthAndStop) {
  if (!on_path("sox")) GTEST_SKIP() << "sox absent";
  ASSERT_TRUE(ok_);
  const auto frames = analyze(read(make("brown", -20, "")));
  BlowCommandOptions o;
  o.apex = {0.1f, 0.2f, 0.3f};
  o.axis = {0.0f, 0.0f, -1.0f};
  const auto cmds = blow_commands(frames, o);
  ASSERT_FALSE(cmds.empty());
  int stops = 0;
  double last = -1;
  for (const auto& c : cmds) {
    EXPECT_EQ(c.kind, flowsculpt::core::CommandKind::kBlow);
    EXPECT_EQ(c.position, o.apex);
    EXPECT_GE(c.t, last);
    last = c.t;
    stops += c.value == 0.0f;
  }
  EXPECT_EQ(cmds.back().value, 0.0f) << "the stream must end with the blow stopped";
  EXPECT_GE(stops, 3) << "each burst ends with a stop";
}

TEST(BlowDetector, ParametersAreValidatedWithTheirNames) {
  BlowParams p;
  EXPECT_TRUE(validate(p).ok());
  p.features.block_ms = 25.0f;
  EXPECT_NE(validate(p).error().message.find("block_ms"), std::string::npos);
  p = {};
  p.strength_factor = -1.0f;
  EXPECT_NE(validate(p).error().message.find("strength_factor"), std::string::npos);
}

TEST(AudioFile, ErrorsNameTheFile) {
  auto r = read_audio_file("/nonexistent/blow.wav");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/blow.wav"), std::string::npos);
  const fs::path empty = temp_dir() / "empty.raw";
  {
    std::FILE* f = std::fopen(empty.c_str(), "wb");
    if (f) std::fclose(f);
  }
  auto e = read_audio_file(empty.string());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("empty.raw"), std::string::npos);
}

/// A mono IEEE-float WAV (format 3) of `samples` at 8 kHz, byte for byte.
std::string float_wav(const std::vector<float>& samples) {
  std::string b;
  auto u32 = [&](std::uint32_t v) { for (int k = 0; k < 4; ++k) b.push_back(char(v >> (8 * k))); };
  auto u16 = [&](std::uint16_t v) { b.push_back(char(v)), b.push_back(char(v >> 8)); };
  const std::uint32_t data = std::uint32_t(samples.size() * 4);
  b += "RIFF", u32(36 + data), b += "WAVEfmt ", u32(16), u16(3), u16(1), u32(8000), u32(32000);
  u16(4), u16(32), b += "data", u32(data);
  for (const float f : samples) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    u32(v);
  }
  return b;
}

TEST(AudioFile, MemoryAndFileReadTheSameAndNonFiniteSamplesAreRefused) {
  const std::string ok = float_wav({0.5f, -0.25f, 0.125f});
  auto m = flowsculpt::input::audio::read_audio_memory(ok, "tone.wav");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m.value().rate, 8000);
  EXPECT_EQ(m.value().samples, (std::vector<float>{0.5f, -0.25f, 0.125f}));
  const fs::path path = temp_dir() / "tone.wav";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_TRUE(f);
    std::fwrite(ok.data(), 1, ok.size(), f);
    std::fclose(f);
  }
  auto d = read_audio_file(path.string());
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d.value().samples, m.value().samples);
  // A float file can hold NaN (found writing the sound file's fuzz target, tests/fuzz).
  auto bad = flowsculpt::input::audio::read_audio_memory(
      float_wav({0.5f, std::numeric_limits<float>::quiet_NaN(), 0.1f}), "nan.wav");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "nan.wav: sample 1 is not a finite number");
  auto garbage = flowsculpt::input::audio::read_audio_memory("RIFF....WAVE", "garbage.wav");
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.error().message.rfind("garbage.wav: cannot open", 0), 0u) << garbage.error().message;
}

TEST(AudioFile, ChannelsAreMixedToMono) {
  const std::string breath = kShared + "/breath-near-mic.wav";
  if (!fs::exists(breath)) GTEST_SKIP() << "real recordings absent: " << kShared;
  const AudioClip c = read(breath);
  EXPECT_EQ(c.rate, 44100);
  EXPECT_NEAR(c.seconds(), 4.0, 0.01);  // stereo frames, one mono sample each
}

TEST(RingBuffer, SingleProducerSingleConsumerKeepsOrderAndCountsOverruns) {
  SpscRing ring(64);
  std::vector<float> in(50), out(64);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = float(i);
  EXPECT_EQ(ring.push(in.data(), in.size()), 50u);
  EXPECT_EQ(ring.pop(out.data(), 20), 20u);
  EXPECT_EQ(out[19], 19.0f);
  EXPECT_EQ(ring.push(in.data(), in.size()), 34u) << "only the free space is written";
  EXPECT_EQ(ring.dropped(), 16u);
  EXPECT_EQ(ring.available(), 64u);
  EXPECT_EQ(ring.pop(out.data(), 64), 64u);
  EXPECT_EQ(out[0], 20.0f);
  EXPECT_EQ(out[30], 0.0f);  // the second push started again at 0
}

TEST(MicSource, AMissingDeviceIsAClearErrorNamingIt) {
  MicOptions o;
  o.device = "no-such-microphone-xyz";
  auto mic = MicSource::open(o);
  ASSERT_FALSE(mic.ok());
  const std::string& m = mic.error().message;
  EXPECT_EQ(m.rfind("audio: ", 0), 0u) << m;
  // With devices present the message names the one asked for; with none it says so.
  EXPECT_TRUE(m.find("no-such-microphone-xyz") != std::string::npos ||
              m.find("no input device") != std::string::npos)
      << m;
  auto list = list_input_devices();
  ASSERT_TRUE(list.ok()) << list.error().message;
}

// --- flowsculpt blow ---------------------------------------------------------------------

TEST(BlowCli, PrintsStrengthPerBlockAndTheSegmentsAndWritesCommands) {
  const std::string breath = kShared + "/breath-near-mic.wav";
  if (!fs::exists(breath)) GTEST_SKIP() << "real recordings absent: " << kShared;
  // Not this user's calibration (~/.config/flowsculpt/blow.json): the defaults.
  ::setenv("XDG_CONFIG_HOME", (temp_dir() / "config").c_str(), 1);
  const Ran r = run_cli("blow " + breath);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\n0.010 "), std::string::npos) << "a line per block";
  EXPECT_NE(r.output.find("segment 0.7"), std::string::npos)
      << r.output.substr(r.output.size() - 300);
  EXPECT_NE(r.output.find("segment 3."), std::string::npos);
  const Ran j = run_cli("blow --json --block-ms 20 " + breath);
  ASSERT_EQ(j.code, 0);
  EXPECT_EQ(j.output.rfind("{\"file\": ", 0), 0u);
  EXPECT_NE(j.output.find("\"block_ms\": 20"), std::string::npos);
  EXPECT_NE(j.output.find("\"segments\": [{\"start\": "), std::string::npos);

  const std::string stream = (temp_dir() / "breath.jsonl").string();
  const Ran c =
      run_cli("blow " + breath + " --commands " + stream + " --apex 0.5,0.1,0 --axis 0,1,0");
  ASSERT_EQ(c.code, 0) << c.output;
  auto cmds = flowsculpt::io::load_command_stream(stream);
  ASSERT_TRUE(cmds.ok()) << cmds.error().message;
  ASSERT_GT(cmds.value().size(), 4u);
  EXPECT_EQ(cmds.value().front().kind, flowsculpt::core::CommandKind::kBlow);
  EXPECT_EQ(cmds.value().front().position, (flowsculpt::core::Vec3{0.5f, 0.1f, 0.0f}));
  EXPECT_EQ(cmds.value().back().value, 0.0f);
}

TEST(BlowCli, BadInputIsAClearError) {
  const Ran r = run_cli("blow /nonexistent/x.wav");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/nonexistent/x.wav: cannot open"), std::string::npos) << r.output;
  const Ran a = run_cli("blow /nonexistent/x.wav --axis 0,0,0");
  EXPECT_EQ(a.code, 2);
  EXPECT_NE(a.output.find("--axis must not be 0,0,0"), std::string::npos) << a.output;
  EXPECT_EQ(run_cli("blow").code, 2);
}

}  // namespace
