#!/usr/bin/env bash
# Installs the Debian 12 packages Segue builds, tests and benchmarks with.
# Only what is missing is installed, so a second run costs a few seconds.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libpng-dev libjpeg-dev nlohmann-json3-dev libspdlog-dev libcli11-dev
  libpcl-dev libvtk9-dev libvtk9-qt-dev qtbase5-dev libopenni2-dev
  libcairo2-dev  # figures (plots, bar charts, heatmaps) as PNG and PDF without OpenGL
  libavcodec-dev libavformat-dev libswscale-dev  # MP4 (H.264) videos
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth mesa-utils
  python3 python3-numpy python3-scipy
  libexpat1-dev
  libtinygltf-dev  # glTF 2.0 (.glb) skeleton animations
  libzip-dev  # .npz archives (segue export, similarity and graph write NumPy's format)
  libopenmpi-dev openmpi-bin  # segue corpus across ranks (SEGUE_WITH_MPI, on in the ci preset)
  graphviz  # checks that exported DOT files parse
  poppler-utils  # pdftoppm, pdftotext: the figure tests read written PDFs back
  strace  # the replacement test kills the writer between its system calls
  file  # cpack reads the binaries' types when it makes the Debian package (tests/install)
  clang libclang-rt-14-dev libomp-dev  # libFuzzer targets of the plugin parsers (preset fuzz)
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
