#!/usr/bin/env bash
# Coverage of the steady solver over the parameter domain (docs/accuracy.md, "Coverage"): one
# capfit sweep per law over a grid of alpha x a/R x eps (each branch continued in eps with warm
# starts, as users sweep), then a Markdown table of the verdicts per law: steady, no_steady_state
# (a located fold), and each typed failure of the not_converged points, with the mean and largest
# wall time per point. Sharded like the sweep (--jobs, --shard K/N: run every shard, then rerun
# with --summary to count them all).
#   bench/coverage.sh OUT [--laws "sk:1 mr:0 ..."] [--alpha LIST] [--size LIST] [--eps LIST]
#                     [--preset P] [--jobs J] [--shard K/N] [--capfit PATH] [--summary]
# Defaults: the issue-20 grid, laws sk:0.3 sk:1 sk:5 mr:0 mr:0.5 mr:1 es:1 es:3 es:10, alpha
# 0,0.005,0.02,0.04,0.08,0.15, a/R 0.6,0.75,0.9,0.95,1.0, eps 0.002,0.01,0.03,0.1,0.2,0.4,0.6,
# the standard preset.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,12p' "$0" >&2; exit 2; }
out=$1
shift
laws="sk:0.3 sk:1 sk:5 mr:0 mr:0.5 mr:1 es:1 es:3 es:10"
alpha=0,0.005,0.02,0.04,0.08,0.15
size=0.6,0.75,0.9,0.95,1.0
eps=0.002,0.01,0.03,0.1,0.2,0.4,0.6
preset=standard
jobs=2
shard=()
capfit=build/apps/capfit
summary_only=0
while [ $# -gt 0 ]; do
  case $1 in
    --laws) laws=$2; shift 2 ;;
    --alpha) alpha=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --eps) eps=$2; shift 2 ;;
    --preset) preset=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --shard) shard=(--shard "$2"); shift 2 ;;
    --capfit) capfit=$2; shift 2 ;;
    --summary) summary_only=1; shift ;;
    *) echo "coverage.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
if [ "$summary_only" = 0 ]; then
  for spec in $laws; do
    law=${spec%%:*} param=${spec#*:}
    "$capfit" sweep --law "$law" --law-param "$param" --alpha "$alpha" --size "$size" \
      --eps "$eps" --preset "$preset" --jobs "$jobs" "${shard[@]}" --quiet \
      --out "$out/$law-$param" >&2
  done
fi
# Every branch file of every law (and shard) below OUT.
python3 - "$out" <<'PY'
import collections, glob, json, os, sys
root = sys.argv[1]
kinds = ["steady", "fold", "under_resolved", "unstable", "stalled", "out_of_bounds", "singular",
         "non_finite", "time_limit", "work_limit", "stopped", "invalid_input"]
rows = collections.OrderedDict()
for path in sorted(glob.glob(os.path.join(root, "*", "**", "branches", "*.json"), recursive=True)):
    law = os.path.relpath(path, root).split(os.sep)[0]
    r = rows.setdefault(law, {"n": 0, "t": [], "c": collections.Counter(), "pre": [0, 0]})
    for s in json.load(open(path))["rows"]:
        kind = "steady" if s["status"] == "steady" else s["failure"]
        r["n"] += 1
        r["t"].append(s["wall_seconds"])
        r["c"][kind] += 1
        if s["parameters"]["alpha"] >= 0.005:
            r["pre"][0] += 1
            r["pre"][1] += kind in ("steady", "fold")
print("| law | points | " + " | ".join(kinds) + " | steady or fold, alpha >= 0.005 | mean s | max s |")
print("|---|---|" + "---|" * len(kinds) + "---|---|---|")
for law, r in rows.items():
    pre = "%d of %d" % (r["pre"][1], r["pre"][0])
    print("| %s | %d | %s | %s | %.1f | %.1f |" % (
        law, r["n"], " | ".join(str(r["c"][k]) for k in kinds), pre,
        sum(r["t"]) / max(1, len(r["t"])), max(r["t"] or [0])))
PY
