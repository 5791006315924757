#!/usr/bin/env bash
# switchyard's two commands, for a fresh Debian 12 machine (as root):
#   ./run.sh paper   install what is missing, build, reproduce the paper into figures/
#   ./run.sh test    install what is missing, build, run every test (ctest)
# and, for developers:
#   ./run.sh build   install and build only
#   ./run.sh long    the long randomized property runs (ctest label `long`)
#   ./run.sh bench   the benchmark program (Google Benchmark), figures printed
#   ./run.sh fuzz    the loader's libFuzzer target on its corpus for FUZZ_SECONDS (default 60)
# Environment: BUILD_DIR (default build), SWITCHYARD_SANITIZE=ON for an ASan/UBSan build,
# JOBS (default: all cores), EXTRA_CMAKE_ARGS (more -D options).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libboost-dev libcairo2-dev
  libosmesa6-dev libfmt-dev doctest-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libtbb-dev coinor-libclp-dev libbenchmark-dev libgraphviz-dev libmimalloc-dev fonts-dejavu-core python3
  graphviz pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest libsqlite3-dev
  libopenmpi-dev openmpi-bin)
# graphviz: the `dot` program the examples pipe DOT output into; pybind11 .. pytest: the Python
# module and its tests; libsqlite3-dev: the incremental store; Open MPI: distributed graph builds.
# The loader's fuzz target (./run.sh fuzz) needs clang with libFuzzer's runtime.
FUZZ_PACKAGES=(clang libclang-rt-14-dev)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "run.sh: installing missing Debian packages: ${missing[*]}"
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

build() {
  # The Python module is built for Debian's interpreter (which has python3-numpy and
  # python3-matplotlib), not whatever python3 comes first on PATH.
  local python_args=()
  if [ -x /usr/bin/python3 ]; then python_args=(-DPython3_EXECUTABLE=/usr/bin/python3); fi
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-Release} -DSWITCHYARD_WERROR=ON \
    -DSWITCHYARD_SANITIZE=${SWITCHYARD_SANITIZE:-OFF} "${python_args[@]}" ${EXTRA_CMAKE_ARGS:-} >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

cmd=${1:-}
case "$cmd" in
  paper)
    install_missing; build
    "$BUILD_DIR/apps/switchyard/switchyard" paper --out figures "${@:2}"
    ;;
  test)
    install_missing; build
    # Every public header compiles on its own (HEADER_CHECKS=OFF skips it: the CI's sanitizer
    # build, whose headers are the same).
    if [ "${HEADER_CHECKS:-ON}" != OFF ]; then
      cmake --build "$BUILD_DIR" -j "$JOBS" --target switchyard_header_checks
    fi
    ctest --test-dir "$BUILD_DIR" -LE long --output-on-failure -j "$JOBS"
    ;;
  long)
    install_missing; build
    ctest --test-dir "$BUILD_DIR" -L long --output-on-failure -j "$JOBS"
    ;;
  bench)
    install_missing; build
    "$BUILD_DIR/apps/bench/switchyard_bench" "${@:2}"
    ;;
  build)
    install_missing; build
    ;;
  fuzz)
    install_missing "${FUZZ_PACKAGES[@]}"
    fuzz_dir=${FUZZ_BUILD_DIR:-build-fuzz}
    cmake -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSWITCHYARD_FUZZ=ON \
      -DSWITCHYARD_BUILD_RENDER=OFF -DSWITCHYARD_BUILD_APPS=OFF -DSWITCHYARD_BUILD_TESTS=OFF -DSWITCHYARD_BUILD_BENCH=OFF \
      -DSWITCHYARD_MIMALLOC=OFF -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link" >/dev/null
    cmake --build "$fuzz_dir" -j "$JOBS" --target switchyard_fuzz_load_library
    # The corpus: the examples, every bad input, the regressions the fuzzer found; the fuzzer
    # adds what it finds to a scratch copy, so the checked-in corpus stays as it is.
    corpus="$fuzz_dir/corpus"
    rm -rf "$corpus" && mkdir -p "$corpus"
    cp examples/*.toml tests/apps/bad/*.toml graph/fuzz/regressions/*.toml "$corpus"/
    # Its progress lines go to a log; the last lines are printed, all of it on a failure.
    if ! "$fuzz_dir/graph/switchyard_fuzz_load_library" "$corpus" -max_total_time="${FUZZ_SECONDS:-60}" -max_len=65536 \
      -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$fuzz_dir/" > "$fuzz_dir/fuzz.log" 2>&1; then
      cat "$fuzz_dir/fuzz.log"
      echo "run.sh fuzz: the fuzzer found a failure (inputs in $fuzz_dir/crash-* / leak-* / timeout-*)" >&2
      exit 1
    fi
    tail -n 7 "$fuzz_dir/fuzz.log"
    ;;
  *)
    echo "usage: ./run.sh paper|test|long|bench|build|fuzz" >&2
    exit 2
    ;;
esac
