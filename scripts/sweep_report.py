"""The report of a sweep (scripts/sweep.py): a markdown file with heatmaps (PNG, in the
folder of its name) of each metric over the spec's first two grid axes, one per combination of
the other grid axes and the variant axes, and the worst points. With [random], a cell shows the worst value of its
samples (the largest; a diverged sample makes the cell diverged)."""

import itertools
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SHOWN = [("t_s", "t_s [s]"), ("theta_max_deg", "θ_max [°]"), ("E_ss", "E_ss [m]"),
         ("F_rest_rms", "rest force RMS [N]"), ("F_rest_pp", "rest force p-p [N]")]


def worst(values):
    finite = [v for v in values if v is not None and not math.isnan(v)]
    return max(finite) if finite else math.nan


def write(report, spec, rows):
    """Writes `report` (markdown) and its figures into the folder named like it without
    the suffix (report.md → report/), linked relative to it."""
    figures = report.with_suffix("")
    figures.mkdir(parents=True, exist_ok=True)
    axes = list(spec["grid"])
    lines = [f"# Sweep {spec['name']}", ""]
    if spec.get("description"):
        lines += [spec["description"].strip(), ""]
    lines += [
             f"{len(rows)} points; stop time {spec['stop_time']} s, step {spec['step']} s, "
             f"settling band {100 * spec.get('band', 0.05):g} %. "
             f"Diverged: {sum(r['diverged'] for r in rows)}; with an error message: "
             f"{sum(r['error'] is not None for r in rows)}.", ""]
    if spec.get("fixed"):
        lines += ["Fixed: " + ", ".join(f"`{k}` = {v}" for k, v in spec["fixed"].items()), ""]
    if len(axes) >= 2:
        x_key, y_key = axes[0], axes[1]
        xs, ys = spec["grid"][x_key], spec["grid"][y_key]
        values = spec["grid"] | {a: list(v) for a, v in spec.get("variants", {}).items()}
        others = axes[2:] + list(spec.get("variants", {}))
        for combo in itertools.product(*(values[k] for k in others)):
            where = dict(zip(others, combo))
            label = ", ".join(f"{k} = {v}" for k, v in where.items()) or "all points"
            sel = [r for r in rows if all(r[k] == v for k, v in where.items())]
            fig, axs = plt.subplots(1, len(SHOWN), figsize=(4 * len(SHOWN), 3.4))
            for ax, (metric, title) in zip(axs, SHOWN):
                grid = [[worst([r[metric] for r in sel if r[x_key] == x and r[y_key] == y
                                and not r["diverged"]]) for x in xs] for y in ys]
                im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
                ax.set_xticks(range(len(xs)), [str(x) for x in xs], fontsize=7)
                ax.set_yticks(range(len(ys)), [str(y) for y in ys], fontsize=7)
                ax.set_xlabel(x_key)
                ax.set_ylabel(y_key)
                ax.set_title(title, fontsize=9)
                for j, y in enumerate(ys):
                    for i, x in enumerate(xs):
                        if any(r["diverged"] for r in sel if r[x_key] == x and r[y_key] == y):
                            ax.text(i, j, "×", ha="center", va="center", color="red")
                        elif math.isnan(grid[j][i]):
                            ax.text(i, j, "–", ha="center", va="center", color="grey")
                fig.colorbar(im, ax=ax, shrink=0.8)
            fig.suptitle(label, fontsize=10)
            fig.tight_layout()
            png = "heatmap-" + ("-".join(f"{k}={v}" for k, v in where.items()) or "all") + ".png"
            png = png.replace("/", "_").replace(" ", "_")
            fig.savefig(figures / png, dpi=80)
            plt.close(fig)
            lines += [f"## {label}", "", f"![{label}]({figures.name}/{png})", "",
                      "(× marks a cell where a run diverged; – one without a value, e.g. a "
                      "t_s where the cart never settles in the band.)", ""]
    lines += ["## Worst points", ""]
    # The point's coordinates: grid axes, variant axes, the random draws.
    params = list(spec["grid"]) + list(spec.get("variants", {})) + [
        k for k in spec.get("random", {}) if k not in ("samples", "seed")]
    for metric, title in [("E_ss", "final error"), ("F_rest_rms", "rest force RMS"),
                          ("theta_max_deg", "θ_max")]:
        ranked = sorted((r for r in rows if not r["diverged"]),
                        key=lambda r: -r[metric] if not math.isnan(r[metric]) else math.inf)[:5]
        lines += [f"Largest {title}:", "", "| " + " | ".join(params + [metric]) + " |",
                  "|" + "---|" * (len(params) + 1)]
        lines += ["| " + " | ".join(str(r[k]) for k in params) + f" | {r[metric]:.4g} |"
                  for r in ranked]
        lines.append("")
    failed = [r for r in rows if r["diverged"]]
    if failed:
        lines += [f"Diverged or failed ({len(failed)}; the first 20):", "",
                  "| " + " | ".join(params) + " | error |", "|" + "---|" * (len(params) + 1)]
        lines += ["| " + " | ".join(str(r[k]) for k in params) + f" | {r['error']} |"
                  for r in failed[:20]]
        lines.append("")
    report.write_text("\n".join(lines))
