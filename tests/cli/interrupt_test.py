#!/usr/bin/env python3
"""Interrupted work (docs/reliability.md): capfit fit and capfit sweep killed part-way, then rerun.

  interrupt_test.py CAPFIT WORKDIR fit-kill|sweep-kill|fit-sigint|sweep-sigint|sweep-sigterm[-jobs2]

*-kill: an uninterrupted reference run, then a run killed with SIGKILL as soon as its first
finished item (OUT/capsules/<id>.json, OUT/branches/<k>.json) exists, then a rerun. The items
finished before the kill must be reused, not recomputed (their state files keep content and
mtime, the rerun's log says so), no temporary file may be left, and the final outputs must equal
the reference's: results.csv, sweep.csv and sweep.h5 byte for byte; results.json and the state
files after removing the `wall_seconds` fields (durations, which differ from run to run; they
are also why results.h5 is not compared).
*-sigint, *-sigterm: SIGINT (SIGTERM) once the first item exists: exit code 130, and what was
finished is written and valid (the output lists exactly the items whose state files exist).
*-jobs2: the same with --jobs 2 (two items in progress at once, which may finish out of order;
for fit, two laws per capsule, nh and mr, each a task of its own).
Standard library only.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

from cli_common import ENV, fail, read, runner, without_wall_times

CAPFIT, WORK, MODE = sys.argv[1], sys.argv[2], sys.argv[3]
FIT_ARGS = ["--laws", "nh", "--preset", "fast"]  # one free parameter: about 3 s per capsule
SWEEP_ARGS = ["sweep", "--law", "sk", "--alpha", "0.02,0.03,0.04", "--size", "0.8",
              "--eps", "0.01,0.02,0.03", "--preset", "fast"]

run = runner(CAPFIT)


def capsules():
    """Three small synthetic capsule folders (nh, two profiles at small eps, 30 points)."""
    root = os.path.join(WORK, "capsules")
    for k, alpha in enumerate(["0.02", "0.03", "0.04"]):
        run(["synth", "--law", "nh", "--alpha", alpha, "--size", "0.8", "--eps", "0.01,0.02",
             "--sigma", "0.003", "--pixel-size", "0.01", "--points", "30", "--preset", "fast",
             "--seed", str(k + 1), "--out", os.path.join(root, "c%d" % k)])
    return root


def command(kind, out):
    if kind == "fit":
        return ["fit", capsules_root] + FIT_ARGS + JOBS + ["--out", out]
    return SWEEP_ARGS + JOBS + ["--out", out]


def state_dir(kind, out):
    return os.path.join(out, "capsules" if kind == "fit" else "branches")


def states(kind, out):
    d = state_dir(kind, out)
    if not os.path.isdir(d):
        return {}
    found = {}
    for name in sorted(os.listdir(d)):
        if name.endswith(".json"):
            path = os.path.join(d, name)
            with open(path, "rb") as f:
                found[name] = (os.stat(path).st_mtime_ns, f.read())
    return found


def start_and_signal(kind, out, sig):
    """Starts the command, sends sig once the first state file exists; returns (process, states
    at that moment)."""
    p = subprocess.Popen([CAPFIT] + command(kind, out), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=ENV)
    deadline = time.time() + 600
    while not states(kind, out):
        if p.poll() is not None:
            fail("the run ended (exit %d) before its first item was finished:\n%s"
                 % (p.returncode, p.communicate()[1]))
        if time.time() > deadline:
            p.kill()
            fail("no item finished within 600 s")
        time.sleep(0.01)
    time.sleep(0.05)  # let it start writing the aggregate files: the kill should hit mid-run
    before = states(kind, out)
    p.send_signal(sig)
    stdout, stderr = p.communicate()
    p.stdout_text, p.stderr_text = stdout, stderr
    return p, before


def temporaries(out, kind):
    left = []
    for d in (out, state_dir(kind, out)):
        left += [os.path.join(d, n) for n in os.listdir(d) if ".tmp" in n]
    return left


def compare_outputs(kind, out, ref):
    # results.h5 holds the fits' durations too (wall_seconds attributes), so it is not compared.
    files = ["results.csv"] if kind == "fit" else ["sweep.csv", "sweep.h5"]
    for name in files:
        if read(os.path.join(out, name)) != read(os.path.join(ref, name)):
            fail("%s differs from the uninterrupted run's" % name)
    if kind == "fit":
        a = without_wall_times(json.loads(read(os.path.join(out, "results.json"))))
        b = without_wall_times(json.loads(read(os.path.join(ref, "results.json"))))
        if a != b:
            fail("results.json differs from the uninterrupted run's (wall_seconds removed)")
    mine = states(kind, out)
    for name, (_, content) in states(kind, ref).items():
        if name not in mine:
            fail("state file %s missing after the rerun" % name)
        if without_wall_times(json.loads(mine[name][1])) != without_wall_times(json.loads(content)):
            fail("state file %s differs from the uninterrupted run's (wall_seconds removed)" % name)


def kill_test(kind):
    ref, out = os.path.join(WORK, "reference"), os.path.join(WORK, "killed")
    run(command(kind, ref))
    total = len(states(kind, ref))
    p, _ = start_and_signal(kind, out, signal.SIGKILL)
    if p.returncode != -signal.SIGKILL:
        fail("the run was not killed part-way (exit %d)" % p.returncode)
    # What was finished when it died (another item may have finished while the signal was sent).
    before = states(kind, out)
    if len(before) >= total:
        fail("every item was finished before the kill; nothing to resume")
    rerun = run(command(kind, out))
    after = states(kind, out)
    for name, (mtime, content) in before.items():
        if after.get(name) != (mtime, content):
            fail("%s, finished before the kill, was rewritten by the rerun" % name)
    reused = rerun.stderr.count("already done" if kind == "fit" else "reused")
    if reused != len(before):
        fail("the rerun's log reports %d items reused, expected %d:\n%s"
             % (reused, len(before), rerun.stderr))
    left = temporaries(out, kind)
    if left:
        fail("temporary files left: %s" % left)
    compare_outputs(kind, out, ref)
    print("ok: %s killed after %d of %d items; the rerun reused them and its outputs equal the "
          "uninterrupted run's" % (kind, len(before), total))


def signal_test(kind, sig):
    out = os.path.join(WORK, "interrupted")
    p, _ = start_and_signal(kind, out, sig)
    if p.returncode != 130:
        fail("exit code %d after %s, expected 130\n%s" % (p.returncode, sig.name, p.stderr_text))
    if "interrupted" not in p.stderr_text:
        fail("no 'interrupted' message:\n" + p.stderr_text)
    finished = states(kind, out)
    if temporaries(out, kind):
        fail("temporary files left: %s" % temporaries(out, kind))
    if kind == "fit":
        j = json.loads(read(os.path.join(out, "results.json")))
        ids = sorted(c["id"] + ".json" for c in j["capsules"])
        if ids != sorted(finished):
            fail("results.json lists %s, the finished state files are %s" % (ids, sorted(finished)))
        rows = read(os.path.join(out, "results.csv")).decode().splitlines()
        laws = len(FIT_ARGS[FIT_ARGS.index("--laws") + 1].split(","))
        if len([r for r in rows if r and not r.startswith("#")]) != 1 + laws * len(finished):
            fail("results.csv does not hold one row per law of each finished capsule")
    else:
        rows = [r for r in read(os.path.join(out, "sweep.csv")).decode().splitlines()
                if r and not r.startswith("#")]
        if len(rows) != 1 + 3 * len(finished):
            fail("sweep.csv has %d rows for %d finished branches" % (len(rows) - 1, len(finished)))
    print("ok: %s stopped by %s with exit 130 after %d finished items, all written"
          % (kind, sig.name, len(finished)))


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
kind, what, *jobs = MODE.split("-")
JOBS = ["--jobs", jobs[0][len("jobs"):]] if jobs else []
if jobs:
    # Two laws, so that a capsule's law fits run on both threads and a capsule is stored only
    # once both are finished; mr is the cheapest second law on these capsules (12.6 s for the
    # three against 22.9 s for sk, measured at the fast preset).
    FIT_ARGS = ["--laws", "nh,mr", "--preset", "fast"]
capsules_root = capsules() if kind == "fit" else None
tests = {"kill": kill_test, "sigint": lambda k: signal_test(k, signal.SIGINT),
         "sigterm": lambda k: signal_test(k, signal.SIGTERM)}
tests[what](kind)
