#!/usr/bin/env python3
"""From a video to the fit (issue 24's end-to-end acceptance; docs/images.md, "From a video to a
report"): capfit synth --format video -> capfit extract -> capfit fit recovers the truth.

  extract_fit_test.py CAPFIT WORKDIR

For an Sk capsule (C = 1) and an ES capsule (A = 2), both alpha = 3%, a/R = 0.8, G_s = 0.05 N/m
(synth's --flow Q default, with R = 50 um and mu = 1 Pa s), filmed at three flow rates (eps
0.02, 0.035 and 0.05, below the parachute), capfit synth renders one MJPG video per flow rate
(R = 100 px, blur 1.5 px, image noise 2% of the contrast, 3 frames 20 px apart). capfit extract
measures each video with its pixel size, flow rate and viscosity (one flow condition per run),
the three runs into one capsule folder with --append (the first writes it; the second and third
add runK-frameNNN.csv profiles, each with its own Q, once their tube agrees with the folder's to
0.05 px in R and axis); a run with another pixel size is refused (exit 6, the manifest
unchanged).
capfit fit --preset fast --laws sk,es, with G_s a fit parameter (the manifest gives Q and mu,
not eps), must then meet the issue's tolerances: alpha within 0.5 percentage points of 3%, G_s
within 5% of 0.05 N/m, the generating law ranked first (delta AIC 0, the other law's > 10),
converged. The bounds are the issue's, not the fit's error bars: measured (sigma 0.038 and
0.039 px), Sk alpha 3.053 +- 0.026%, G_s -0.16% +- 0.09%; ES 2.996 +- 0.003%, G_s +0.01% +-
0.02%: 0.06 pp in alpha and 0.2% in G_s at most, about two standard errors, so the bounds leave
an order of magnitude of margin. About 3 minutes in Release (168 to 199 s, 2 shared cores).
Standard library only.
"""
import json
import os
import shutil
import sys
import tomllib

from cli_common import INVALID_DATA, fail, read, runner

CAPFIT, WORK = sys.argv[1], sys.argv[2]
EPS = "0.02,0.035,0.05"
LAWS = "sk,es"
CAPSULES = (("sk", ["--C", "1"]), ("es", ["--A", "2"]))
ALPHA_PP, GS_REL = 0.5, 0.05  # issue 24's tolerances
run = runner(CAPFIT)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
for law, parameter in CAPSULES:
    raw = os.path.join(WORK, law + "-video")
    run(["synth", "--law", law] + parameter +
        ["--alpha", "0.03", "--size", "0.8", "--eps", EPS, "--preset", "fast", "--format",
         "video", "--pixels-per-R", "100", "--blur", "1.5", "--image-noise", "0.02", "--frames",
         "3", "--flow", "Q", "--out", raw])
    with open(os.path.join(raw, "truth.json")) as f:
        truth = json.load(f)
    with open(os.path.join(raw, "images.toml"), "rb") as f:
        images = tomllib.load(f)
    pixel = images["pixel_size"]
    capsule = os.path.join(WORK, law)
    for k, video in enumerate(images["profile"]):
        p = run(["extract", os.path.join(raw, video["file"]),
                 "--pixel-size", "%r %s" % (pixel["value"], pixel["unit"]),
                 "--flow-rate", "%r %s" % (video["Q"]["value"], video["Q"]["unit"]),
                 "--viscosity", "%r %s" % (video["mu"]["value"], video["mu"]["unit"]),
                 "--append", "--out", capsule])
        said = "wrote 3 profiles" if k == 0 else "appended 3 profiles"
        if "one steady shape" not in p.stdout or said not in p.stdout:
            fail("extract of %s:\n%s%s" % (video["file"], p.stdout, p.stderr))
    with open(os.path.join(capsule, "capsule.toml"), "rb") as f:
        manifest = tomllib.load(f)
    flows = [(p["file"], p["Q"]["value"]) for p in manifest["profile"]]
    if len(flows) != 9 or len({q for _, q in flows}) != 3 or len({n for n, _ in flows}) != 9:
        fail("%s: expected 9 profiles at 3 flow rates, found %r" % (capsule, flows))
    if law == "sk":  # another camera's pixel size: refused, the folder left as it was
        before = read(os.path.join(capsule, "capsule.toml"))
        run(["extract", os.path.join(raw, images["profile"][0]["file"]), "--pixel-size",
             "0.6 um", "--eps", "0.02", "--append", "--out", capsule], expect=INVALID_DATA,
            says="pixel_size: the folder's")
        if read(os.path.join(capsule, "capsule.toml")) != before or len(os.listdir(capsule)) != 10:
            fail("%s: changed by a refused --append: %r" % (capsule, os.listdir(capsule)))
    run(["import", capsule])
    out = os.path.join(WORK, "fit-" + law)
    run(["fit", capsule, "--laws", LAWS, "--preset", "fast", "--jobs", "2", "--quiet",
         "--out", out])
    with open(os.path.join(out, "results.json")) as f:
        fits = {x["law"]: x for x in json.load(f)["capsules"][0]["laws"]}
    best = fits[law]
    alpha, gs, gs_true = best["alpha"], best["G_s"], truth["G_s_N_per_m"]
    others = [x["delta_aic"] for name, x in fits.items() if name != law]
    print("%s: alpha %.4f%% (truth %.4f%%), %s %.4f (truth %.4f), G_s %.6f N/m (truth %.6f, "
          "%+.3f%%), delta AIC of the other laws %s, %s"
          % (law, 100 * alpha, 100 * truth["alpha"], best["law_parameter_name"],
             best["law_parameter"], truth["Ks_over_Gs"] if law == "es" else
             (truth["Ks_over_Gs"] - 1) / 2, gs, gs_true, 100 * (gs / gs_true - 1),
             ["%.1f" % d for d in others], best["status"]))
    if best["status"] != "converged":
        fail("%s: the %s fit is %s: %s" % (law, law, best["status"], best["message"]))
    if abs(100 * (alpha - truth["alpha"])) > ALPHA_PP:
        fail("%s: alpha %.4f%%, the truth %.4f%%" % (law, 100 * alpha, 100 * truth["alpha"]))
    if abs(gs / gs_true - 1) > GS_REL:
        fail("%s: G_s %.6g N/m, the truth %.6g" % (law, gs, gs_true))
    if best["delta_aic"] != 0.0 or min(others) <= 10.0:
        fail("%s: the generating law is not first (delta AIC %r, the others' %r)"
             % (law, best["delta_aic"], others))
print("ok")
