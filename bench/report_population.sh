#!/bin/bash
# The 200-capsule report (docs/results.md, "report.html"): a synthetic population fitted at the
# fast preset, the size of its report and results files, and the report loaded in headless
# Chromium (install-deps.sh browser).
#   bench/report_population.sh CAPFIT WORK
# 200 capsules: 150 Skalak (C 1) and 50 Evans-Skalak (A 3), alpha ~ N(3%, 0.5%), a/R uniform in
# 0.75..0.9, three flow rates each at eps 0.1, 0.14, 0.18 (parachutes; G_s fitted), noise 0.004 R,
# seeded; fitted with sk and es, --jobs 2. About 30 min on this 2-core machine.
set -euo pipefail
C=$(realpath "$1")
WORK=$2
mkdir -p "$WORK"
python3 - "$WORK/capsules" <<'PY' | xargs -P 2 -L 1 bash -c '"$0" synth --law $1 $2 $3 --alpha $4 \
    --size $5 --eps 0.1,0.14,0.18 --sigma 0.004 --flow Q --preset fast --seed $6 --out $7 \
    > /dev/null 2>&1' "$C"
import random, sys
r = random.Random(2026)
for k in range(200):
    law = "sk" if k < 150 else "es"
    alpha = max(0.005, r.gauss(0.03, 0.005))
    print(law, "--C 1" if law == "sk" else "--A 3", "%.4f" % alpha, "%.3f" % r.uniform(0.75, 0.9),
          k + 1, "%s/c%03d" % (sys.argv[1], k))
PY
start=$(date +%s)
"$C" fit "$WORK/capsules" --laws sk,es --preset fast --jobs 2 --quiet --out "$WORK/fit" \
  > "$WORK/fit.log" || true
echo "fit: $(( $(date +%s) - start )) s; $(ls "$WORK/fit/capsules" | wc -l) capsules"
ls -l "$WORK/fit"/report.html "$WORK/fit"/results.* | awk '{print $5, $9}'
start=$(date +%s%N)
report=$(realpath "$WORK/fit/report.html")
chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$report" 2> /dev/null | grep -c '<details class="capsule"' | sed 's/^/sections in the DOM: /'
echo "chromium --dump-dom: $(( ($(date +%s%N) - start) / 1000000 )) ms"
