"""Both masters over the packaged FMUs reproduce the Rust reference runner for every
load case and law: the Gauss–Seidel master its Gauss–Seidel mode bit for bit (every
sample of every signal equal), the SSP run (Jacobi) its Jacobi mode to 1e-9 m (fmpy's
SSP loop accumulates `time += h`). The expected values come from the runner, never typed
in."""

import numpy as np
import pytest

import reference
from crane_master import CASES, METHODS, band, metrics, recorded
from ssp_run import run_ssp

RUNS = [(case, method) for case in CASES for method in METHODS]


def assert_metrics_equal(ours, expected):
    for name, value in expected.items():
        if value is None:
            assert ours[name] is None, name
        else:
            assert ours[name] == pytest.approx(value, abs=1e-9), name


@pytest.mark.parametrize("case,method", RUNS)
def test_gauss_seidel_master_equals_the_runner(case, method):
    r = recorded(case, method)
    ref = reference.trace(case, method, "gs")
    assert r.dtype.names == ref.dtype.names
    for name in r.dtype.names:
        # F and x_ref at t_N are NaN in both (never computed).
        assert np.array_equal(r[name], ref[name], equal_nan=True), name
    assert_metrics_equal(metrics(r["t"], r["x"], r["theta"], band(case)), reference.metrics(case, method, "gs"))


@pytest.mark.parametrize("case,method", RUNS)
def test_ssp_run_equals_the_runner_in_jacobi_mode(case, method):
    r = run_ssp(case, method)
    ref = reference.trace(case, method, "jacobi")
    assert len(r["t"]) == len(ref["t"])
    assert np.max(np.abs(r["x"] - ref["x"])) <= 1e-9
    assert_metrics_equal(metrics(r["t"], r["x"], r["theta"], band(case)), reference.metrics(case, method, "jacobi"))


def test_load_cases_change_only_plant_parameters():
    plant_parameters = {"m", "L", "disturbance"}
    assert all(set(p) <= plant_parameters for p in CASES.values())
    assert all("m" not in p and "L" not in p for p in METHODS.values())
