#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run the whole test suite (CTest).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh" > "$root/build.log" 2>&1 || { tail -50 "$root/build.log"; exit 1; }
cd "$root/build"
ctest --output-on-failure -j "$(nproc)"
