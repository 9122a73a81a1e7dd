#include "input/audio/mic_source.hpp"

#include <alsa/asoundlib.h>
#include <fcntl.h>
#include <portaudio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>

namespace flowsculpt::input::audio {

namespace {

/// ALSA prints its own diagnostics to stderr while PortAudio probes devices (a dozen lines
/// per missing card: "ALSA lib confmisc.c:855:(parse_card) cannot find card '0'", ...). The
/// user gets one message naming the device from us instead, so ALSA's are dropped.
extern "C" void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

int silence_alsa() {
  snd_lib_error_set_handler(quiet_alsa);
  return 0;
}

/// Pa_Initialize with stderr pointed at /dev/null: its JACK host API lets libjack print
/// "Cannot connect to server socket ... jack server is not running" when no JACK server runs
/// (the usual desktop). Other threads' stderr lines in that moment are lost too; it is short.
PaError quiet_initialize() {
  silence_alsa();
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (saved >= 0 && null >= 0) ::dup2(null, 2);
  const PaError err = Pa_Initialize();
  std::fflush(stderr);
  if (saved >= 0 && null >= 0) ::dup2(saved, 2);
  if (null >= 0) ::close(null);
  if (saved >= 0) ::close(saved);
  return err;
}

/// Pa_Initialize/Pa_Terminate as a scope (PortAudio counts them).
struct PaScope {
  PaError err = quiet_initialize();
  ~PaScope() {
    if (err == paNoError) Pa_Terminate();
  }
  bool ok() const { return err == paNoError; }
};

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<InputDevice> devices() {
  std::vector<InputDevice> out;
  const int n = Pa_GetDeviceCount();
  const PaDeviceIndex def = Pa_GetDefaultInputDevice();
  for (int i = 0; i < n; ++i) {
    const PaDeviceInfo* d = Pa_GetDeviceInfo(i);
    if (!d || d->maxInputChannels <= 0) continue;
    const PaHostApiInfo* api = Pa_GetHostApiInfo(d->hostApi);
    out.push_back({i, std::string(api ? api->name : "?") + ": " + d->name, d->maxInputChannels,
                   d->defaultSampleRate, i == def});
  }
  return out;
}

std::string device_list(const std::vector<InputDevice>& ds) {
  std::string s = std::to_string(ds.size()) + " input devices";
  for (std::size_t k = 0; k < ds.size() && k < 8; ++k)
    s += (k ? ", " : ": ") + std::to_string(ds[k].index) + " \"" + ds[k].name + "\"";
  return s;
}

}  // namespace

struct MicSource::Impl {
  PaScope pa;
  PaStream* stream = nullptr;
  SpscRing* ring = nullptr;
  int channels = 1;

  // The audio callback: mixes to mono on the stack, pushes into the ring. No allocation, no
  // lock, no wait.
  static int callback(const void* input, void*, unsigned long frames,
                      const PaStreamCallbackTimeInfo*, PaStreamCallbackFlags, void* user) {
    auto* self = static_cast<Impl*>(user);
    const auto* in = static_cast<const float*>(input);
    if (!in) return paContinue;
    float mono[256];
    unsigned long done = 0;
    while (done < frames) {
      const unsigned long n = std::min<unsigned long>(256, frames - done);
      for (unsigned long i = 0; i < n; ++i) {
        float s = 0.0f;
        for (int c = 0; c < self->channels; ++c)
          s += in[(done + i) * unsigned(self->channels) + unsigned(c)];
        mono[i] = s / float(self->channels);
      }
      self->ring->push(mono, n);
      done += n;
    }
    return paContinue;
  }

