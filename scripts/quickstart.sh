#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job.
# Until the fitter exists (issue 6) the main job is a forward solve: the steady shape of a
# Skalak capsule (C = 1, 3% pre-inflation, a/R = 0.8, eps = 0.06) in the tube, as JSON.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh" > "$root/build.log" 2>&1 || { tail -50 "$root/build.log"; exit 1; }
"$root/build/apps/capfit" solve --law sk --C 1 --alpha 0.03 --size 0.8 --eps 0.06 --json
