#!/usr/bin/env python3
"""Sharded sweeps (docs/scaling.md): a sweep run as 4 shards and merged equals the sweep run whole.

  shard_test.py CAPFIT WORKDIR

A 6-branch Skalak grid (2 alpha x 3 a/R, 2 eps each, fast preset) is run whole, then as shards
0..3 of 4 (shard 1 through a Slurm array's SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT, shard 3
with --shard overriding contradictory Slurm variables) and merged with capfit merge. The merged
sweep.csv and sweep.h5 must equal the whole run's byte for byte: every branch is solved by its
own solver from the same start, whichever process or thread runs it, so nothing may differ (the
sweep files hold no durations, and their HDF5 objects carry no timestamps). The same holds for
the whole sweep with --jobs 2 against --jobs 1. capfit merge must refuse (exit 6, nothing
written) a missing shard, a duplicated one, one of another sweep and a mix of shard counts;
malformed shard settings are usage errors (exit 2) naming the flag or variable. Standard library
only.
"""
import os
import shutil
import sys

from cli_common import INVALID_DATA, USAGE, fail, read, runner

CAPFIT, WORK = sys.argv[1], sys.argv[2]
GRID = ["sweep", "--law", "sk", "--alpha", "0.02,0.03", "--size", "0.75,0.8,0.85",
        "--preset", "fast", "--quiet"]
SWEEP = GRID + ["--eps", "0.01,0.02"]
run = runner(CAPFIT)


def same_files(out, ref, what):
    for name in ("sweep.csv", "sweep.h5"):
        if read(os.path.join(out, name)) != read(os.path.join(ref, name)):
            fail("%s: %s differs from the whole run's" % (what, name))


def shard_file(out, k, n=4):
    return os.path.join(out, "shard-%d-of-%d" % (k, n), "sweep.h5")


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
whole, sharded = os.path.join(WORK, "whole"), os.path.join(WORK, "sharded")

# Usage errors, before anything is solved.
bad = SWEEP + ["--out", os.path.join(WORK, "bad")]
run(bad + ["--shard", "4/4"], USAGE, says="--shard '4/4'")
run(bad + ["--shard", "1"], USAGE, says="--shard '1'")
run(bad, USAGE, env={"SLURM_ARRAY_TASK_ID": "1"}, says="SLURM_ARRAY_TASK_COUNT")
run(bad, USAGE, env={"SLURM_ARRAY_TASK_ID": "4", "SLURM_ARRAY_TASK_COUNT": "4"},
    says="SLURM_ARRAY_TASK_ID 4 is not below SLURM_ARRAY_TASK_COUNT 4")
run(bad, USAGE, env={"SLURM_ARRAY_TASK_ID": "x", "SLURM_ARRAY_TASK_COUNT": "4"},
    says="SLURM_ARRAY_TASK_ID 'x'")

run(SWEEP + ["--out", whole])
for k in (0, 2):
    run(SWEEP + ["--out", sharded, "--shard", "%d/4" % k])
run(SWEEP + ["--out", sharded], env={"SLURM_ARRAY_TASK_ID": "1", "SLURM_ARRAY_TASK_COUNT": "4"})
run(SWEEP + ["--out", sharded, "--shard", "3/4"],
    env={"SLURM_ARRAY_TASK_ID": "9", "SLURM_ARRAY_TASK_COUNT": "2"})
if sorted(os.listdir(sharded)) != ["shard-%d-of-4" % k for k in range(4)]:
    fail("the shards wrote %s, expected only their folders shard-K-of-4" % os.listdir(sharded))
rows = [len(read(os.path.join(sharded, "shard-%d-of-4" % k, "sweep.csv")).splitlines()) - 3
        for k in range(4)]
if rows != [4, 4, 2, 2]:  # branches k mod 4 = K of 0..5, two eps each
    fail("the shards hold %s rows, expected [4, 4, 2, 2]" % rows)

# Refusals: nothing is written into the output folder.
refused = os.path.join(WORK, "refused")
shards = [shard_file(sharded, k) for k in range(4)]
run(["merge", refused] + shards[:3], INVALID_DATA, says="shard 3 of 4 missing")
copy = os.path.join(WORK, "copy-of-shard-1.h5")
shutil.copy(shards[1], copy)
run(["merge", refused] + shards + [copy], INVALID_DATA, says="are both shard 1 of 4")
other = os.path.join(WORK, "other")
run(GRID + ["--eps", "0.01", "--out", other, "--shard", "0/4"])
run(["merge", refused, shard_file(other, 0)] + shards[1:], INVALID_DATA, says="from another sweep")
run(["merge", refused, os.path.join(whole, "sweep.h5")] + shards[1:], INVALID_DATA,
    says="is shard 0 of 1")
if os.path.exists(os.path.join(refused, "sweep.h5")):
    fail("a refused merge wrote sweep.h5")

run(["merge", sharded])
same_files(sharded, whole, "4 shards merged")

threads = os.path.join(WORK, "jobs2")
run(SWEEP + ["--out", threads, "--jobs", "2"])
same_files(threads, whole, "--jobs 2")
print("ok: 4 shards merged and --jobs 2 equal the whole sweep byte for byte; missing, duplicated, "
      "foreign and mixed shards refused")
