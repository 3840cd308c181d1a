#!/usr/bin/env bash
# Regenerates data/examples/: synthetic capsule folders modelled on the reference experiment
# (Lefebvre & Barthes-Biesel 2007, figures 13-16), written by `capfit synth` with fixed seeds, so
# a rerun reproduces them. Needs a build (./scripts/build.sh); takes a few minutes on 2 cores.
# Digitisation: full outlines of 80 points per side in pixels (100 px per R, rounded to pixel
# centres), Gaussian noise of 0.005 R normal to the curve.
# The eps lists are the paper's flow strengths (figures 13-16); the standard preset refines the
# sharpest parachute among them (Sk a/R = 0.95 at eps = 0.375) to a finer N by itself (docs/model.md,
# adaptive resolution). MR Psi = 0 is given at eps 0.02 and 0.06 instead of 0.06 and 0.24: its
# eps = 0.24 shape is steady at the standard preset (refined to N = 96), but the quick start's fast
# preset (up to N = 48) then cannot start the MR fit, and ranks ES first (data/examples/README.md).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
capfit="$root/build/apps/capfit"
out="$root/data/examples"
mkdir -p "$out"
common=(--alpha 0.03 --outline full --points 80 --pixel-size 0.01 --sigma 0.005)
synth() {  # folder, preset, then the flags particular to it
  local name=$1 preset=$2
  shift 2
  rm -rf "${out:?}/$name"
  "$capfit" synth "${common[@]}" --preset "$preset" --out "$out/$name" --id "$name" "$@" ||
    { echo "make_examples: $name: capfit synth exited with $?" >&2; return 1; }
}
status=0
pids=()
finish() {  # waits for the generations started so far
  for pid in "${pids[@]}"; do wait "$pid" || status=1; done
  pids=()
}
synth sk_c1_a077 standard --law sk --C 1 --size 0.77 --eps 0.012,0.06,0.24,0.375 --seed 1 & pids+=($!)
synth sk_c1_a083 standard --law sk --C 1 --size 0.83 --eps 0.012,0.06,0.24,0.375 --seed 2 --flow Q &
pids+=($!)
finish
synth sk_c1_a095 standard --law sk --C 1 --size 0.95 --eps 0.012,0.06,0.24,0.375 --seed 3 --format wpd-json &
pids+=($!)
synth es_a3_a083 standard --law es --A 3 --size 0.83 --eps 0.06,0.24 --seed 4 --flow Q & pids+=($!)
finish
synth mr_psi0_a083 standard --law mr --psi 0 --size 0.83 --eps 0.02,0.06 --seed 5 || status=1
exit $status
