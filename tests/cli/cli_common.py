"""What the CLI tests share: failing with a message, running capfit with an expected exit code
and message, reading a file's bytes, and a results.json without its wall times. Standard library
only; imported from the tests' own folder (Python puts a script's folder first on sys.path).
"""
import os
import subprocess
import sys

# Runs are independent of a Slurm job the test may itself run in.
ENV = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_ARRAY_")}
INVALID_DATA, USAGE = 6, 2


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def runner(capfit):
    """run(args, expect, env, says): capfit with args must exit `expect`, its stderr saying
    `says` when given; env adds to ENV. Returns the CompletedProcess."""
    def run(args, expect=0, env=None, says=None):
        p = subprocess.run([capfit] + args, capture_output=True, text=True,
                           env=dict(ENV, **(env or {})))
        if p.returncode != expect:
            fail("%s (env %s) exited %d, expected %d\n%s%s"
                 % (args, env, p.returncode, expect, p.stdout, p.stderr))
        if says and says not in p.stderr:
            fail("%s: the message does not say %r:\n%s" % (args, says, p.stderr))
        return p
    return run


def read(path):
    with open(path, "rb") as f:
        return f.read()


def without_wall_times(value):
    """A parsed results.json (or any JSON value) without its "wall_seconds" entries."""
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k != "wall_seconds"}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value
