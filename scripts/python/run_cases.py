"""The main job: every load case × method through fmpy (the Gauss–Seidel master over the
packaged FMUs), the side-by-side table with the paper's numbers, a CSV per run, one
figure per case comparing the methods, like the paper's Figures 3–14, and
`report.html` (report.py): all of it in one self-contained page.

Usage: python scripts/python/run_cases.py <out dir>   (scripts/run-cases.sh does it all)
"""

import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import reference  # noqa: E402
import report  # noqa: E402
from crane_master import CASES, METHODS, band, metrics, run_gauss_seidel  # noqa: E402

LABELS = {
    "proposed_eps0.1": "proposed (ϵ = 0.1, as printed)",
    "proposed_eps4": "proposed (ϵ = 4, reproduces t_s)",
    "wu": "Wu et al.",
    "lei": "Lei et al.",
}
COLUMNS = ("t_s", "M_p", "theta_max", "E_ss")
COLORS = dict(zip(METHODS, ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")))


def cell(value, digits):
    return "N/A" if value is None else f"{value:.{digits}f}"


def table_cells(results):
    """(case, method label, [(ours, paper)] per column) of `results[(case, method)]`
    (metrics dicts) and the paper."""
    rows = []
    for (case, method), ours in results.items():
        paper = reference.published(case, method)
        cells = []
        for name, digits in zip(COLUMNS, (2, 2, 2, 3)):
            published = "–" if paper[name] is None and name != "t_s" else cell(paper[name], digits)
            cells.append((cell(ours[name], digits), published))
        rows.append((case, LABELS[method], cells))
    return rows


def format_table(rows):
    """The side-by-side Markdown table of `table_cells`."""
    lines = [
        "| case | method | t_s (s) | paper | M_p (%) | paper | θ_max (°) | paper | E_ss (m) | paper |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for case, label, cells in rows:
        lines.append(f"| {case} | {label} | " + " | ".join(f"{o} | {p}" for o, p in cells) + " |")
    return "\n".join(lines)


def windows(values, n=50):
    """Per window of `n` samples (the last one shorter): its mid index, mean, min and max."""
    values = np.asarray(values, dtype=float)
    mids, mean, lo, hi = [], [], [], []
    for start in range(0, len(values), n):
        w = values[start:start + n]
        w = w[np.isfinite(w)]
        if len(w):
            mids.append(start + (len(w) - 1) // 2)
            mean.append(w.mean())
            lo.append(w.min())
            hi.append(w.max())
    return np.array(mids), np.array(mean), np.array(lo), np.array(hi)


def force_panels(mean_ax, range_ax, runs, case):
    """The force on linear axes, in two panels: per method the 50 ms mean of its samples
    (the transient) and their range in each 50 ms (max − min: the TDE-SMC's step-to-step
    alternation at rest). Both axes fit what follows the first 0.1 s, as the printed
    preset's kick at t = 0 would squash the rest; a peak beyond the scale is named."""
    means, ranges = [], []
    for method in METHODS:
        r = runs[case, method]
        k, mean, lo, hi = windows(r["F"])
        color = COLORS[method]
        mean_ax.plot(r["t"][k], mean, color=color, linewidth=1.1)
        range_ax.plot(r["t"][k], hi - lo, color=color, linewidth=1.1)
        means.append(mean[r["t"][k] >= 0.1])
        ranges.append((hi - lo)[r["t"][k] >= 0.1])
    allmeans = np.concatenate(means)
    low, high = allmeans.min(), allmeans.max()
    pad = 0.1 * (high - low)
    mean_ax.set_ylim(low - pad, high + pad)
    top = np.concatenate(ranges).max()
    range_ax.set_ylim(-0.05 * top, 1.1 * top)
    off = [f"{LABELS[m]}: peak {np.nanmax(np.abs(runs[case, m]['F'])):.0f} N"
           for m in METHODS if np.nanmax(np.abs(runs[case, m]["F"])) > max(abs(low), abs(high)) + pad]
    if off:
        mean_ax.text(0.99, 0.04, "off scale: " + "; ".join(off), transform=mean_ax.transAxes, ha="right",
                     fontsize=7, color="#444444")


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    runs = {}
    total = len(CASES) * len(METHODS)
    for i, (case, method) in enumerate(((c, m) for c in CASES for m in METHODS), start=1):
        start = time.perf_counter()
        r = run_gauss_seidel(case, method)
        runs[case, method] = r
        header = "t,x,v,theta,omega,F_applied,F,x_ref"
        np.savetxt(out / f"{case}_{method}.csv", np.column_stack([r[n] for n in r.dtype.names]),
                   delimiter=",", header=header, comments="", fmt="%.17g")
        print(f"[{i:2}/{total}] {case:12} {LABELS[method]:34} {time.perf_counter() - start:5.2f} s", flush=True)

    rows = table_cells({k: metrics(r["t"], r["x"], r["theta"], band(k[0])) for k, r in runs.items()})
    table = format_table(rows)
    (out / "table.md").write_text(
        "# Load cases through fmpy (Gauss–Seidel master), next to the paper\n\n"
        "Settling band 2 % (5 % disturbed). Gaps are explained in docs/reproduction.md.\n\n" + table + "\n"
    )
    print("\n" + table)

    figures = []
    for case in CASES:
        fig, axes = plt.subplots(4, 1, figsize=(8, 11), sharex=True)
        for method in METHODS:
            r = runs[case, method]
            color = COLORS[method]
            axes[0].plot(r["t"], r["x"], color=color, label=LABELS[method])
            axes[0].plot(r["t"], r["x_ref"], "--", color=color, linewidth=0.8)
            axes[1].plot(r["t"], np.degrees(r["theta"]), color=color)
        force_panels(axes[2], axes[3], runs, case)
        axes[0].set_ylabel("cart position x (m)\n(dashed: reference)")
        axes[1].set_ylabel("swing angle θ (°)")
        axes[2].set_ylabel("force F (N)\n50 ms mean")
        axes[3].set_ylabel("force F (N)\nrange in 50 ms")
        axes[3].set_xlabel("time (s)")
        axes[0].legend(fontsize=8)
        for ax in axes:
            ax.grid(alpha=0.3)
        title = (f"{case}: m = {CASES[case]['m']} kg, L = {CASES[case]['L']} m"
                 + (", friction and drag" if CASES[case]["disturbance"] == 2 else ""))
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(out / f"{case}.png", dpi=110)
        plt.close(fig)
        figures.append((title, out / f"{case}.png"))
    page = report.write(out, rows, figures, sys.argv)
    print(f"\nwrote {out}/table.md, {len(runs)} CSVs, {len(CASES)} figures and {page}")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out"))
