#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job.
# Until the fitter exists (issue 6) the main job is a forward solve: a free rigid sphere of
# a/R = 0.8 in the tube, printed as JSON.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh" > "$root/build.log" 2>&1 || { tail -50 "$root/build.log"; exit 1; }
"$root/build/apps/capfit" solve --law rigid --size 0.8 --json
