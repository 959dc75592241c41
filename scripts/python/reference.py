"""The Rust reference runner's results, written by
`cargo run --release -p studies --bin reference -- target/reference` (scripts/test.sh and
scripts/run-cases.sh run it): the expected values of the Python suite."""

import csv
from pathlib import Path

import numpy as np

DIR = Path(__file__).resolve().parents[2] / "target" / "reference"


def _require(path):
    if not path.exists():
        # A plain error, not pytest.fail: the main job (without pytest) reads these too.
        raise FileNotFoundError(
            f"{path} is missing: run cargo run --release -p studies --bin reference -- target/reference"
        )
    return path


def trace(case, method, coupling):
    """Rows t_0 … t_N: t, x, v, theta, omega, F_applied, F, x_ref (F, x_ref NaN at t_N)."""
    path = _require(DIR / f"{case}_{method}_{coupling}.csv")
    return np.genfromtxt(path, delimiter=",", names=True)


def rig_trace(coupling):
    """The deployable controller on the deployment study's rig R2 (disturbed case): the
    same rows as `trace`."""
    path = _require(DIR / f"rig_deployable_{coupling}.csv")
    return np.genfromtxt(path, delimiter=",", names=True)


def _table(name):
    with open(_require(DIR / name)) as f:
        return list(csv.DictReader(f))


def _number(text):
    return float(text) if text != "" else None


def metrics(case, method, coupling):
    for row in _table("metrics.csv"):
        if (row["case"], row["method"], row["coupling"]) == (case, method, coupling):
            return {k: _number(row[k]) for k in ("t_s", "M_p", "theta_max", "E_ss")}
    raise KeyError((case, method, coupling))


def published(case, method):
    """The paper's numbers (None where it publishes none, or N/A)."""
    for row in _table("paper.csv"):
        if (row["case"], row["method"]) == (case, method):
            return {k: _number(row[k]) for k in ("t_s", "M_p", "theta_max", "E_ss")}
    raise KeyError((case, method))
