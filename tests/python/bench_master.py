"""Benchmark: one 20 s case (nominal, proposed ϵ = 4) through the fmpy Gauss–Seidel
master, median of 5 runs, against the same master loop with the FMU calls stubbed out
(the pure Python overhead), measured side by side in one run.

Usage: .venv/bin/python tests/python/bench_master.py
"""

import statistics
import time

import crane_master
from crane_master import STEPS, run_gauss_seidel


class StubFmu:
    """Answers like FMU2Slave, doing nothing: what remains is the master's own cost."""

    def __init__(self, **_):
        pass

    def instantiate(self):
        pass

    def setupExperiment(self, **_):
        pass

    def enterInitializationMode(self):
        pass

    def exitInitializationMode(self):
        pass

    def setReal(self, vr, values):
        pass

    def setInteger(self, vr, values):
        pass

    def getReal(self, vr):
        return [0.0] * len(vr)

    def doStep(self, **_):
        pass

    def terminate(self):
        pass

    def freeInstance(self):
        pass


def median_time(runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        run_gauss_seidel("nominal", "proposed_eps4")
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    real = median_time()
    crane_master.FMU2Slave, original = StubFmu, crane_master.FMU2Slave
    try:
        stub = median_time()
    finally:
        crane_master.FMU2Slave = original
    print(f"fmpy GS master, 20 s at 1 ms ({STEPS} steps), median of 5:")
    print(f"  with the FMUs:      {real:.3f} s  ({real / STEPS * 1e6:.1f} µs per step)")
    print(f"  FMU calls stubbed:  {stub:.3f} s  ({stub / STEPS * 1e6:.1f} µs per step)")
    print(f"  FMU share of a step: {(real - stub) / STEPS * 1e6:.1f} µs ({(real - stub) / real:.0%})")


if __name__ == "__main__":
    main()
