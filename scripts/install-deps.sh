#!/usr/bin/env bash
# Installs every Debian 12 package that flowsculpt's build, tests and programs use.
# Idempotent: re-running it only checks that everything is present.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # core libraries
  libcli11-dev libstb-dev nlohmann-json3-dev
  # the Leap Motion / Ultraleap WebSocket client (src/input/leap_ws): Boost.Beast, header-only
  libboost-dev
  # offscreen OpenGL through EGL on Mesa (llvmpipe when there is no GPU)
  libegl-dev libgl-dev libgles-dev libepoxy-dev libegl-mesa0 libgl1-mesa-dri libgbm1
  # video encoding (H.264 through libavcodec/libx264) and ffprobe for the tests
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev ffmpeg
  # the desktop studio (apps/studio): window, GUI, pen pressure (XInput 2); its tests run it
  # under Xvfb driven by xdotool
  libglfw3-dev libimgui-dev libxi-dev libx11-dev xvfb xdotool
  # packaging (cpack .deb: dpkg-shlibdeps; the desktop entry checked by desktop-file-validate)
  dpkg-dev desktop-file-utils
  # tests (the benchmark is the `flowsculpt bench` subcommand)
  libgtest-dev libgmock-dev
  # test_export imports the OBJ/PLY point exports in Blender 3.4 headless (skipped without it)
  blender
  # blow detection (src/input/audio): microphone, sound files, FFT
  portaudio19-dev libasound2-dev libsndfile1-dev libfftw3-dev
  # fuzzing (the `fuzz` preset, tests/fuzz/run.sh; CI runs each target): clang with libFuzzer
  # and its OpenMP runtime
  clang libclang-rt-dev libomp-dev
  # test_blow: real speech (pocketsphinx test data, alsa-utils' spoken channel names), blows
  # synthesized with sox, speech synthesized with espeak-ng
  pocketsphinx-testdata alsa-utils sox espeak-ng
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
