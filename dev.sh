#!/usr/bin/env bash
# The project's two entry points, for a fresh Debian 12 machine, run as root:
#   ./dev.sh run    set everything up, build, run the main job on the embedded default
#   ./dev.sh test   set everything up, build, run every test (ctest, all labels)
# and, for CI and developers:
#   ./dev.sh sanitize   build the unit tests with -fsanitize=address,undefined and run them
#   ./dev.sh hil        only the HIL tests (ctest -L hil): on vcan0, natively or in a QEMU guest
#   ./dev.sh fuzz       build the libFuzzer targets with clang (build-fuzz) and run each for a
#                       bounded time (WTIM_FUZZ_SECONDS, default 20 s each)
#   ./dev.sh python     build, then /usr/bin/python3 with the wtim package importable
#                       (./dev.sh python examples/notebook.py --out notebook_out)
#   ./dev.sh deps       only install the Debian packages
# Running any of them twice is harmless: packages already present are not
# reinstalled, and builds are incremental.
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${WTIM_BUILD_DIR:-build}
JOBS=${WTIM_JOBS:-2}

# Every Debian package the project uses, by part.
PACKAGES=(
  # build and core libraries
  cmake g++ make pkg-config libeigen3-dev libceres-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  # io: SHA-256 of the files a result came from (provenance)
  libssl-dev git
  # node: boost.lockfree for the bounded queues between its threads
  libboost-dev
  # plots
  python3 python3-matplotlib python3-numpy
  # the Python package (python/): pybind11 and the headers for /usr/bin/python3, pandas,
  # pytest for its tests, Dask (distributed) for its batch jobs
  python3-dev pybind11-dev python3-pandas python3-pytest python3-distributed
  # drivers: can-utils for candump-log interoperability tests
  can-utils
  # node: ip(8) for a private network namespace with a multicast route (LCM udpm)
  iproute2
  # lcmtypes: lcm-gen, the library, lcm-logger, and the jar for lcm-spy
  liblcm-dev liblcm-bin liblcm-java default-jdk-headless libjchart2d-java
  # mcu: Cortex-M7 cross build and QEMU
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev qemu-system-arm newlib-source
  # vehicle simulation
  libmujoco-dev
  # model lab: the HTML report's screenshot test
  chromium
  # hil: a real vcan0 in a QEMU guest (hil/vcan_guest.sh fetches Debian's kernel itself)
  qemu-system-x86 busybox-static
  # fuzzing: clang and its libFuzzer runtime (./dev.sh fuzz)
  clang libclang-rt-14-dev
)

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "dev.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# wtim-node publishes on LCM's default udpm, which needs a multicast route.
# Without one (CI machines, containers) it runs in a private network
# namespace that has one, as ../shared/notes/vcan-under-qemu.md describes.
run_node_sim() {
  local node="$BUILD_DIR/bin/wtim-node"
  if ip route get 239.255.76.67 > /dev/null 2>&1; then
    "$node" --sim "$@"
  else
    unshare -rn sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$0" --sim "$@"' "$node" "$@"
  fi
}

configure_and_build() {
  local dir=$1
  shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DWTIM_WERROR=ON "$@"
  cmake --build "$dir" -j"$JOBS"
}

case "${1:-}" in
  deps)
    install_packages
    ;;
  run)
    install_packages
    configure_and_build "$BUILD_DIR"
    echo "== wtim-node --sim: the onboard estimator on the built-in rover (data/node/sim.toml), 40 s"
    mkdir -p out/node
    run_node_sim --duration 40 --estimates-csv out/node/estimates.csv
    /usr/bin/python3 tools/wtim-node/plot_estimates.py --csv out/node/estimates.csv \
      --plant data/plant/rover4_rear_heavy.toml --out out/node/estimates.png
    echo "   plot: out/node/estimates.png"
    echo "== wtim eval on the embedded default (paper Table III soil, Table IV wheel A, W = 64.68 N, s = 0.3, beta = 8 deg)"
    "$BUILD_DIR/bin/wtim" eval --config data/paper/table4_fjs1_wheel_a.toml --load 64.68 --slip 0.3 --slip-angle 8
    echo "== the paper's Section 4.1 and 4.2 curves"
    /usr/bin/python3 tools/paper/reproduce_paper.py --wtim "$BUILD_DIR/bin/wtim" --out out/paper
    echo "== wtim bench"
    "$BUILD_DIR/bin/wtim" bench
    ;;
  test)
    install_packages
    configure_and_build "$BUILD_DIR"
    ctest --test-dir "$BUILD_DIR" -j"$JOBS" --output-on-failure --timeout 1200
    ;;
  sanitize)
    install_packages
    # Assertions on (no NDEBUG), -O1 for speed, line tables for the reports.
    # Not -Werror: GCC 12 under -fsanitize reports false maybe-uninitialized
    # warnings inside libstdc++ (std::regex); the main build keeps -Werror.
    asan_dir="${BUILD_DIR}-asan"
    cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" \
      -DWTIM_SANITIZE=ON -DWTIM_BUILD_BENCH=OFF -DWTIM_WERROR=OFF
    # Only the executables these tests run, as ctest lists them (not the tools,
    # the slow tests, the HIL support): the whole tree under ASan took ~580 s
    # of CI. The check fails if a selected test is still unbuilt, which ctest -L
    # would otherwise leave out without a word.
    selection=(-L unit -LE alloc)
    targets=$(/usr/bin/python3 cmake/ctest_targets.py "$asan_dir" "${selection[@]}")
    mapfile -t targets <<< "$targets"
    cmake --build "$asan_dir" -j"$JOBS" --target "${targets[@]}"
    /usr/bin/python3 cmake/ctest_targets.py "$asan_dir" "${selection[@]}" --check
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$asan_dir" "${selection[@]}" -j"$JOBS" --output-on-failure --timeout 1200
    ;;
  python)
    # The Python package from the build tree: ./dev.sh python [SCRIPT ARGS...]
    # (no arguments: an interactive interpreter with `import wtim` ready).
    install_packages
    configure_and_build "$BUILD_DIR"
    shift
    PYTHONPATH="$PWD/$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}" exec /usr/bin/python3 "$@"
    ;;
  hil)
    install_packages
    configure_and_build "$BUILD_DIR"
    ctest --test-dir "$BUILD_DIR" -L hil --output-on-failure
    ;;
  fuzz)
    install_packages
    # A tree of its own: clang, libFuzzer, ASan + UBSan, only the fuzzers built.
    cmake -S . -B "${BUILD_DIR}-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DWTIM_FUZZ=ON -DWTIM_BUILD_BENCH=OFF
    cmake --build "${BUILD_DIR}-fuzz" -j"$JOBS" --target wtim_fuzzers
    tests/fuzz/run_fuzzers.sh "${BUILD_DIR}-fuzz" "${WTIM_FUZZ_SECONDS:-20}"
    ;;
  *)
    sed -n '2,15p' "$0"
    exit 64
    ;;
esac
