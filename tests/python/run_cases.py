"""The main job: every load case × method through fmpy (the Gauss–Seidel master over the
packaged FMUs), the side-by-side table with the paper's numbers, a CSV per run and one
figure per case comparing the methods, like the paper's Figures 3–14.

Usage: python tests/python/run_cases.py <out dir>   (scripts/run-cases.sh does it all)
"""

import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import reference  # noqa: E402
from crane_master import CASES, METHODS, band, metrics, run_gauss_seidel  # noqa: E402

LABELS = {
    "proposed_eps0.1": "proposed (ϵ = 0.1, as printed)",
    "proposed_eps4": "proposed (ϵ = 4, reproduces t_s)",
    "wu": "Wu et al.",
    "lei": "Lei et al.",
}
COLUMNS = ("t_s", "M_p", "theta_max", "E_ss")


def cell(value, digits):
    return "N/A" if value is None else f"{value:.{digits}f}"


def format_table(results):
    """The side-by-side table of `results[(case, method)]` (metrics dicts) and the paper."""
    lines = [
        "| case | method | t_s (s) | paper | M_p (%) | paper | θ_max (°) | paper | E_ss (m) | paper |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for (case, method), ours in results.items():
        paper = reference.published(case, method)
        cells = []
        for name, digits in zip(COLUMNS, (2, 2, 2, 3)):
            published = "–" if paper[name] is None and name != "t_s" else cell(paper[name], digits)
            cells += [cell(ours[name], digits), published]
        lines.append(f"| {case} | {LABELS[method]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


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

    table = format_table({k: metrics(r["t"], r["x"], r["theta"], band(k[0])) for k, r in runs.items()})
    (out / "table.md").write_text(
        "# Load cases through fmpy (Gauss–Seidel master), next to the paper\n\n"
        "Settling band 2 % (5 % disturbed). Gaps are explained in docs/reproduction.md.\n\n" + table + "\n"
    )
    print("\n" + table)

    for case in CASES:
        fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
        for method in METHODS:
            r = runs[case, method]
            (line,) = axes[0].plot(r["t"], r["x"], label=LABELS[method])
            axes[0].plot(r["t"], r["x_ref"], "--", color=line.get_color(), linewidth=0.8)
            axes[1].plot(r["t"], np.degrees(r["theta"]), color=line.get_color())
            # The TDE-SMC's force alternates from one step to the next (docs/reproduction.md,
            # section J): the raw samples faintly, their 50 ms mean on top.
            axes[2].plot(r["t"], r["F"], color=line.get_color(), linewidth=0.3, alpha=0.25)
            mean = np.convolve(np.nan_to_num(r["F"]), np.ones(50) / 50, mode="same")
            axes[2].plot(r["t"], mean, color=line.get_color(), linewidth=1.0)
        axes[0].set_ylabel("cart position x (m)\n(dashed: reference)")
        axes[1].set_ylabel("swing angle θ (°)")
        axes[2].set_ylabel("force F (N)\n(faint: samples; solid: 50 ms mean)")
        axes[2].set_yscale("symlog", linthresh=50)
        axes[2].set_xlabel("time (s)")
        axes[0].legend(fontsize=8)
        for ax in axes:
            ax.grid(alpha=0.3)
        fig.suptitle(f"{case}: m = {CASES[case]['m']} kg, L = {CASES[case]['L']} m"
                     + (", friction and drag" if CASES[case]["disturbance"] == 2 else ""))
        fig.tight_layout()
        fig.savefig(out / f"{case}.png", dpi=110)
        plt.close(fig)
    print(f"\nwrote {out}/table.md, {len(runs)} CSVs and {len(CASES)} figures")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out"))
