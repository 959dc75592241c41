"""The tuner (scripts/tune.py, front scripts/tune.sh): a bad spec is refused before
anything runs with each problem named by its key; a tuned set, written as an SSP
parameter set, holds on its rig in another master (fmpy's Gauss–Seidel, reading the .ssv
with fmpy); a rig on which no set holds gets no controller.ssv, a report that says so
and exit status 3. One load each, to stay short: scripts/tune.sh studies/rigs/*.toml
runs the full load ranges (docs/deployment.md)."""

import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest
from fmpy.ssp.ssd import read_ssv

from conftest import FMU_DIR, ROOT, TOOLS_DIR, TOOLS_PROFILE
from crane_master import run_gauss_seidel

BATCH = TOOLS_DIR / "crane-batch"
PACK = ROOT / "target" / "release" / "pack_controller"

SLOW_DRIVE = """
[sensors]
x_resolution = 1e-4
x_noise = 2e-4
theta_resolution = 8.7e-4
theta_noise = 1.75e-3
velocity = false
[drive]
tau = 0.02
dead_time = 0.002
F_max = 150.0
dF_max = 0.0
reports_force = true
[loop]
step = 0.001
[loads]
m = [8.0, 8.0]
L = [1.2, 1.2]
[target]
P_d = 3.0
"""


@pytest.fixture(scope="module", autouse=True)
def binaries():
    for profile, package, binary, *features in [
            (TOOLS_PROFILE, "master", "crane-batch"),
            ("release", "fmu-controller", "pack_controller", "--features", "pack")]:
        subprocess.run(["cargo", "build", "--quiet", "--profile", profile, "-p", package,
                        *features, "--bin", binary], cwd=ROOT, check=True)


def tune(tmp_path, text):
    spec = tmp_path / "rig.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    run = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "tune.py"), str(spec), "--out", str(out),
         "--batch", str(BATCH), "--fmus", str(FMU_DIR), "--pack", str(PACK), "--workers", "2"],
        capture_output=True, text=True, cwd=ROOT)
    return run, out


def edited(**changes):
    """SLOW_DRIVE with `key = value` lines replaced (value None: the line removed)."""
    lines = []
    for line in SLOW_DRIVE.splitlines():
        key = line.split("=")[0].strip()
        if key in changes:
            if changes[key] is not None:
                lines.append(f"{key} = {changes[key]}")
        else:
            lines.append(line)
    return "\n".join(lines)


@pytest.mark.parametrize("changes, named", [
    ({"tau": None}, "drive.tau: missing"),
    ({"x_noise": "-1e-4"}, "sensors.x_noise = -0.0001: a number in [0, 1] m is required"),
    ({"m": "[40.0, 1.0]"}, "loads.m = [40.0, 1.0]: an interval low <= high"),
    ({"dead_time": "0.5", "step": "1e-4"}, "loop.step = 0.0001: the plant holds at most 4095 steps"),
    ({"step": "0.2"}, "loop.step = 0.2: a number in [1e-05, 0.05] s is required"),
    ({"velocity": "true"}, "sensors.v_noise: missing (required with velocity = true)"),
    ({"reports_force": "1"}, "drive.reports_force = 1: true or false is required"),
    ({"P_d": '"far"'}, "target.P_d = 'far'"),
])
def test_a_bad_spec_is_refused_by_key_before_anything_runs(tmp_path, changes, named):
    run, out = tune(tmp_path, edited(**changes))
    assert run.returncode != 0 and named in run.stderr, run.stderr
    assert not out.exists(), "nothing may run or be written"


def test_every_problem_is_named_at_once(tmp_path):
    run, _ = tune(tmp_path, edited(tau=None, x_noise="-1") + "\nspeed = 3\n")
    for named in ("drive.tau: missing", "sensors.x_noise = -1", "target.speed: unknown key"):
        assert named in run.stderr, run.stderr
    assert "3 problem(s)" in run.stderr, run.stderr


def test_a_tuned_set_holds_on_its_rig_in_another_master(tmp_path):
    # The rig where the shipped deployable set diverges at light loads (20 ms lag, 2 ms
    # dead time, 150 N, the force reported), at the nominal load.
    run, out = tune(tmp_path, SLOW_DRIVE)
    assert run.returncode == 0, run.stderr
    report = (out / "report.md").read_text()
    assert "the set meets every target" in report
    tuned = [("controller", p.name, p.value) for p in read_ssv(str(out / "controller.ssv")).parameters]
    rig = [("plant", "x_resolution", 1e-4), ("plant", "x_noise", 2e-4),
           ("plant", "theta_resolution", 8.7e-4), ("plant", "theta_noise", 1.75e-3),
           ("plant", "tau_drive", 0.02), ("plant", "dead_time", 0.002),
           ("plant", "F_drive_max", 150.0), ("plant", "noise_seed", 2026)]
    r = run_gauss_seidel("disturbed", None, extra=rig + tuned)
    rest = r["F"][(r["t"] >= 15.0) & np.isfinite(r["F"])]
    rms, pp = float(np.sqrt(np.mean(rest ** 2))), float(np.ptp(rest))
    error = abs(r["x"][-1] - 3.0)
    print(f"tuned set in fmpy: rest {rms:.2f} N RMS, {pp:.1f} N p-p, final error {error * 1e3:.2f} mm")
    assert np.all(np.isfinite(r["x"])) and rms <= 10.0 and pp <= 60.0 and error <= 5e-3
    # The same loop as the tuner measured it through crane-batch (seed 2026).
    rows = pq.read_table(out / "sweeps" / "confirm-0" / "results.parquet").to_pylist()
    mine = next(r for r in rows if r["setup"].endswith("-s2026"))
    assert abs(mine["F_rest_rms"] - rms) <= 1e-9 * rms and abs(mine["E_ss"] - error) <= 1e-12


