#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer and UndefinedBehaviorSanitizer (CAPFIT_SANITIZE,
# gcc, RelWithDebInfo, no benchmarks) in build-asan/ and runs the whole CTest suite with every
# report fatal: a memory error, a leak or undefined behaviour aborts the test. The reports are
# written to build-asan/sanitizer-reports/ and any report there fails the run, so that one from
# a test expected to exit non-zero (the CLI's bad-input tests) is not taken for a pass.
#   scripts/sanitize.sh [CTEST ARGS...]   e.g. -R data_tests while iterating
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-asan"

"$root/scripts/install-deps.sh"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCAPFIT_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBUILD_BENCHMARKS=OFF > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" > "$build/build.log" 2>&1 || { tail -50 "$build/build.log"; exit 1; }

reports="$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"
status=0
(cd "$build" && ctest --output-on-failure -j "$(nproc)" "$@") || status=1
if [ -n "$(ls -A "$reports")" ]; then
  status=1
  for report in "$reports"/*; do
    echo "=== sanitizer report $report"
    cat "$report"
  done
fi
exit $status
