#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job: the fit of the
# bundled example capsules (data/examples) with the four candidate laws, two at a time. Prints
# the table of best laws and parameters; fit-results/report.html shows the profiles. The fast
# preset keeps it to minutes (docs/results.md, "Speed and accuracy").
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh" > "$root/build.log" 2>&1 || { tail -50 "$root/build.log"; exit 1; }
"$root/build/apps/capfit" fit "$root/data/examples" --jobs 2 --preset fast --out "$root/fit-results"
