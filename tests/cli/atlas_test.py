#!/usr/bin/env python3
"""Shape atlases (docs/atlas.md): capfit atlas build in 2 shards, capfit merge, capfit fit --atlas.

  atlas_test.py CAPFIT WORKDIR

A 4-branch Skalak atlas (C 1, alpha 0.02 and 0.04, a/R 0.8 and 0.86, eps 0.02, 0.04, 0.06, fast
preset) is built as shards 0 and 1 of 2 and merged; a shard on its own is refused as an atlas
(exit 6, naming capfit merge). A synthetic capsule inside the atlas (alpha 0.027, C 1.3, a/R
0.83, eps 0.02 and 0.06) is fitted with the Skalak law with and without the atlas: with it the
fit must say where the atlas started it, and both fits must converge to the same optimum: alpha
and C within a tenth of their standard errors, the rms within 1e-3 relative (the local stage is
the same exact Ceres fit, from nearby starts; its tolerances, 1e-6 relative in the cost and
1e-5 in the parameters, are far tighter). A capsule of a/R 0.9, outside the atlas, must be
fitted without it, saying so on stdout and in results.json (a 0.01 s limit ends that fit early:
only the message is checked). Standard library only.
"""
import json
import os
import shutil
import subprocess
import sys

CAPFIT, WORK = sys.argv[1], sys.argv[2]
ATLAS = ["atlas", "build", "--law", "sk", "--C", "1", "--alpha", "0.02,0.04", "--size",
         "0.8,0.86", "--eps", "0.02:0.06:0.02", "--preset", "fast", "--quiet"]
FIT = ["fit", "--laws", "sk", "--preset", "fast", "--quiet"]
ENV = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_ARRAY_")}
INVALID_DATA, NOT_CONVERGED = 6, 3


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(args, expect=0, says=None):
    p = subprocess.run([CAPFIT] + args, capture_output=True, text=True, env=ENV)
    if p.returncode != expect:
        fail("%s exited %d, expected %d\n%s%s" % (args, p.returncode, expect, p.stdout, p.stderr))
    if says and says not in p.stdout + p.stderr:
        fail("%s: the output does not say %r:\n%s%s" % (args, says, p.stdout, p.stderr))
    return p


def law_fit(out):
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)["capsules"][0]["laws"][0]


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
atlas = os.path.join(WORK, "atlas")
for k in (0, 1):
    run(ATLAS + ["--shard", "%d/2" % k, "--out", atlas])
inside, outside = os.path.join(WORK, "inside"), os.path.join(WORK, "outside")
for folder, alpha, size in ((inside, "0.027", "0.83"), (outside, "0.03", "0.9")):
    run(["synth", "--law", "sk", "--C", "1.3", "--alpha", alpha, "--size", size, "--eps",
         "0.02,0.06", "--sigma", "0.003", "--pixel-size", "0.01", "--preset", "fast",
         "--out", folder])
run(FIT + [inside, "--atlas", os.path.join(atlas, "shard-0-of-2"), "--out",
           os.path.join(WORK, "refused")], INVALID_DATA, says="capfit merge")
run(["merge", atlas], says="merged 2 shards: 4 branches, 12 points")

run(FIT + [inside, "--out", os.path.join(WORK, "exact")])
run(FIT + [inside, "--atlas", atlas, "--out", os.path.join(WORK, "with-atlas")],
    says="sweep.h5: start at alpha")
exact, fast = law_fit(os.path.join(WORK, "exact")), law_fit(os.path.join(WORK, "with-atlas"))
for key, error in (("alpha", "alpha_error"), ("law_parameter", "law_parameter_error")):
    if not abs(exact[key] - fast[key]) < 0.1 * exact[error]:
        fail("%s: %g with the atlas, %g without (standard error %g)"
             % (key, fast[key], exact[key], exact[error]))
if not abs(exact["rms"] - fast["rms"]) < 1e-3 * exact["rms"]:
    fail("rms: %g with the atlas, %g without" % (fast["rms"], exact["rms"]))

out = os.path.join(WORK, "outside-fit")
run(FIT + [outside, "--atlas", atlas, "--max-seconds", "0.01", "--out", out], NOT_CONVERGED,
    says="outside the atlas's range [0.8, 0.86]; exact global stage")
if "outside the atlas's range" not in law_fit(out)["message"]:
    fail("results.json does not record the fallback: %r" % law_fit(out)["message"])
print("ok: atlas built in 2 shards and merged; the fit with it agrees with the exact fit; "
      "outside it the fit says so and solves exactly")
