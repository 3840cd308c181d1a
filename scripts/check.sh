#!/usr/bin/env bash
# The quick loop for development: builds what the quick tiers need in build/ (Release) and runs
# the tests labelled unit, io and solver (docs/testing.md), under a minute on a 2-core
# machine once build/ is warm. The whole suite, the slow label included, is scripts/test.sh.
#   scripts/check.sh [CTEST ARGS...]   e.g. -R Capsule while iterating
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release > "$root/build.configure.log" 2>&1 ||
  { cat "$root/build.configure.log"; exit 1; }
cmake --build "$root/build" -j "$(nproc)" \
  --target capfit_tests_unit capfit_tests_io capfit_tests_solver > "$root/build.log" 2>&1 ||
  { tail -50 "$root/build.log"; exit 1; }
cd "$root/build"
ctest --output-on-failure -j "$(nproc)" -L '^(unit|io|solver)$' "$@"
