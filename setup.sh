#!/usr/bin/env bash
# README command 1: install the Debian packages vpbench needs, build it, and run
# `vpbench demo` on an embedded procedural scene.
#   ./setup.sh            install + build + demo
#   ./setup.sh --no-demo  install + build only (what .ci/run uses)
set -euo pipefail
cd "$(dirname "$0")"
PACKAGES=(build-essential cmake ninja-build ccache git pkg-config zlib1g-dev
  libeigen3-dev libembree-dev libassimp-dev coinor-libipopt-dev
  libnlopt-cxx-dev libnlopt-dev libsuitesparse-dev libompl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libbenchmark-dev libgtest-dev coinor-libcbc-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libstb-dev gnuplot-nox parallel
  libopenblas0-serial libcadical-dev libsqlite3-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
if [[ "${1:-}" != "--no-demo" ]]; then
  ./build/vpbench demo
fi
