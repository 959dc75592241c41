"""The FMUs of another platform against this machine's, through the C host
(master/c-host/host.c) built for each: the 16 closed loops of the paper (4 load cases x 4
methods, crane_master's CASES and METHODS, Gauss-Seidel, 20 s at 1 ms) must give the
same digest of every exchanged value's bits and the same last values; an FMU state
serialized by one platform's libraries at t = 7 s must continue under the other's
exactly as the uninterrupted run, both ways; the panic FMU must return an error and
leave the host running. A thin client: the host does the stepping, this only chooses
the runs and compares what the hosts print.

Usage: python platform_runs.py NAME "HOST..." DIR "OTHER_HOST..." OTHER_DIR WORK
       python platform_runs.py --fmi3 NAME "HOST..." DIR "OTHER_HOST..." OTHER_DIR
  HOST...: the command of this machine's host (e.g. target/c-host/host), DIR its unpacked
  FMUs (fmu_plant/, fmu_controller/, fmu_panic/); OTHER_HOST... and OTHER_DIR the same for
  the platform NAME (e.g. "wine64 host.exe"); WORK a directory for the state files.
  --fmi3: OTHER_DIR holds FMI 3.0 FMUs (fmu_plant/, fmu_controller/), whose own libraries
  (`host run3`) must give the 16 loops of this machine's FMI 2.0 ones bit for bit (the
  states and the panic FMU are FMI 2.0's, checked by the first form).
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

from crane_master import CASES, METHODS
from instructions import assignments

SPLIT = 7000
STATE_RUNS = [("nominal", "proposed_eps4"), ("disturbed", "lei")]


def run(host, build, args, values, command="run"):
    cmd = [*host, command, *args, str(build), *assignments(Path(build), values)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{shlex.join(cmd)} failed:\n{done.stdout}{done.stderr}")
    return done.stdout.strip()


def values_of(case, method):
    return {"fmu_plant": CASES[case], "fmu_controller": METHODS[method]}


def loops(label, host, build, name, other, other_build, command):
    """The 16 loops on both hosts (the other's through `command`), as a table; how many
    differ."""
    failed = 0
    print(f"| case | method | {label} | {name} | |")
    print("|---|---|---|---|---|")
    for case in CASES:
        for method in METHODS:
            values = values_of(case, method)
            a, b = run(host, build, [], values), run(other, other_build, [], values, command)
            same = a == b
            failed += not same
            print(f"| {case} | {method} | `{a.split(' x ')[0]}` | "
                  f"{'the same bits' if same else '`' + b + '`'} | {'ok' if same else 'DIFFERENT'} |")
    return failed


def main(name, host, build, other, other_build, work):
    host, other = shlex.split(host), shlex.split(other)
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    failed = loops("this machine", host, build, name, other, other_build, "run")
    for case, method in STATE_RUNS:
        values = values_of(case, method)
        whole = run(host, build, ["--split", str(SPLIT)], values)
        for (first, first_build, label_a), (second, second_build, label_b) in (
            ((host, build, "this machine"), (other, other_build, name)),
            ((other, other_build, name), (host, build, "this machine")),
        ):
            state = work / f"{case}-{method}-{re.sub(r'[^A-Za-z0-9.-]+', '_', label_a)}.state"
            run(first, first_build, ["--split", str(SPLIT), "--save", str(state)], values)
            resumed = run(second, second_build, ["--split", str(SPLIT), "--load", str(state)], values)
            same = resumed == whole
            failed += not same
            print(f"{case} {method}: saved at step {SPLIT} by {label_a}, continued by {label_b}: "
                  f"{'the uninterrupted run, bit for bit' if same else 'DIFFERENT: ' + resumed}")
    for label, h, b in (("this machine", host, build), (name, other, other_build)):
        done = subprocess.run([*h, "panic", str(b)], capture_output=True, text=True)
        ok = done.returncode == 0 and "the host lives on" in done.stdout
        failed += not ok
        print(f"panic FMU on {label}: {done.stdout.strip() or done.stderr.strip()}")
    total = len(CASES) * len(METHODS) + 2 * len(STATE_RUNS) + 2
    print(f"platform {name}: {total - failed} passed, {failed} failed")
    return 1 if failed else 0


def main3(name, host, build, other, other_build):
    """The 16 loops of this machine's FMI 2.0 FMUs against the FMI 3.0 ones of NAME."""
    host, other = shlex.split(host), shlex.split(other)
    failed = loops("this machine (FMI 2.0)", host, build, name, other, other_build, "run3")
    total = len(CASES) * len(METHODS)
    print(f"platform {name}: {total - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) == 7 and sys.argv[1] == "--fmi3":
        sys.exit(main3(*sys.argv[2:]))
    if len(sys.argv) != 7:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
