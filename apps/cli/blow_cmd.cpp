// `flowsculpt blow`: the blow detector (input/audio, docs/blowing.md) on a sound file or the
// live microphone: per-block strength, detected segments, optionally kBlow Commands.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "input/audio/audio_file.hpp"
#include "input/audio/blow_commands.hpp"
#include "input/audio/blow_detector.hpp"
#include "io/command_stream.hpp"

namespace flowsculpt::cli {

namespace {

namespace audio = input::audio;

bool parse_vec3(const std::string& s, core::Vec3& v) {
  float a = 0, b = 0, c = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%f,%f,%f%c", &a, &b, &c, &tail) != 3) return false;
  v = {a, b, c};
  return true;
}

void print_text(const BlowArgs& args, const audio::AudioClip& clip,
                const std::vector<audio::BlowFrame>& frames,
                const std::vector<audio::BlowSegment>& segs, double block_s) {
  std::printf("# flowsculpt blow %s: %d Hz, %.3g s, block %.3g ms, %zu blocks\n", args.file.c_str(),
              clip.rate, clip.seconds(), block_s * 1000.0, frames.size());
  if (args.features)
    std::printf(
        "# t_s strength blow level_db floor_db snr_db flatness local_flatness high_ratio "
        "low_ratio zcr harmonicity pitch_hz change_db\n");
  else
    std::printf("# t_s strength blow\n");
  for (const audio::BlowFrame& f : frames) {
    if (args.features) {
      const audio::BlockFeatures& x = f.features;
      std::printf("%.3f %.4f %d %.2f %.2f %.2f %.4f %.4f %.4f %.4f %.0f %.4f %.1f %.2f\n", f.t,
                  double(f.strength), int(f.blowing), double(x.level_db), double(f.floor_db),
                  double(f.snr_db), double(x.flatness), double(x.local_flatness),
                  double(x.high_ratio), double(x.low_ratio), double(x.zcr), double(x.harmonicity),
                  double(x.pitch_hz), double(x.spectral_change_db));
    } else {
      std::printf("%.3f %.4f %d\n", f.t, double(f.strength), int(f.blowing));
    }
  }
  std::size_t on = 0;
  for (const audio::BlowFrame& f : frames) on += f.blowing;
  for (const audio::BlowSegment& s : segs)
    std::printf("segment %.3f-%.3f s peak %.3f\n", s.start, s.end, double(s.peak_strength));
  std::printf("# %zu segments, %zu of %zu blocks blowing (%.1f%%)\n", segs.size(), on,
              frames.size(), frames.empty() ? 0.0 : 100.0 * double(on) / double(frames.size()));
}

void print_json(const BlowArgs& args, const audio::AudioClip& clip,
                const std::vector<audio::BlowFrame>& frames,
                const std::vector<audio::BlowSegment>& segs, double block_s) {
  std::string file;
  for (char c : args.file) {
    if (c == '"' || c == '\\') file += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) file += c;
  }
  std::printf("{\"file\": \"%s\", \"rate\": %d, \"block_ms\": %.6g, \"blocks\": [", file.c_str(),
              clip.rate, block_s * 1000.0);
  for (std::size_t i = 0; i < frames.size(); ++i)
    std::printf("%s{\"t\": %.4f, \"strength\": %.5f, \"blow\": %s}", i ? ", " : "", frames[i].t,
                double(frames[i].strength), frames[i].blowing ? "true" : "false");
  std::printf("], \"segments\": [");
  for (std::size_t i = 0; i < segs.size(); ++i)
    std::printf("%s{\"start\": %.4f, \"end\": %.4f, \"peak\": %.5f}", i ? ", " : "", segs[i].start,
                segs[i].end, double(segs[i].peak_strength));
  std::printf("]}\n");
}

}  // namespace

int run_blow(const BlowArgs& args) {
  if (args.calibrate) return run_blow_calibrate(args);
  if (args.list_devices || args.mic) return run_blow_live(args);
  if (args.file.empty()) {
    std::fprintf(stderr, "flowsculpt blow: give a sound FILE, --mic or --list-devices\n");
    return 2;
  }
  audio::BlowParams params;
  apply_blow_calibration(args, params);
  params.features.block_ms = args.block_ms;
  if (args.window_ms > 0.0f) params.features.window_ms = args.window_ms;
  params.features.window_ms = std::max(params.features.window_ms, args.block_ms);
  params.strength_factor = args.strength;
  params.smoothing_s = args.smoothing;
  if (auto s = audio::validate(params); !s) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", s.error().message.c_str());
    return 2;
  }
  audio::BlowCommandOptions copt;
  if (!args.apex.empty() && !parse_vec3(args.apex, copt.apex)) {
    std::fprintf(stderr, "flowsculpt blow: --apex must be x,y,z, got \"%s\"\n", args.apex.c_str());
    return 2;
  }
  if (!args.axis.empty() && !parse_vec3(args.axis, copt.axis)) {
    std::fprintf(stderr, "flowsculpt blow: --axis must be x,y,z, got \"%s\"\n", args.axis.c_str());
    return 2;
  }
  if (copt.axis == core::Vec3{}) {
    std::fprintf(stderr, "flowsculpt blow: --axis must not be 0,0,0\n");
    return 2;
  }
  auto clip = audio::read_audio_file(args.file, {args.raw_rate, 1});
  if (!clip) {
    std::fprintf(stderr, "flowsculpt blow: %s\n", clip.error().message.c_str());
    return 1;
  }
  if (clip.value().rate < 8000) {
    std::fprintf(stderr, "flowsculpt blow: %s: sample rate %d Hz is below 8000 Hz\n",
                 args.file.c_str(), clip.value().rate);
    return 1;
  }
  const std::vector<audio::BlowFrame> frames = audio::analyze(clip.value(), params);
  const double block_s = audio::BlowDetector(clip.value().rate, params).block_seconds();
  const std::vector<audio::BlowSegment> segs = audio::segments(frames, block_s);
  if (args.json)
    print_json(args, clip.value(), frames, segs, block_s);
  else
    print_text(args, clip.value(), frames, segs, block_s);
  if (!args.commands.empty()) {
    const std::vector<core::Command> cmds = audio::blow_commands(frames, copt);
    if (auto s = io::save_command_stream(args.commands, cmds); !s) {
      std::fprintf(stderr, "flowsculpt blow: %s\n", s.error().message.c_str());
      return 1;
    }
    std::fprintf(stderr, "flowsculpt blow: wrote %zu blow commands to %s\n", cmds.size(),
                 args.commands.c_str());
  }
  return 0;
}

}  // namespace flowsculpt::cli
