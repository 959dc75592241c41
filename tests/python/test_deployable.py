"""The deployable controller on the deployment study's rig, set up from the SSP's own
parameter sets (`resources/deployable.ssv` on the controller, `resources/rig.ssv` on the
plant: sensors with quantisation and seeded noise, a lagging, saturating drive), in
every master: the Gauss–Seidel master equals the Rust runner bit for bit; libcosim
(also with connections and bindings from the SSP's variant `Deployable.ssd`, loaded by
libcosim's own SSP loader) and Ecos equal its Jacobi mode to round-off; fmpy's SSP run,
whose first exchange differs, ends as it does. The noise is drawn once per communication
point, so every master sees the same readings. Expected values come from the runner
(`reference.rig_trace`)."""

import tempfile
import zipfile

import numpy as np
import pytest

import reference
from crane_master import run_gauss_seidel
from osp_masters import run_ecos, run_libcosim, run_libcosim_ssp
from ssp_run import SSP, run_ssp, shipped_set

CASE = "disturbed"  # the study's friction and drag, the nominal load


def rig():
    return shipped_set("rig", "plant") + shipped_set("deployable", "controller")


def test_the_sets_are_the_rig_and_the_deployable_controller():
    names = {(c, n) for c, n, _ in rig()}
    assert {("plant", "x_noise"), ("plant", "tau_drive"), ("controller", "estimator"), ("controller", "switching")} <= names
    with zipfile.ZipFile(SSP) as z:
        ssd = z.read("Deployable.ssd").decode()
    for binding in ("resources/rig.ssv", "resources/deployable.ssv"):
        assert f'source="{binding}"' in ssd, binding


def test_gauss_seidel_master_on_the_rig_equals_the_runner():
    r = run_gauss_seidel(CASE, None, extra=rig())
    ref = reference.rig_trace("gs")
    assert r.dtype.names == ref.dtype.names
    for name in r.dtype.names:
        assert np.array_equal(r[name], ref[name], equal_nan=True), name
    # The sets took effect: the readings are noisy and the drive lags, yet the force at
    # rest stays small and the cart ends at the target (the study's targets).
    ideal = run_gauss_seidel(CASE, None, extra=shipped_set("deployable", "controller"))
    assert not np.array_equal(r["F"], ideal["F"], equal_nan=True)
    print(f"rig, Gauss-Seidel: rest force RMS {rest_rms(r['F']):.2f} N, final error {abs(r['x'][-1] - 3.0) * 1e3:.2f} mm")
    assert rest_rms(r["F"]) <= 10.0
    assert abs(r["x"][-1] - 3.0) <= 5e-3


def libcosim_from_the_ssp():
    with tempfile.TemporaryDirectory() as d:
        with zipfile.ZipFile(SSP) as z:
            z.extractall(d)
        return run_libcosim_ssp(f"{d}/Deployable.ssd", CASE)


MASTERS = {
    "libcosim-ssp": libcosim_from_the_ssp,
    "libcosim": lambda: run_libcosim(CASE, None, extra=rig()),
    "ecos": lambda: run_ecos(CASE, None, extra=rig()),
}


@pytest.mark.parametrize("master", MASTERS)
def test_osp_masters_on_the_rig_equal_the_runner_in_jacobi_mode(master):
    # The masters' own clocks (libcosim's integer nanoseconds, Ecos's t += h) move the
    # sample times by round-off, which the estimator's and the TDE's intervals see; with
    # quantised readings that round-off grows more than on the ideal loop (measured:
    # libcosim 7e-10 m / 4e-10 N, Ecos 4.5e-9 m / 2.9e-8 N; the ideal loop 3e-13 m).
    r = MASTERS[master]()
    ref = reference.rig_trace("jacobi")
    assert len(r["x"]) == len(ref["t"]), f"{len(r['x'])} samples"
    states = max(np.max(np.abs(r[n] - ref[n])) for n in ("x", "v", "theta", "omega"))
    force = max(np.max(np.abs(r["F"] - ref["F"][:-1])), np.max(np.abs(r["F_applied"] - ref["F_applied"])))
    print(f"{master}: states {states:.1e}, forces {force:.1e} N")
    assert states <= 1e-8 and force <= 1e-6


def rest_rms(force):
    rest = force[-5001:-1]
    return np.sqrt(np.mean(rest**2))


def test_fmpy_ssp_run_on_the_rig_ends_as_the_runner():
    # fmpy's simulate_ssp starts every coupled input at 0, so at t_0 the controller reads
    # 0 instead of the plant's first (noisy) reading: from there the run is its own
    # (measured: 3.6e-5 m from the runner's Jacobi mode). Its outcome must be the same.
    r = run_ssp(CASE, None, extra=rig())
    ref = reference.rig_trace("jacobi")
    ours = abs(r["x"][-1] - 3.0), rest_rms(r["F"]), np.max(np.abs(r["theta"]))
    theirs = abs(ref["x"][-1] - 3.0), rest_rms(ref["F"]), np.max(np.abs(ref["theta"]))
    print(f"fmpy SSP: final error {ours[0] * 1e3:.3f} mm (runner {theirs[0] * 1e3:.3f}), rest RMS "
          f"{ours[1]:.3f} N ({theirs[1]:.3f}), theta_max {np.degrees(ours[2]):.4f} deg ({np.degrees(theirs[2]):.4f}); "
          f"first force {r['F'][0]:.3f} N ({ref['F'][0]:.3f})")
    assert r["F"][0] != ref["F"][0], "the first exchange is the only cause of a difference"
    assert ours[0] <= 5e-3 and abs(ours[1] - theirs[1]) <= 0.01 * theirs[1]
    assert abs(ours[2] - theirs[2]) <= np.radians(1e-3)
