#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Ictus and builds it: installs the apt packages (only those missing),
# the npm tools the tests use, then configures and builds into build/. Safe to run again: it only does what is left.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libtorch-dev libopenblas0-pthread            # libtorch; OpenBLAS replaces the slow reference BLAS behind libblas.so.3
  libgloo-dev                                  # the headers of the Gloo that libtorch's c10d uses (data-parallel training)
  juce-modules-source                          # JUCE 7 (plugin)
  libfreetype-dev libfontconfig1-dev libasound2-dev libx11-dev libxext-dev libxrandr-dev libxinerama-dev
  libxcursor-dev libvorbis-dev libogg-dev libflac-dev libpng-dev libjpeg-dev zlib1g-dev   # JUCE's system libraries
  libtinygltf-dev libglm-dev nlohmann-json3-dev libcli11-dev
  libavformat-dev libavcodec-dev libavutil-dev libswresample-dev libswscale-dev libsoxr-dev ffmpeg
  libcairo2-dev                                # the painter (video frames and the editor)
  libfluidsynth-dev fluid-soundfont-gm timgm6mb-soundfont musescore-general-soundfont   # synthetic training data (three GM soundfonts)
  libgtest-dev libgmock-dev libbenchmark-dev xvfb python3-numpy
  chromium                                     # headless, to check the HTML report pages (tests/cli/ReportPageTest.cpp)
  clang                                        # libFuzzer and the sanitizers (tests/fuzz, scripts/sanitize.sh)
  libssl-dev                                   # SHA-256 of model files (engine/api model hash)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm (the glTF validator in the tests): Debian's, unless a node with npm is already installed.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} apt package(s): ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} apt packages present"
fi

if [ -f scripts/npm/package.json ] && [ ! -d scripts/npm/node_modules ]; then
  echo "setup: installing npm test tools (scripts/npm)"
  (cd scripts/npm && npm install --no-audit --no-fund --loglevel=error)
fi

echo "setup: configuring and building (Release) in build/"
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --parallel "$(nproc)"
echo "setup: done"
