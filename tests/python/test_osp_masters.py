"""Every parameter is reachable in the OSP masters: all 16 case × law runs through
libcosim (libcosimpy) and through Ecos (ecospy), which skip FMI 2.0 Enumerations and set
the choice parameters (`disturbance`, `law`) as the Integer codes the FMUs declare. Each
equals the Rust runner's Jacobi mode: the states to 1e-9 (m, m/s, rad, rad/s), the
forces to 1e-9 of their peak, the metrics to 1e-9. (Measured: states to 3e-13, forces to
2e-11 of their peak; the masters' own clocks — libcosim's integer nanoseconds, Ecos's
t += h — move the sample times by round-off, and the TDE divides by the interval.)"""

import numpy as np
import pytest

import reference
from crane_master import CASES, METHODS, band, metrics
from osp_masters import run_ecos, run_libcosim

RUNS = [(case, method) for case in CASES for method in METHODS]
STATES = ("x", "v", "theta", "omega")


@pytest.mark.parametrize("master", [run_libcosim, run_ecos], ids=["libcosim", "ecos"])
@pytest.mark.parametrize("case,method", RUNS)
def test_osp_master_equals_the_runner_in_jacobi_mode(master, case, method):
    r = master(case, method)
    ref = reference.trace(case, method, "jacobi")
    assert len(r["x"]) == len(ref["t"]), f"{len(r['x'])} samples"
    for name in STATES:
        assert np.max(np.abs(r[name] - ref[name])) <= 1e-9, name
    peak = np.nanmax(np.abs(ref["F"]))
    assert np.max(np.abs(r["F_applied"] - ref["F_applied"])) <= 1e-9 * peak
    assert np.max(np.abs(r["F"] - ref["F"][:-1])) <= 1e-9 * peak
    ours = metrics(ref["t"], r["x"], r["theta"], band(case))
    for name, value in reference.metrics(case, method, "jacobi").items():
        if value is None:
            assert ours[name] is None, name
        else:
            assert ours[name] == pytest.approx(value, abs=1e-9), name
