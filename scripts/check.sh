#!/usr/bin/env bash
# The quick loop for development: builds what the quick tiers need in build/ (Release) and runs
# the tests labelled unit, io and solver (docs/testing.md), under a minute on a 2-core
# machine once build/ is warm. The whole suite, the slow label included, is scripts/test.sh.
#   scripts/check.sh [CTEST ARGS...]   e.g. -R Capsule while iterating
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh" --target capfit_tests_unit capfit_tests_io capfit_tests_solver \
  > "$root/build.log" 2>&1 || { tail -50 "$root/build.log"; exit 1; }
cd "$root/build"
ctest --output-on-failure -j "$(nproc)" -L '^(unit|io|solver)$' "$@"
