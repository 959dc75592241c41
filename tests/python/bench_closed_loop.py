"""Benchmark: one 20 s closed loop (nominal crane, TDE-SMC with ϵ = 4, 1 ms, 20,000
steps) through every master of the project, measured side by side in one run:

- core runner: `crane::runner::run`, no FMI (Rust, `bench-closed-loop core`);
- native master over the two .fmu files (`master::closed_loop_with`, FMUs
  imported once; `bench-closed-loop native`), the same with the import (unpack,
  XML) in every run (`bench-closed-loop native-import`), and one point of the batch
  mode (`bench-closed-loop batch`: instantiate, set the point's values, run, free,
  metrics);
- the fmpy Gauss–Seidel master `crane_master.py` (FMUs extracted in every run);
- fmpy's SSP run of `target/fmu/crane.ssp` (`ssp_run.py`, a Jacobi master).

The rounds interleave the masters so that a change of load on the machine hits them
alike. Each Rust call reports the median of its own repetitions; the table shows the
median over rounds, and every ratio is to the core runner of the same run.

Usage: .venv/bin/python tests/python/bench_closed_loop.py [--rounds N]
(after `scripts/package.sh` and
`cargo build --release -p master --bin bench-closed-loop`)
"""

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

from crane_master import H, STEPS, run_gauss_seidel
from ssp_run import run_ssp

ROOT = Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release" / "bench-closed-loop"
RUST_REPS = 5


def rust(mode):
    out = subprocess.run([str(BIN), mode, "--reps", str(RUST_REPS)], check=True, capture_output=True, text=True)
    return float(out.stdout.strip())


def timed(run):
    start = time.perf_counter()
    run("nominal", "proposed_eps4")
    return time.perf_counter() - start


MASTERS = [
    ("core runner (`crane::runner`, no FMI)", lambda: rust("core")),
    ("native master, FMUs imported once", lambda: rust("native")),
    ("native master, import in every run", lambda: rust("native-import")),
    ("native master, one batch point (`crane-batch`)", lambda: rust("batch")),
    ("fmpy Gauss–Seidel master (`crane_master.py`)", lambda: timed(run_gauss_seidel)),
    ("fmpy SSP run (`ssp_run.py`, `crane.ssp`)", lambda: timed(run_ssp)),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    if not BIN.exists():
        sys.exit(f"{BIN} is missing: cargo build --release -p master --bin bench-closed-loop")
    times = {name: [] for name, _ in MASTERS}
    for _ in range(args.rounds):
        for name, run in MASTERS:
            times[name].append(run())
    medians = {name: statistics.median(t) for name, t in times.items()}
    core = medians[MASTERS[0][0]]
    print(f"20 s closed loop, {STEPS} steps of {H * 1e3:g} ms; median of {args.rounds} rounds "
          f"(Rust rows: each round the median of {RUST_REPS} runs)\n")
    print("| master | median | per step | × core runner |")
    print("|---|---|---|---|")
    for name, median in medians.items():
        print(f"| {name} | {median * 1e3:.1f} ms | {median / STEPS * 1e6:.2f} µs | {median / core:.2f} × |")


if __name__ == "__main__":
    main()
