# input/audio: microphone and sound files → blow detection (seed 001 §4.5.2) → blow strength.
# File source (libsndfile), live source (PortAudio), FFT features (FFTW, single precision).
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
# ALSA only to silence its stderr diagnostics while PortAudio probes (mic_source.cpp).
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
find_package(Threads REQUIRED)

add_library(flowsculpt_audio STATIC audio_file.cpp features.cpp noise_floor.cpp blow_detector.cpp blow_calibration.cpp
            mic_source.cpp blow_commands.cpp music_levels.cpp)
target_link_libraries(flowsculpt_audio PUBLIC flowsculpt_core
                      PRIVATE PkgConfig::SNDFILE PkgConfig::PORTAUDIO PkgConfig::FFTW3F PkgConfig::ALSA
                      Threads::Threads)