  ~Impl() {
    if (stream) {
      Pa_StopStream(stream);
      Pa_CloseStream(stream);
    }
  }
};

core::Result<std::vector<InputDevice>> list_input_devices() {
  PaScope pa;
  if (!pa.ok())
    return core::Error{std::string("audio: PortAudio cannot start: ") + Pa_GetErrorText(pa.err)};
  return devices();
}

core::Result<std::unique_ptr<MicSource>> MicSource::open(const MicOptions& options) {
  if (auto s = validate(options.params); !s) return s.error();
  std::unique_ptr<MicSource> m(new MicSource());
  m->options_ = options;
  m->factor_.store(options.params.strength_factor);
  m->impl_ = std::make_unique<Impl>();
  Impl& impl = *m->impl_;
  if (!impl.pa.ok())
    return core::Error{std::string("audio: PortAudio cannot start: ") +
                       Pa_GetErrorText(impl.pa.err)};
  const std::vector<InputDevice> ds = devices();
  if (ds.empty())
    return core::Error{"audio: no input device (no microphone found); blowing is off"};
  const InputDevice* chosen = nullptr;
  if (options.device.empty()) {
    for (const auto& d : ds) chosen = d.is_default ? &d : chosen;
    if (!chosen) chosen = &ds.front();
  } else if (std::all_of(options.device.begin(), options.device.end(),
                         [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    const int index = std::stoi(options.device);
    for (const auto& d : ds) chosen = d.index == index ? &d : chosen;
    if (!chosen)
      return core::Error{"audio: no input device with index " + options.device + " (" +
                         device_list(ds) + ")"};
  } else {
    const std::string want = lower(options.device);
    for (const auto& d : ds)
      if (!chosen && lower(d.name).find(want) != std::string::npos) chosen = &d;
    if (!chosen)
      return core::Error{"audio: no input device matches \"" + options.device + "\" (" +
                         device_list(ds) + ")"};
  }
  m->device_name_ = chosen->name;
  const double rate = options.rate > 0 ? double(options.rate) : chosen->default_rate;
  if (rate < 8000.0)
    return core::Error{"audio: " + chosen->name + ": sample rate " + std::to_string(int(rate)) +
                       " Hz is below 8000 Hz"};
  m->rate_ = int(rate);

  PaStreamParameters in{};
  in.device = chosen->index;
  in.sampleFormat = paFloat32;
  in.suggestedLatency = Pa_GetDeviceInfo(chosen->index)->defaultLowInputLatency;
  in.channelCount = 1;
  if (Pa_IsFormatSupported(&in, nullptr, rate) != paFormatIsSupported) {
    in.channelCount = std::min(chosen->channels, 2);
    if (const PaError e = Pa_IsFormatSupported(&in, nullptr, rate); e != paFormatIsSupported)
      return core::Error{"audio: " + chosen->name + ": " + std::to_string(m->rate_) +
                         " Hz is not supported: " + Pa_GetErrorText(e)};
  }
  impl.channels = in.channelCount;
  m->ring_ = std::make_unique<SpscRing>(std::size_t(rate));  // one second
  impl.ring = m->ring_.get();
  if (const PaError e =
          Pa_OpenStream(&impl.stream, &in, nullptr, rate, paFramesPerBufferUnspecified, paClipOff,
                        &Impl::callback, &impl);
      e != paNoError) {
    impl.stream = nullptr;
    return core::Error{"audio: " + chosen->name + ": cannot open: " + Pa_GetErrorText(e)};
  }
  if (const PaError e = Pa_StartStream(impl.stream); e != paNoError)
    return core::Error{"audio: " + chosen->name + ": cannot start: " + Pa_GetErrorText(e)};
  {
    std::lock_guard lock(m->status_mutex_);
    m->state_ = MicState::kRunning;
  }
  m->worker_ = std::thread([p = m.get()] { p->run_worker(); });
  return m;
}

MicSource::~MicSource() {
  stop_.store(true);
  if (worker_.joinable()) worker_.join();
  impl_.reset();  // stops and closes the stream before the ring goes
}

void MicSource::fail(const std::string& why) {
  strength_.store(0.0f);
  for (auto& m : music_) m.store(0.0f);
  blowing_.store(false);
  std::lock_guard lock(status_mutex_);
  state_ = MicState::kFailed;
  message_ = "audio: " + device_name_ + ": " + why + "; blowing is off";
}

MicStatus MicSource::status() const {
  std::lock_guard lock(status_mutex_);
  return {state_, message_, ring_ ? ring_->dropped() : 0, blocks_.load()};
}

void MicSource::run_worker() {
  BlowDetector detector(rate_, options_.params);
  MusicMeter meter;
  const std::size_t b = detector.block_size();
  std::vector<float> block(b);
  std::size_t filled = 0;
  auto last_audio = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    const std::size_t got = ring_->pop(block.data() + filled, b - filled);
    filled += got;
    if (filled == b) {
      detector.set_strength_factor(factor_.load(std::memory_order_relaxed));
      if (options_.on_samples) options_.on_samples(block);
      const BlowFrame f = detector.process(block);
      filled = 0;
      strength_.store(f.strength, std::memory_order_relaxed);
      blowing_.store(f.blowing, std::memory_order_relaxed);
      const MusicLevels& m = meter.update(f.features, float(detector.block_seconds()));
      for (std::size_t k = 0; k < m.size(); ++k) music_[k].store(m[k], std::memory_order_relaxed);
      blocks_.fetch_add(1, std::memory_order_relaxed);
      if (options_.on_frame) options_.on_frame(f);
      last_audio = std::chrono::steady_clock::now();
      continue;
    }
    if (got == 0) {
      // The device went away (unplugged, stopped by the host) or delivers nothing.
      const PaError active = Pa_IsStreamActive(impl_->stream);
      if (active != 1) {
        fail(active < 0 ? std::string("stream error: ") + Pa_GetErrorText(active)
                        : std::string("the stream stopped (device disconnected?)"));
        return;
      }
      if (std::chrono::steady_clock::now() - last_audio > std::chrono::seconds(2)) {
        fail("no audio for 2 s (device disconnected?)");
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  std::lock_guard lock(status_mutex_);
  if (state_ == MicState::kRunning) state_ = MicState::kStopped;
}

}  // namespace flowsculpt::input::audio
