#!/usr/bin/env python3
"""Sharded fits (docs/scaling.md): a fit run as 4 shards and merged equals the fit run whole.

  fit_shard_test.py CAPFIT WORKDIR

Five capsule folders, four small synthetic ones (nh, two profiles at small eps, 30 points, fast
preset, fitted with nh alone) and one that cannot be read, are fitted whole, then as shards 0..3
of 4: shard 1 through a Slurm array's SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT, shard 3 with
--shard overriding contradictory Slurm variables. Each fit is the same computation wherever it
runs, so the merged results.csv must equal the whole run's byte for byte and results.json must
equal it apart from the wall times. The merged files must also equal, byte for byte and all five
of them, the files a whole run writes when it resumes from the shards' stored capsules: the
merge writes what the batch writes. capfit merge must refuse (exit 6, nothing written) a missing
shard, a duplicated one, an incomplete one, one of another fit (options), a mix of shard
counts, one whose folders are not its own and a stored fit that is not the one its shard
records. Standard library only.
"""
import json
import os
import shutil
import sys

from cli_common import INVALID_DATA, USAGE, fail, read, runner, without_wall_times

CAPFIT, WORK = sys.argv[1], sys.argv[2]
FIT = ["--laws", "nh", "--preset", "fast", "--quiet"]
FILES = ("results.json", "results.csv", "results-best.csv", "results.h5", "report.html")
run = runner(CAPFIT)


def refused(args, says):
    """capfit merge args must exit 6 naming `says`, and write nothing into its output."""
    out = args[0]
    shutil.rmtree(out, ignore_errors=True)
    run(["merge"] + args, INVALID_DATA, says=says)
    if os.path.exists(os.path.join(out, "results.json")):
        fail("merge %s wrote results.json although it refused" % args)


def edit_record(folder, **changes):
    path = os.path.join(folder, "shard.json")
    with open(path) as f:
        record = json.load(f)
    record.update(changes)
    with open(path, "w") as f:
        json.dump(record, f)


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
caps = os.path.join(WORK, "capsules")
for k, alpha in enumerate(["0.02", "0.03", "0.04", "0.05"]):
    run(["synth", "--law", "nh", "--alpha", alpha, "--size", "0.8", "--eps", "0.01,0.02",
         "--sigma", "0.003", "--pixel-size", "0.01", "--points", "30", "--preset", "fast",
         "--seed", str(k + 1), "--out", os.path.join(caps, "c%d" % k)])
os.makedirs(os.path.join(caps, "c4_bad"))
with open(os.path.join(caps, "c4_bad", "capsule.toml"), "w") as f:
    f.write("id = 'bad'\n[tube\n")  # not TOML: skipped, in the whole run and in its shard

whole, sharded = os.path.join(WORK, "whole"), os.path.join(WORK, "sharded")
run(["fit", caps, "--out", whole] + FIT, INVALID_DATA)
run(["fit", caps, "--out", sharded, "--shard", "4/4"] + FIT, USAGE, says="--shard '4/4'")
run(["fit", caps, "--out", sharded] + FIT, USAGE, env={"SLURM_ARRAY_TASK_ID": "1"},
    says="SLURM_ARRAY_TASK_COUNT")
run(["fit", caps, "--out", sharded, "--shard", "0/4"] + FIT, INVALID_DATA)  # c0 and c4_bad
run(["fit", caps, "--out", sharded] + FIT,
    env={"SLURM_ARRAY_TASK_ID": "1", "SLURM_ARRAY_TASK_COUNT": "4"})
run(["fit", caps, "--out", sharded, "--shard", "2/4"] + FIT)
merged = os.path.join(WORK, "merged")
refused([merged, sharded], "shard 3 of 4 is missing")
run(["fit", caps, "--out", sharded, "--shard", "3/4"] + FIT,
    env={"SLURM_ARRAY_TASK_ID": "0", "SLURM_ARRAY_TASK_COUNT": "2"})
for k in range(4):
    if not os.path.isdir(os.path.join(sharded, "shard-%d-of-4" % k, "capsules")):
        fail("shard %d has no resume state in its own folder" % k)

p = run(["merge", merged, sharded])
if "4 capsules, 1 skipped" not in p.stdout or "c4_bad" not in p.stderr:
    fail("the merge does not report 4 capsules and the skipped folder:\n%s%s"
         % (p.stdout, p.stderr))
if read(os.path.join(merged, "results.csv")) != read(os.path.join(whole, "results.csv")):
    fail("results.csv of the merged shards differs from the whole run's")
with open(os.path.join(merged, "results.json")) as f, \
        open(os.path.join(whole, "results.json")) as g:
    if without_wall_times(json.load(f)) != without_wall_times(json.load(g)):
        fail("results.json of the merged shards differs from the whole run's (wall times apart)")

# A whole run resuming from the shards' stored capsules writes the merge's files, byte for byte.
resumed = os.path.join(WORK, "resumed")
os.makedirs(os.path.join(resumed, "capsules"))
for k in range(4):
    states = os.path.join(sharded, "shard-%d-of-4" % k, "capsules")
    for name in os.listdir(states):
        shutil.copy(os.path.join(states, name), os.path.join(resumed, "capsules"))
p = run(["fit", caps, "--out", resumed] + FIT[:-1], INVALID_DATA)
if p.stderr.count("(already done)") != 4:
    fail("the resumed run refitted capsules:\n" + p.stderr)
for name in FILES:
    if read(os.path.join(merged, name)) != read(os.path.join(resumed, name)):
        fail("%s of the merge differs from the resumed whole run's" % name)

# Refusals: nothing written.
shard1 = os.path.join(sharded, "shard-1-of-4")
refused([merged, sharded, shard1], "shard 1 of 4 twice")
other = os.path.join(WORK, "other")
shutil.copytree(sharded, other)
edit_record(os.path.join(other, "shard-2-of-4"), complete=False)
refused([merged, other], "is incomplete")
edit_record(os.path.join(other, "shard-2-of-4"), complete=True, options_fingerprint="x")
refused([merged, other], "another fit")
shutil.rmtree(other)
shutil.copytree(sharded, other)
edit_record(os.path.join(other, "shard-3-of-4"), shard=1, shards=2)
refused([merged, other], "is shard 1 of 2")
edit_record(os.path.join(other, "shard-3-of-4"), shard=3, shards=4)
with open(os.path.join(other, "shard-2-of-4", "shard.json")) as f:
    entries = json.load(f)["entries"]
edit_record(os.path.join(other, "shard-2-of-4"), entries=[dict(entries[0], folder=1)])
refused([merged, other], "are not those of shard 2 of 4")
edit_record(os.path.join(other, "shard-2-of-4"), entries=[dict(entries[0], fingerprint="x-y")])
refused([merged, other], "not the fit its shard records")
print("ok")
