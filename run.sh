#!/usr/bin/env bash
# armature's entry point. Each command first sets up a fresh Debian 12 machine (installs the
# missing packages as root), configures and builds in Release on every core, then runs.
#
#   ./run.sh demo   render a human to video, track it, extract its articulated model, score it, draw it
#   ./run.sh test   run the whole test suite (ctest); non-zero exit on any failure
#   ./run.sh test --sanitize   the same, built with AddressSanitizer and UBSan (build-sanitize/)
#   ./run.sh fuzz SECONDS [TARGET...]   run each libFuzzer target (tests/fuzz; all when none are
#                           named) that long, built with clang (build-fuzz/); findings in
#                           build-fuzz/findings/<time of the run>/
#   ./run.sh bench  run the benchmarks; write results/bench.json and results/BENCH.md
#   ./run.sh slurm  bring up a single-node Slurm (slurm-wlm, munge; as root), run a small sweep
#                   as a 4-task array and its merge, and compare with one process's (exit 3:
#                   Slurm could not start here, and why)
#   ./run.sh build  only set up and build
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${ARMATURE_BUILD_DIR:-build}
JOBS=$(nproc)
PACKAGES=(cmake ninja-build g++ pkg-config
          libeigen3-dev libopencv-dev libbox2d-dev libgtest-dev libbenchmark-dev
          nlohmann-json3-dev libcli11-dev libmatio-dev zlib1g-dev python3-matplotlib
          pybind11-dev python3-dev python3-numpy)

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
  local out="$BUILD_DIR/demo" armature="$BUILD_DIR/eval/armature"
  rm -rf "$out" && mkdir -p "$out"
  echo
  echo "== armature synth: a Box2D human (torso, head, arms, legs), 2 px elastic noise, rendered as a video"
  "$armature" synth --scene human --frames 300 --sigma 1 --elastic 2 --seed 7 -o "$out" --render "$out/video"
  echo
  echo "== armature track: KLT tracks of the rendered frames"
  "$armature" track "$out/video/frames" -o "$out/klt.csv"
  "$armature" label "$out/klt.csv" --truth "$out/truth.json" --maps "$out/video/labels" -o "$out/klt_truth.json"
  echo
  echo "== armature extract"
  "$armature" extract "$out/klt.csv" -o "$out/model.json"
  echo
  echo "== armature score (against Box2D's truth, each track labelled by the part under it)"
  "$armature" score "$out/klt_truth.json" "$out/model.json" --text
  echo
  "$armature" overlay "$out/klt.csv" --model "$out/model.json" --truth "$out/klt_truth.json" \
    --images "$out/video/frames" -o "$out/overlay.png" --video "$out/overlay.avi"
  echo
  echo "== the same human from the simulator's own tracks (1 px tracker noise), for comparison"
  "$armature" extract "$out/tracks.csv" -o "$out/model_synth_tracks.json"
  "$armature" score "$out/truth.json" "$out/model_synth_tracks.json" --text
  "$armature" overlay "$out/tracks.csv" --model "$out/model_synth_tracks.json" --truth "$out/truth.json" \
    -o "$out/overlay_synth_tracks.png"
  echo
  echo "outputs: $out/video/ (frames, label maps, video.avi) $out/klt.csv $out/model.json $out/overlay.png $out/overlay.avi $out/overlay_synth_tracks.png"
}

bench() {
  build
  local out="$BUILD_DIR/bench-results"
  mkdir -p "$out"
  echo "== stages_benchmark (a few minutes)"
  # Repetitions interleaved at random: a spell of load on this shared machine then spreads over
  # every benchmark instead of falling on one size, and the ratios compare like with like.
  "$BUILD_DIR/bench/stages_benchmark" --benchmark_min_time=0.1 --benchmark_repetitions=5 \
    --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/stages.json" --benchmark_out_format=json
  echo "== io_benchmark"
  "$BUILD_DIR/bench/io_benchmark" --benchmark_min_time=0.5 --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/io.json" --benchmark_out_format=json
  /usr/bin/python3 bench/bench_report.py results/bench.json results/BENCH.md "$out/stages.json" "$out/io.json"
}

