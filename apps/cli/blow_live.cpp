// `flowsculpt blow --list-devices` and `flowsculpt blow --mic`: the live microphone through
// input/audio's MicSource (PortAudio); one line per 100 ms with the strength.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "commands.hpp"
#include "input/audio/mic_source.hpp"

namespace flowsculpt::cli {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }
}  // namespace

int run_blow_live(const BlowArgs& args) {
  namespace audio = input::audio;
  if (args.list_devices) {
    auto ds = audio::list_input_devices();
    if (!ds) {
      std::fprintf(stderr, "flowsculpt blow: %s\n", ds.error().message.c_str());
      return 1;
    }
    if (ds.value().empty()) std::printf("no audio input devices\n");
    for (const auto& d : ds.value())
      std::printf("%3d %s%s (%d ch, %.0f Hz)\n", d.index, d.name.c_str(),
                  d.is_default ? " [default]" : "", d.channels, d.default_rate);
    return 0;
  }
  audio::MicOptions o;
  o.device = args.device;
  o.rate = args.rate;
  apply_blow_calibration(args, o.params);
  o.params.features.block_ms = args.block_ms;
  o.params.strength_factor = args.strength;
  o.params.smoothing_s = args.smoothing;
  auto mic = audio::MicSource::open(o);
  if (!mic) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", mic.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr,
               "flowsculpt blow: listening on %s at %d Hz (Ctrl+C stops; the first "
               "second calibrates the noise floor)\n",
               mic.value()->device_name().c_str(), mic.value()->rate());
  std::signal(SIGINT, on_sigint);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_interrupted.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const audio::MicStatus st = mic.value()->status();
    if (st.state == audio::MicState::kFailed) {
      std::fprintf(stderr, "flowsculpt blow: %s\n", st.message.c_str());
      return 1;
    }
    std::printf("%.1f %.4f %d\n", t, double(mic.value()->strength()), int(mic.value()->blowing()));
    std::fflush(stdout);
    if (args.seconds > 0 && t >= args.seconds) break;
  }
  return 0;
}

}  // namespace flowsculpt::cli
