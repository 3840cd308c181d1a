#!/usr/bin/env bash
# Installs what is missing (scripts/install-deps.sh), then configures and builds capfit in
# build/ (Release). Safe to rerun: only what changed is rebuilt.
#   scripts/build.sh [BUILD ARGS...]   passed to cmake --build, e.g. --target capfit
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release > "$root/build.configure.log" 2>&1 ||
  { cat "$root/build.configure.log"; exit 1; }
cmake --build "$root/build" -j "$(nproc)" "$@"
