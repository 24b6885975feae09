#!/usr/bin/env bash
# Set-up, build and the two README commands.
#   ./setup.sh demo [args]   install what is missing, build, render the default scene
#   ./setup.sh gui           the same, then ParaView with the plugin and its macros
#   ./setup.sh test          install what is missing, build (with the benchmarks), run every
#                            test through ctest
#   ./setup.sh build         install what is missing and build
# Debian 12 packages only; apt-get runs only when something is missing.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  # compiler and tools
  g++ make cmake libgtest-dev libgmock-dev libbenchmark-dev
  # ParaView 5.11 with its VTK, and what its CMake package looks for
  paraview paraview-dev python3-paraview libglm-dev libopenmpi-dev
  qtbase5-dev qttools5-dev libqt5svg5-dev libutfcpp-dev qtxmlpatterns5-dev-tools
  libqt5opengl5-dev libqt5x11extras5-dev
  libhdf5-dev libexpat1-dev libfreetype-dev libgdal-dev libgl2ps-dev libglew-dev libjpeg-dev
  liblz4-dev liblzma-dev libxml2-dev libnetcdf-dev libpng-dev libtheora-dev libogg-dev
  libtiff-dev zlib1g-dev libdouble-conversion-dev libboost-dev libx11-dev libxt-dev libgl-dev
  libeigen3-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libswresample-dev
  libavdevice-dev
  # rendering without a display, Python tests
  xvfb xauth libgl1-mesa-dri python3-pytest python3-numpy
)

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

build() {
  cmake -S . -B build "$@" >/dev/null
  cmake --build build -j "$(nproc)"
}

PLUGIN=build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so

case "${1:-test}" in
  build)
    install_packages
    build
    ;;
  demo)
    shift || true
    install_packages
    build
    pvpython Docs/examples/default_scene.py --plugin "$PLUGIN" "$@"
    ;;
  test)
    # The benchmarks' smoke tests too (METROPOLIS_BUILD_BENCHMARKS, off for users).
    install_packages
    build -DMETROPOLIS_BUILD_BENCHMARKS=ON
    ctest --test-dir build --output-on-failure -j "$(nproc)"
    ;;
  gui)
    # ParaView with the plugin loaded at start-up and the plugin's macros in the Macros
    # menu (copied into ParaView's user macro folder, as Macros > Import new macro does).
    install_packages
    build
    macros="${XDG_CONFIG_HOME:-$HOME/.config}/ParaView/Macros"
    mkdir -p "$macros"
    cp Plugin/Macros/*.py "$macros/"
    PV_PLUGIN_PATH="$(pwd)/$(dirname "$PLUGIN")" paraview
    ;;
  *)
    echo "usage: $0 demo|test|build|gui" >&2
    exit 2
    ;;
esac