run_tests() {
  if [[ "${1:-}" == "--sanitize" ]]; then
    # A build of its own, with AddressSanitizer and UndefinedBehaviorSanitizer; a report aborts
    # the test that made it, so a clean run is zero reports.
    install_packages
    local dir="${BUILD_DIR}-sanitize"
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARMATURE_SANITIZE=ON >/dev/null
    cmake --build "$dir" -j "$JOBS"
    (cd "$dir" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --output-on-failure -j "$JOBS")
    return
  fi
  build
  (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS")
}

fuzz() {
  local seconds=${1:-}
  if [[ ! "$seconds" =~ ^[1-9][0-9]{0,6}$ ]]; then
    echo "run.sh fuzz: expected SECONDS per target, a whole number from 1 to 9999999, got '${seconds}'" >&2
    exit 2
  fi
  local targets=("${@:2}") t
  if ((${#targets[@]} == 0)); then
    for t in tests/fuzz/corpus/*/; do targets+=("$(basename "$t")"); done
  fi
  for t in "${targets[@]}"; do
    [[ -d "tests/fuzz/corpus/$t" ]] || { echo "run.sh fuzz: no target '$t' (tests/fuzz/corpus/ has one folder per target)" >&2; exit 2; }
  done
  PACKAGES+=(clang libomp-dev)
  install_packages
  local dir="${BUILD_DIR}-fuzz"
  CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DARMATURE_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$dir" -j "$JOBS" --target fuzz_targets
  local found="$dir/findings/$(date -u +%Y%m%d-%H%M%S)"  # this run's, apart from earlier ones
  mkdir -p "$found" "$dir/logs"
  # One target per core at a time. New inputs go to build-fuzz/corpus/<target>, which later runs
  # start from; the committed seeds in tests/fuzz/corpus/<target> are only read.
  local running=0
  for t in "${targets[@]}"; do
    mkdir -p "$dir/corpus/$t"
    echo "== $t: ${seconds} s"
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$dir/tests/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 \
      -print_final_stats=1 -artifact_prefix="$found/${t}-" \
      "$dir/corpus/$t" "tests/fuzz/corpus/$t" >"$dir/logs/$t.log" 2>&1 &
    running=$((running + 1))
    if ((running >= JOBS)); then wait -n || true; running=$((running - 1)); fi
  done
  wait || true
  local failed=0 runs
  echo
  printf '%-16s %14s  %s\n' target executions result
  for t in "${targets[@]}"; do
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/logs/$t.log" | tail -1)
    if grep -q "^Done " "$dir/logs/$t.log" && ! compgen -G "$found/${t}-*" >/dev/null; then
      printf '%-16s %14s  %s\n' "$t" "${runs:-?}" "no finding"
    else
      printf '%-16s %14s  %s\n' "$t" "${runs:-?}" "FINDING: see $dir/logs/$t.log and $found/${t}-*"
      failed=1
    fi
  done
  if ((failed)); then
    echo "run.sh fuzz: findings; each becomes a regression test: copy it into tests/fuzz/corpus/<target>/" >&2
    exit 1
  fi
}

slurm() {
  PACKAGES+=(slurm-wlm munge)
  build
  eval/slurm/single_node.sh "$BUILD_DIR/eval/armature" tests/data/slurm_sweep.json "$BUILD_DIR/slurm" 4
}

case "${1:-}" in
  demo) demo ;;
  slurm) slurm ;;
  test) run_tests "${2:-}" ;;
  fuzz) fuzz "${@:2}" ;;
  bench) bench ;;
  build) build ;;
  *) echo "usage: ./run.sh demo|test [--sanitize]|fuzz SECONDS [TARGET...]|bench|slurm|build" >&2; exit 2 ;;
esac
