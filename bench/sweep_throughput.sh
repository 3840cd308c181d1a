#!/usr/bin/env bash
# Throughput of capfit sweep per core (docs/scaling.md): one 8-branch sweep (Skalak C = 1, alpha
# 0.02 and 0.04, a/R 0.7 to 0.85, eps 0.01 to 0.04: 32 points, standard preset) run whole with
# each --jobs count given (default 1 and 2), each into a fresh folder. Prints a Markdown table:
# wall time, branches/s and points/s in all and per core (per thread), peak memory (with GNU
# time), and checks that every run wrote the same sweep.csv and sweep.h5.
#   bench/sweep_throughput.sh [CAPFIT [JOBS...]]     (CAPFIT default build/apps/capfit)
set -euo pipefail
capfit=${1:-build/apps/capfit}
[ $# -gt 0 ] && shift
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(1 2)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
grid=(--law sk --alpha 0.02,0.04 --size 0.7,0.75,0.8,0.85 --eps 0.01:0.04:0.01 --preset standard
      --quiet)
branches=8
echo "| --jobs | wall s | branches/s | points/s | branches/s per core | points/s per core | peak RSS (MB) |"
echo "|---|---|---|---|---|---|---|"
for j in "${jobs[@]}"; do
  out="$work/jobs$j"
  timer=()
  [ -x /usr/bin/time ] && timer=(/usr/bin/time -f %M -o "$work/rss")
  start=$(date +%s.%N)
  "${timer[@]}" "$capfit" sweep "${grid[@]}" --jobs "$j" --out "$out" > "$work/log"
  end=$(date +%s.%N)
  points=$(grep -vc '^#' "$out/sweep.csv")
  points=$((points - 1))  # the header
  rss=-
  [ -s "$work/rss" ] && rss=$(awk '{printf "%.0f", $1 / 1024}' "$work/rss")
  awk -v j="$j" -v s="$start" -v e="$end" -v b="$branches" -v p="$points" -v m="$rss" 'BEGIN {
    w = e - s
    printf "| %d | %.1f | %.3f | %.2f | %.3f | %.2f | %s |\n", j, w, b / w, p / w, b / w / j,
           p / w / j, m }'
  if [ "$j" != "${jobs[0]}" ]; then
    cmp -s "$out/sweep.csv" "$work/jobs${jobs[0]}/sweep.csv" &&
      cmp -s "$out/sweep.h5" "$work/jobs${jobs[0]}/sweep.h5" ||
      echo "warning: --jobs $j wrote other files than --jobs ${jobs[0]}" >&2
  fi
done
echo
echo "$(grep -o '^[0-9]* of [0-9]* points steady' "$work/log"); $(nproc) cores, load average" \
     "$(cut -d' ' -f1-3 /proc/loadavg) at the end"