def test_a_rig_no_set_holds_on_gets_no_set(tmp_path):
    # A 5 cm encoder noise: no filter rests within 10 N.
    run, out = tune(tmp_path, edited(x_noise="0.05", theta_noise="0.05"))
    assert run.returncode == 3, run.stderr
    assert not (out / "controller.ssv").exists() and (out / "closest.ssv").exists()
    report = (out / "report.md").read_text()
    assert "no set of the search meets every target" in report
    assert "CLOSEST ONLY" in (out / "closest.ssv").read_text()


def test_the_rigs_sweep_runs_the_rigs_specs_and_their_tuned_sets():
    # studies/rigs.toml (docs/robustness/rigs.md) bundles each rig's plant values, as the
    # tuner sets them from its spec, with the deployable set and the tuner's committed set.
    import tomllib
    sys.path.insert(0, str(ROOT / "scripts"))
    import tune
    sweep = tomllib.loads((ROOT / "studies" / "rigs.toml").read_text())
    setups = sweep["variants"]["setup"]
    typed = {"Boolean": lambda v: v in (True, "true"), "Integer": int}
    for rig, spec in [("R4", "slow-drive"), ("R5", "cheap-sensors"), ("R6", "tachometer"),
                      ("R7", "harsh")]:
        s = tune.load_spec(ROOT / "studies" / "rigs" / f"{spec}.toml")
        plant = tune.rig(s) | {"step": s["loop"]["step"]}
        tuned = {f"controller.{p.name}": typed.get(p.type, float)(p.value)
                 for p in read_ssv(str(ROOT / "docs" / "deployment" / "tuned" / f"{spec}.ssv")).parameters}
        assert setups[f"{rig}-tuned"] == plant | tuned, rig
        deployable = {k: v for k, v in setups[f"{rig}-deployable"].items() if k.startswith("controller.")}
        assert setups[f"{rig}-deployable"] == plant | deployable, rig
    shipped = {f"controller.{p.name}": typed.get(p.type, float)(p.value)
               for p in read_ssv(str(ROOT / "modelDescription" / "deployable.ssv")).parameters}
    assert deployable == shipped


def test_the_rigs_through_the_fmus_equal_the_deployment_map(tmp_path):
    # The sweep of studies/rigs.toml at the nominal load: every rig with the deployable and
    # the tuned set, through the FMUs on Dask, equals docs/deployment/map.csv (the core
    # runner) bit for bit, velocity sensors, dead time and the unwired F_applied included.
    import csv
    import re
    text = (ROOT / "studies" / "rigs.toml").read_text()
    for key, value in [('name', '"rigs-nominal"'), ('"plant.m"', "[8]"), ('"plant.L"', "[1.2]"),
                       ("chunk", "2")]:
        text, n = re.subn(rf"^{re.escape(key)} = .*$", f"{key} = {value}", text, flags=re.M)
        assert n == 1, key
    spec = tmp_path / "rigs.toml"
    spec.write_text(text)
    subprocess.run([sys.executable, str(ROOT / "scripts" / "sweep.py"), str(spec), "--out",
                    str(tmp_path / "out"), "--batch", str(BATCH), "--fmus", str(FMU_DIR),
                    "--workers", "2"], check=True, capture_output=True, cwd=ROOT)
    rows = pq.read_table(tmp_path / "out" / "rigs-nominal" / "results.parquet").to_pylist()
    reference = {(r["scenario"], r["controller"]): r
                 for r in csv.DictReader((ROOT / "docs" / "deployment" / "map.csv").open())
                 if float(r["m"]) == 8 and float(r["L"]) == 1.2}
    for r in rows:
        rig, law = r["setup"].split("-")
        e = reference[(rig, law)]
        assert not r["diverged"] and e["diverged"] == "false", r["setup"]
        for ours, theirs in [("theta_max_deg", "theta_max_deg"), ("E_ss", "final_error"),
                             ("F_rest_rms", "rest_rms"), ("F_rest_pp", "rest_pp")]:
            assert r[ours] == float(e[theirs]), (r["setup"], ours)
    assert len(rows) == 8
