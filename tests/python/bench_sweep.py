"""Benchmark of the sweep (scripts/sweep.py) against the batch mode alone, in one run:

1. `crane-batch` alone, one process, N points (a 20 s closed loop with TDE-SMC ϵ = 4,
   payloads spread over 1–40 kg, without disturbance or with the paper's: --disturbance);
2. the same N points through the sweep on a local Dask cluster with 1 worker, then 2;
3. a 10,000-point sweep with one worker per core, timed whole (cluster start, checks,
   results and report included).

Prints the per-point times, the Dask path's overhead over the batch mode (1 worker
against one process), the scaling efficiency from 1 to 2 workers (T1 / (2 T2), run
phases: from submission to the last row, which the sweep prints) and the 10,000-point
wall time.

Usage: .venv/bin/python tests/python/bench_sweep.py [--points N] [--big N]
                                                    [--disturbance none|paper]
(after scripts/package.sh and cargo build --release -p master --bin crane-batch)
"""

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BATCH = ROOT / "target" / "release" / "crane-batch"
FMUS = ROOT / "target" / "fmu"


def spec(name, n, disturbance):
    masses = ", ".join(repr(1.0 + 39.0 * i / max(n - 1, 1)) for i in range(n))
    return f"""name = "{name}"
stop_time = 20.0
step = 1e-3
chunk = 25
[grid]
"plant.m" = [{masses}]
[fixed]
"plant.disturbance" = "{disturbance}"
"controller.epsilon" = 4.0
"""


def sweep(tmp, name, n, workers, disturbance):
    path = Path(tmp) / f"{name}.toml"
    path.write_text(spec(name, n, disturbance))
    start = time.perf_counter()
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "sweep.py"), str(path),
                          "--out", str(Path(tmp) / "out"), "--workers", str(workers),
                          "--batch", str(BATCH), "--fmus", str(FMUS)],
                         capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    ran = float(re.search(r"ran \d+ points in ([\d.]+) s", run.stderr).group(1))
    return wall, ran


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=400)
    ap.add_argument("--big", type=int, default=10_000)
    ap.add_argument("--disturbance", default="none", choices=["none", "paper"],
                    help="the plant's disturbance model (paper: friction and drag, a slower step)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        table = Path(tmp) / "points.csv"
        table.write_text("plant.m,plant.disturbance,controller.epsilon\n" + "".join(
            f"{1.0 + 39.0 * i / (a.points - 1)!r},{a.disturbance},4.0\n"
            for i in range(a.points)))
        start = time.perf_counter()
        subprocess.run([str(BATCH), str(table), str(Path(tmp) / "rows.csv"), "--fmus",
                        str(FMUS)], check=True, capture_output=True)
        alone = time.perf_counter() - start
        _, one = sweep(tmp, "one", a.points, 1, a.disturbance)
        _, two = sweep(tmp, "two", a.points, 2, a.disturbance)
        big_wall, big_ran = (sweep(tmp, "big", a.big, 2, a.disturbance) if a.big
                             else (float("nan"),) * 2)
    n = a.points
    print(f"{n} points of a 20 s closed loop (1 ms steps, disturbance {a.disturbance}), "
          "one run each\n")
    print("| path | time | per point |")
    print("|---|---|---|")
    print(f"| crane-batch alone, one process | {alone:.2f} s | {alone / n * 1e3:.2f} ms |")
    print(f"| sweep, 1 worker (run phase) | {one:.2f} s | {one / n * 1e3:.2f} ms |")
    print(f"| sweep, 2 workers (run phase) | {two:.2f} s | {two / n * 1e3:.2f} ms |")
    if a.big:
        print(f"| sweep of {a.big} points, 2 workers, whole command | {big_wall:.1f} s | "
              f"{big_wall / a.big * 1e3:.2f} ms |")
        print(f"| the same, run phase | {big_ran:.1f} s | {big_ran / a.big * 1e3:.2f} ms |")
    print(f"\nDask path over batch mode alone (1 worker): {one / alone - 1:+.1%}")
    print(f"scaling efficiency 1 → 2 workers: {one / (2 * two):.3f}")


if __name__ == "__main__":
    main()
