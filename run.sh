#!/usr/bin/env bash
# armature's entry point. Each command first sets up a fresh Debian 12 machine (installs the
# missing packages as root), configures and builds in Release on every core, then runs.
#
#   ./run.sh demo   extract the articulated model of the built-in example and say where it is
#   ./run.sh test   run the whole test suite (ctest); non-zero exit on any failure
#   ./run.sh build  only set up and build
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${ARMATURE_BUILD_DIR:-build}
JOBS=$(nproc)
PACKAGES=(cmake ninja-build g++ pkg-config
          libeigen3-dev libopencv-dev libbox2d-dev libgtest-dev libbenchmark-dev
          nlohmann-json3-dev libcli11-dev libmatio-dev)

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]} == 0)) && return 0
  echo "run.sh: installing ${missing[*]}" >&2
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "run.sh: need root (or sudo) to apt-get install ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  install_packages
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

demo() {
  build
  local out="$BUILD_DIR/demo"
  mkdir -p "$out"
  echo
  echo "== armature extract on tests/data/three_link_chain.csv (3 hinged links, 0.5 px noise)"
  "$BUILD_DIR/eval/armature" extract tests/data/three_link_chain.csv -o "$out/model.json"
  echo
  echo "outputs: $out/model.json"
}

run_tests() {
  build
  (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS")
}

case "${1:-}" in
  demo) demo ;;
  test) run_tests ;;
  build) build ;;
  *) echo "usage: ./run.sh demo|test|build" >&2; exit 2 ;;
esac
