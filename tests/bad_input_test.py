#!/usr/bin/env python3
"""Runs every case of the bad-input corpus (tests/data/bad/cases.toml) through the capfit
executable and checks its exit code and error message (docs/reliability.md, "Bad input").

A case passes when capfit exits with the expected code (never by a signal), within the time and
address-space limits below, and its stderr matches the case's regular expression. The cases whose
input is too large to commit are generated in the scratch folder first and removed afterwards.

  tests/bad_input_test.py --capfit build/apps/capfit --work build/tests/bad_input [NAME ...]
"""
import argparse
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "data", "bad")
TIMEOUT_SECONDS = 60           # "no hang": every case is refused long before this
ADDRESS_SPACE = 2 << 30        # "bounded memory": a 100 MB file must not be read into memory
NOT_BUILT = 7                  # apps/exit_codes.h: capfit extract built without OpenCV


def manifest(case):
    return (f'id = "{case}"\nunits = "px"\nflow_direction = "+x"\n\n[tube]\nR = 100\naxis = 120\n\n'
            '[[profile]]\nfile = "frame.csv"\noutline = "full"\neps = 0.05\n')


def write_folder(folder, case, rows, repeat):
    """A capsule folder whose frame.csv is the header and `rows` written `repeat` times."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "capsule.toml"), "w") as f:
        f.write(manifest(case))
    with open(os.path.join(folder, "frame.csv"), "w") as f:
        f.write("x,y\n")
        for _ in range(repeat):
            f.write(rows)


def generate(kind, folder):
    # Points on the circle of radius 80 px about (300, 120): valid but for their number.
    block = "".join(f"{300 + 80 * math.cos(k * 0.01):.4f},{120 - 80 * math.sin(k * 0.01):.4f}\n"
                    for k in range(1000))
    if kind == "big_file":  # 100 MB
        write_folder(folder, kind, block, 100_000_000 // len(block) + 1)
    elif kind == "many_points":  # 50000 points, 0.9 MB: under the size limit, over the point limit
        write_folder(folder, kind, block, 50)
    else:
        raise ValueError(f"unknown generator '{kind}'")


# AddressSanitizer reserves terabytes of shadow address space, so under it (scripts/sanitize.sh
# sets ASAN_OPTIONS) the memory bound is its own resident-size limit instead of RLIMIT_AS.
SANITIZED = "ASAN_OPTIONS" in os.environ


def limit_resources():
    if not SANITIZED:
        resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def case_environment():
    env = dict(os.environ)
    if SANITIZED:
        env["ASAN_OPTIONS"] = env["ASAN_OPTIONS"].rstrip(":") + f":hard_rss_limit_mb={ADDRESS_SPACE >> 20}"
    return env


def run_case(case, capfit, work):
    """Returns None when the case passes, else what went wrong."""
    subs = {"bad": CORPUS, "work": work}
    args = [a.format(**subs) for a in case["args"]]
    try:
        p = subprocess.run([capfit] + args, capture_output=True, text=True, errors="replace",
                           timeout=TIMEOUT_SECONDS, preexec_fn=limit_resources,
                           env=case_environment())
    except subprocess.TimeoutExpired:
        return f"no answer within {TIMEOUT_SECONDS} s (a hang?)"
    if args[0] == "extract" and p.returncode == NOT_BUILT and "built without OpenCV" in p.stderr:
        return None  # a build without image support refuses every image so, and that is right
    problems = []
    if p.returncode < 0:
        problems.append(f"killed by signal {-p.returncode} (a crash?)")
    elif p.returncode != case["exit"]:
        problems.append(f"exit code {p.returncode}, expected {case['exit']}")
    if not re.search(case["stderr"], p.stderr, re.MULTILINE):
        problems.append(f"stderr does not match /{case['stderr']}/")
    if problems:
        return "; ".join(problems) + "\n    command: capfit " + " ".join(args) + \
            "\n    stderr: " + p.stderr.strip().replace("\n", "\n            ")
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--capfit", required=True, help="the capfit executable")
    parser.add_argument("--work", required=True, help="scratch folder (created, then removed)")
    parser.add_argument("names", nargs="*", help="run only these cases")
    a = parser.parse_args()
    with open(os.path.join(CORPUS, "cases.toml"), "rb") as f:
        cases = tomllib.load(f)["case"]
    if a.names:
        cases = [c for c in cases if c["name"] in a.names]
        if not cases:
            sys.exit("no such case")
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    failed = 0
    try:
        for kind in sorted({c["generate"] for c in cases if "generate" in c}):
            generate(kind, os.path.join(a.work, kind))
        for c in cases:
            why = run_case(c, os.path.abspath(a.capfit), a.work)
            print(f"ok   {c['name']}" if why is None else f"FAIL {c['name']}: {why}")
            failed += why is not None
    finally:
        shutil.rmtree(a.work, ignore_errors=True)
    print(f"{len(cases) - failed} of {len(cases)} bad-input cases passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
