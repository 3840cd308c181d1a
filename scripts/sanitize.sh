#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer and UndefinedBehaviorSanitizer (CAPFIT_SANITIZE,
# gcc, RelWithDebInfo, no benchmarks) in build-asan/ and runs the whole CTest suite with every
# report fatal: a memory error, a leak or undefined behaviour aborts the program (SIGABRT), which
# fails the test even where it is expected to exit non-zero (WILL_FAIL: the CLI's bad-input
# tests), since CTest counts a signal as a failure either way.
#   scripts/sanitize.sh [CTEST ARGS...]   e.g. -R data_tests while iterating
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-asan"

"$root/scripts/install-deps.sh"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCAPFIT_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBUILD_BENCHMARKS=OFF > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" > "$build/build.log" 2>&1 || { tail -50 "$build/build.log"; exit 1; }

asan=detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1
export ASAN_OPTIONS="$asan:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
