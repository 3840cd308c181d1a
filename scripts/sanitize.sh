#!/usr/bin/env bash
# Builds capfit with AddressSanitizer and UndefinedBehaviorSanitizer (CAPFIT_SANITIZE, gcc,
# RelWithDebInfo at -O1 -g1: half the compile time of its -O2 -g, line tables enough for the
# reports' stack traces, the optimisation level the sanitizers' manuals advise) in build-asan/ and runs tests there with every report fatal: a memory error, a
# leak or undefined behaviour aborts the program (SIGABRT), which fails the test even where it is
# expected to exit non-zero (WILL_FAIL: the CLI's bad-input tests), since CTest counts a signal as
# a failure either way (docs/testing.md).
#   scripts/sanitize.sh [CTEST ARGS...]        CI's tier: the labels unit and io, and the smoke
#                                              runs of solve, critical, sweep and fit (label smoke)
#   scripts/sanitize.sh --all [CTEST ARGS...]  the whole suite (about an hour on 2 cores), for
#                                              changes to code that handles memory
#   e.g. scripts/sanitize.sh -R 'ProfileReader|Manifest' while iterating
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-asan"
targets=(--target capfit_tests_unit capfit_tests_io)
select=(-L '^(unit|io|smoke)$')
if [ "${1:-}" = --all ]; then
  shift
  targets=()
  select=()
fi

"$root/scripts/install-deps.sh"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCAPFIT_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" "${targets[@]}" > "$build/build.log" 2>&1 ||
  { tail -50 "$build/build.log"; exit 1; }

asan=detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1
export ASAN_OPTIONS="$asan:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "${select[@]}" "$@"
