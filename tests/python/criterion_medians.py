"""Prints the medians criterion measured for one benchmark group (from
target/criterion/<group>/<bench>/new/estimates.json, or for a bench outside any group
target/criterion/<bench>/new/estimates.json) as a markdown table, with each
one's ratio to BASELINE (a bench of the group) or, without one, each "<x> via FMI" to
its "<x> direct".

Usage: python3 tests/python/criterion_medians.py GROUP [BASELINE]
"""

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2] / "target" / "criterion"


def fmt(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.3f} µs"
    return f"{ns:.1f} ns"


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    group = sys.argv[1]
    baseline = sys.argv[2] if len(sys.argv) == 3 else None
    medians = {}
    # A bench outside any group has its results right under its own name.
    for estimates in sorted((ROOT / group).glob("new/estimates.json")) + sorted(
        (ROOT / group).glob("*/new/estimates.json")
    ):
        info = json.loads((estimates.parent / "benchmark.json").read_text())
        bench = info["function_id"] or info["group_id"]
        medians[bench] = json.loads(estimates.read_text())["median"]["point_estimate"]
    if not medians:
        sys.exit(f"no criterion results for group {group!r} under {ROOT}")
    print(f"| {group} | median | ratio |")
    print("|---|---|---|")
    for bench, ns in medians.items():
        if baseline is not None:
            ratio = f"{ns / medians[baseline]:.2f} × {baseline}"
        elif bench.endswith(" via FMI") and bench.replace(" via FMI", " direct") in medians:
            ratio = f"{ns / medians[bench.replace(' via FMI', ' direct')]:.2f} × direct"
        else:
            ratio = "–"
        print(f"| {bench} | {fmt(ns)} | {ratio} |")


if __name__ == "__main__":
    main()
