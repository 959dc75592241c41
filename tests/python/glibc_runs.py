"""The closed loops of scripts/check-old-glibc.sh: the same Gauss–Seidel runs through
crane_master.py on this machine and inside an older userland (Debian 11: glibc 2.31,
Python 3.9, fmpy 0.3.21), then compared signal by signal. Runs on Python 3.9.

Usage: python glibc_runs.py run <out.npz>
       python glibc_runs.py compare <host.npz> <other.npz> [tolerance]
"""

import platform
import sys

import fmpy
import numpy as np

from crane_master import run_gauss_seidel

RUNS = [(case, method) for case in ("nominal", "disturbed") for method in ("proposed_eps4", "wu", "lei")]
SIGNALS = ("x", "v", "theta", "omega", "F_applied", "F", "x_ref")


def run(out):
    arrays = {}
    for case, method in RUNS:
        r = run_gauss_seidel(case, method)
        for name in SIGNALS:
            arrays[f"{case}/{method}/{name}"] = r[name]
    glibc = " ".join(platform.libc_ver())
    arrays["about"] = np.array(f"{glibc}, Python {platform.python_version()}, fmpy {fmpy.__version__}")
    np.savez(out, **arrays)


def compare(host_file, other_file, tolerance=1e-12):
    host, other = np.load(host_file), np.load(other_file)
    print(f"host:  {host['about']}")
    print(f"other: {other['about']}")
    print("| case | method | " + " | ".join(f"max abs diff {s}" for s in SIGNALS) + " |")
    print("|---|---|" + "---|" * len(SIGNALS))
    worst = 0.0
    for case, method in RUNS:
        cells = []
        for name in SIGNALS:
            a, b = host[f"{case}/{method}/{name}"], other[f"{case}/{method}/{name}"]
            if a.shape != b.shape or not np.array_equal(np.isnan(a), np.isnan(b)):
                sys.exit(f"{case} {method} {name}: the runs have different samples")
            d = float(np.nanmax(np.abs(a - b)))
            worst = max(worst, d)
            cells.append(f"{d:.3g}")
        print(f"| {case} | {method} | " + " | ".join(cells) + " |")
    verdict = "bit-identical" if worst == 0 else "equal" if worst <= tolerance else "DIFFERENT"
    print(f"largest difference {worst:.3g} (tolerance {tolerance:g}): {verdict}")
    if worst > tolerance:
        sys.exit(1)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "run":
        run(sys.argv[2])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "compare":
        compare(*sys.argv[2:4], *(float(t) for t in sys.argv[4:]))
    else:
        sys.exit(__doc__)
