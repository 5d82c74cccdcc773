#!/usr/bin/env bash
# Installs the dependencies, builds graindem (warnings are errors) and runs the whole test
# suite; then builds the engine and its tests with AddressSanitizer + UBSan and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache: paths relative to the checkout, so clones in other folders share the cache.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
deploy/install-deps.sh
jobs=$(nproc)

deploy/build.sh build -DGRAINDEM_WERROR=ON
# ctest runs $jobs tests at once, each with OpenMP threads: more threads than cores, where
# spinning OpenMP barriers burn whole time slices waiting for a thread that is not running
# (a two-thread test ran 10× slower on a loaded 2-core machine). Waiting threads sleep instead.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ctest --test-dir build --output-on-failure -j "$jobs"

# Sanitizers: engine and its tests only (no gRPC), optimised so the physics tests stay quick.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINDEM_SANITIZE=ON \
  -DGRAINDEM_ENGINE_ONLY=ON -DGRAINDEM_BUILD_BENCH=OFF -DGRAINDEM_WERROR=ON
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"
