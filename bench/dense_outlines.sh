#!/usr/bin/env bash
# Four-law fits of dense, noisy outlines (docs/results.md, "Dense, noisy outlines"): a Skalak
# (C 1), a neo-Hookean and an Evans-Skalak (A 3) capsule, alpha 3%, a/R 0.83, written by capfit
# synth as an edge detector traces them (R = 100 px, 280 points per half: 0.9 px apart; 0.5 px
# of Gaussian noise in x and in y; flow rates given, so G_s is fitted), as full outlines and as
# half outlines, each kind fitted by one `capfit fit --laws sk,nh,es,mr --jobs 2` at the
# standard preset. Prints a Markdown table per kind: every law of every capsule, ranked, with
# dAIC to the best, and the wall time of each batch.
#   bench/dense_outlines.sh [CAPFIT]     (CAPFIT default build/apps/capfit)
set -euo pipefail
capfit=${1:-build/apps/capfit}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dense=(--sigma 0.005 --noise isotropic --points 280 --flow Q --alpha 0.03 --size 0.83)
for kind in full half; do
  "$capfit" synth --law sk --C 1 --eps 0.06,0.15,0.24 "${dense[@]}" --outline "$kind" \
    --out "$work/$kind/sk_dense" > /dev/null
  "$capfit" synth --law nh --eps 0.03,0.06,0.1 "${dense[@]}" --outline "$kind" \
    --out "$work/$kind/nh_dense" > /dev/null
  "$capfit" synth --law es --A 3 --eps 0.06,0.15,0.24 "${dense[@]}" --outline "$kind" \
    --out "$work/$kind/es_dense" > /dev/null
  start=$(date +%s.%N)
  "$capfit" fit "$work/$kind" --laws sk,nh,es,mr --jobs 2 --quiet --out "$work/fit-$kind" > /dev/null
  end=$(date +%s.%N)
  echo "$kind $start $end" >> "$work/times"
done
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
def cell(v, e, scale=1.0, digits=3):
    if v is None: return "-"
    return "%.*g +- %.2g" % (digits, v * scale, (e or 0) * scale)
for line in open(os.path.join(work, "times")):
    kind, s, e = line.split()
    print("%s outlines: %.0f s\n" % (kind, float(e) - float(s)))
    print("| capsule | law | status | alpha (%) | law parameter | G_s (N/m) | rms (R) | points | dAIC |")
    print("|---|---|---|---|---|---|---|---|---|")
    with open(os.path.join(work, "fit-" + kind, "results.json")) as f:
        for c in json.load(f)["capsules"]:
            for l in c["laws"]:
                par = "-" if not l["law_parameter_name"] else "%s %s" % (
                    l["law_parameter_name"], cell(l["law_parameter"], l["law_parameter_error"]))
                daic = "-" if l["delta_aic"] is None else "%.1f" % l["delta_aic"]
                rms = "-" if l["rms"] is None else "%.3g" % l["rms"]
                print("| %s | %s | %s | %s | %s | %s | %s | %d | %s |" % (
                    c["id"], l["law"], l["status"], cell(l["alpha"], l["alpha_error"], 100),
                    par, cell(l["G_s"], l["G_s_error"]), rms, l["points"], daic))
    print()
PY
