// `flowsculpt blow --calibrate`: adapts the blow detector's thresholds to a microphone and room
// (input/audio/blow_calibration.hpp) from a sound file with three spans — quiet, a blow, a
// sentence — or from the microphone, guided by time; saves $XDG_CONFIG_HOME/flowsculpt/blow.json
// atomically. `flowsculpt blow` and the studio load it when present (docs/blowing.md).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "input/audio/blow_calibration.hpp"
#include "input/audio/mic_source.hpp"
#include "io/xdg.hpp"

namespace flowsculpt::cli {

namespace {

namespace audio = input::audio;

std::string config_dir() { return io::xdg_app_dir("XDG_CONFIG_HOME", ".config"); }

/// Records the calibration from the microphone, telling the user what to do when.
core::Result<audio::AudioClip> record(const BlowArgs& args, const audio::CalibrationSpans& s) {
  std::mutex m;
  std::vector<float> samples;
  audio::MicOptions o;
  o.device = args.device;
  o.rate = args.rate;
  o.on_samples = [&](std::span<const float> b) {
    std::lock_guard lock(m);
    samples.insert(samples.end(), b.begin(), b.end());
  };
  auto mic = audio::MicSource::open(o);
  if (!mic) return mic.error();
  const int rate = mic.value()->rate();
  const struct {
    double at;
    const char* say;
  } steps[] = {{s.quiet[0], "stay quiet"},
               {s.blow[0], "now blow at the microphone, steadily, for two seconds"},
               {s.speech[0], "now say a sentence, as you would talk while drawing"}};
  std::fprintf(stderr, "flowsculpt blow: calibrating on %s at %d Hz\n",
               mic.value()->device_name().c_str(), rate);
  std::size_t next = 0;
  for (;;) {
    std::size_t have;
    {
      std::lock_guard lock(m);
      have = samples.size();
    }
    const double t = double(have) / double(rate);
    while (next < std::size(steps) && t >= steps[next].at) {
      std::fprintf(stderr, "  %.0f s: %s (until %.0f s)\n", steps[next].at, steps[next].say,
                   next + 1 < std::size(steps) ? steps[next + 1].at : s.speech[1]);
      ++next;
    }
    if (t >= s.speech[1]) break;
    const audio::MicStatus st = mic.value()->status();
    if (st.state == audio::MicState::kFailed) return core::Error{st.message};
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  mic.value().reset();  // stops the worker: `samples` is ours again
  return audio::AudioClip{rate, std::move(samples)};
}

}  // namespace

void apply_blow_calibration(const BlowArgs& args, audio::BlowParams& p) {
  if (args.no_calibration || args.calibrate) return;
  const std::string line = audio::apply_saved_calibration(config_dir(), p);
  if (!line.empty()) std::fprintf(stderr, "flowsculpt blow: %s\n", line.c_str());
}

int run_blow_calibrate(const BlowArgs& args) {
  audio::CalibrationSpans spans;
  const std::pair<const std::string*, double*> given[] = {
      {&args.quiet, spans.quiet}, {&args.blow, spans.blow}, {&args.speech, spans.speech}};
  const char* names[] = {"--quiet", "--blow", "--speech"};
  for (std::size_t k = 0; k < std::size(given); ++k) {
    if (!given[k].first->empty() && !audio::parse_span(*given[k].first, given[k].second)) {
      std::fprintf(stderr, "flowsculpt blow: %s must be START-END in seconds, got \"%s\"\n",
                   names[k], given[k].first->c_str());
      return 2;
    }
  }
  if (args.file.empty() && !args.mic) {
    std::fprintf(stderr, "flowsculpt blow: --calibrate needs a sound FILE or --mic\n");
    return 2;
  }
  const std::string path = audio::calibration_path(config_dir());
  if (path.empty()) {
    std::fprintf(stderr, "flowsculpt blow: neither XDG_CONFIG_HOME nor HOME is set: nowhere to save\n");
    return 1;
  }
  auto clip = args.mic ? record(args, spans) : audio::read_audio_file(args.file, {args.raw_rate, 1});
  if (!clip) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", clip.error().message.c_str());
    return 1;
  }
  if (clip.value().rate < 8000) {
    std::fprintf(stderr, "flowsculpt blow: sample rate %d Hz is below 8000 Hz\n", clip.value().rate);
    return 1;
  }
  auto cal = audio::calibrate(clip.value(), spans);
  if (!cal) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", cal.error().message.c_str());
    return 1;
  }
  const audio::BlowCalibration& c = cal.value();
  std::printf("quiet reads up to %.1f dB over the floor, the blow %.1f dB (median)\n",
              double(c.quiet_snr_db), double(c.blow_snr_db));
  std::printf("thresholds: on %.1f dB, off %.1f dB, full strength %.1f dB (defaults 10, 6, 40)\n",
              double(c.on_snr_db), double(c.off_snr_db), double(c.full_snr_db));
  std::printf("with them: %.0f%% of the blow span blowing, %.1f%% of the sentence\n",
              100.0 * double(c.blow_recall), 100.0 * double(c.speech_blowing));
  if (c.speech_blowing > 0.01f)
    std::printf("warning: the sentence still reads as blowing; speak further from the microphone\n");
  if (auto s = audio::save_calibration(path, c); !s) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", s.error().message.c_str());
    return 1;
  }
  std::printf("saved %s\n", path.c_str());
  return 0;
}

}  // namespace flowsculpt::cli
