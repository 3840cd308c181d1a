#!/usr/bin/env bash
# Time to fit one capsule with and without a shape atlas (docs/atlas.md), and the agreement of
# the two results. A synthetic Skalak capsule (C 1.5, alpha 0.035, a/R 0.83, eps 0.02 and 0.06,
# noise 0.003 R, pixel 0.01 R) is fitted with the Skalak law only, fast preset, by each backend
# (ceres, nlopt) without and with an atlas (C 0.5, 1, 2; alpha 0.01 to 0.05; a/R 0.8 and 0.85;
# eps 0.02 to 0.08; fast preset; built once with --jobs 2, its time reported apart). Prints a
# Markdown table: the fit command's wall time (with the critical-capillary route, which the
# atlas does not change), the law fit's own time and evaluations (forward solves per profile),
# the fitted alpha, C and rms, and per backend the differences with and without the atlas.
#   bench/atlas_fit.sh [CAPFIT]     (CAPFIT default build/apps/capfit)
set -euo pipefail
capfit=${1:-build/apps/capfit}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$capfit" synth --law sk --C 1.5 --alpha 0.035 --size 0.83 --eps 0.02,0.06 --sigma 0.003 \
  --pixel-size 0.01 --preset fast --out "$work/capsule" > /dev/null 2>&1
start=$(date +%s.%N)
"$capfit" atlas build --law sk --C 0.5,1,2 --alpha 0.01:0.05:0.01 --size 0.8,0.85 \
  --eps 0.02:0.08:0.02 --preset fast --jobs 2 --quiet --out "$work/atlas" > "$work/atlas.log"
end=$(date +%s.%N)
awk -v s="$start" -v e="$end" 'BEGIN { printf "atlas build: %.1f s (30 branches, 120 shapes, --jobs 2)\n\n", e - s }'
for backend in ceres nlopt; do
  for atlas in no yes; do
    extra=()
    [ "$atlas" = yes ] && extra=(--atlas "$work/atlas")
    start=$(date +%s.%N)
    "$capfit" fit "$work/capsule" --laws sk --preset fast --backend "$backend" --quiet \
      "${extra[@]}" --out "$work/fit-$backend-$atlas" > /dev/null
    end=$(date +%s.%N)
    echo "$backend $atlas $start $end" >> "$work/times"
  done
done
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
rows = {}
for line in open(os.path.join(work, "times")):
    backend, atlas, s, e = line.split()
    with open(os.path.join(work, "fit-%s-%s" % (backend, atlas), "results.json")) as f:
        law = json.load(f)["capsules"][0]["laws"][0]
    rows[backend, atlas] = (float(e) - float(s), law)
print("| backend | atlas | fit wall s | law fit s | evaluations | alpha (%) | C | rms (R) |")
print("|---|---|---|---|---|---|---|---|")
for (backend, atlas), (wall, l) in rows.items():
    print("| %s | %s | %.1f | %.1f | %d | %.3f | %.4f | %.4e |" % (
        backend, atlas, wall, l["wall_seconds"], l["evaluations"], 100 * l["alpha"],
        l["law_parameter"], l["rms"]))
print()
print("| backend | law fit speed-up | d alpha / its std error | d C / its std error | d rms / rms |")
print("|---|---|---|---|---|")
for backend in ("ceres", "nlopt"):
    (_, a), (_, b) = rows[backend, "no"], rows[backend, "yes"]
    print("| %s | %.2f | %.2g | %.2g | %.2g |" % (
        backend, a["wall_seconds"] / b["wall_seconds"], (b["alpha"] - a["alpha"]) / a["alpha_error"],
        (b["law_parameter"] - a["law_parameter"]) / a["law_parameter_error"],
        (b["rms"] - a["rms"]) / a["rms"]))
print()
for backend in ("ceres", "nlopt"):
    print("%s with the atlas: %s" % (backend, rows[backend, "yes"][1]["message"].split(";")[0]))
PY
