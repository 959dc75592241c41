"""The Dask sweep (scripts/sweep.py over the native master's batch mode): its rows equal
crane-batch's for the paper's four cases, spec errors are refused before anything runs,
a rerun computes only what is missing, a worker killed mid-sweep loses and duplicates no
point, and Ctrl-C keeps the finished rows."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from conftest import FMU_DIR, ROOT, TOOLS_DIR, TOOLS_PROFILE

sys.path.insert(0, str(ROOT / "scripts"))
import sweep  # noqa: E402

BATCH = TOOLS_DIR / "crane-batch"
PY = sys.executable


@pytest.fixture(scope="module", autouse=True)
def batch_binary():
    subprocess.run(["cargo", "build", "--quiet", "--profile", TOOLS_PROFILE, "-p",
                    "master", "--bin", "crane-batch"], cwd=ROOT, check=True)


def write_spec(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def run_sweep(spec, out, *extra, check=True):
    return subprocess.run(
        [PY, str(ROOT / "scripts" / "sweep.py"), str(spec), "--out", str(out), "--batch",
         str(BATCH), "--fmus", str(FMU_DIR), *extra],
        capture_output=True, text=True, check=check, cwd=ROOT)


def results(out, name):
    return pq.read_table(Path(out) / name / "results.parquet").to_pylist()


CASES = {  # the paper's load cases by the plant's parameters, and their settling bands
    "nominal": (8.0, 1.2, "none", 0.02),
    "light-short": (2.0, 0.8, "none", 0.02),
    "heavy-long": (20.0, 1.8, "none", 0.02),
    "disturbed": (8.0, 1.2, "paper", 0.05),
}


def test_the_paper_cases_give_crane_batchs_rows_exactly(tmp_path):
    compared = 0
    for case, (m, length, disturbance, band) in CASES.items():
        spec = write_spec(tmp_path, f"""
name = "{case}"
stop_time = 20.0
step = 1e-3
band = {band}
chunk = 2
[grid]
"controller.law" = ["tde_smc", "wu", "lei"]
"controller.epsilon" = [0.1, 4.0]
[fixed]
"plant.m" = {m}
"plant.L" = {length}
"plant.disturbance" = "{disturbance}"
""", f"{case}.toml")
        run_sweep(spec, tmp_path / "out", "--workers", "2")
        rows = results(tmp_path / "out", case)
        assert len(rows) == 6
        # The same points through crane-batch alone, on this process.
        keys = ["controller.law", "controller.epsilon", "plant.m", "plant.L", "plant.disturbance"]
        table = tmp_path / f"{case}.csv"
        table.write_text(",".join(keys) + "\n" + "".join(
            ",".join(sweep.text(r[k]) for k in keys) + "\n" for r in rows))
        direct = tmp_path / f"{case}-direct.csv"
        subprocess.run([str(BATCH), str(table), str(direct), "--band", str(band)],
                       check=True, capture_output=True)
        expected = sweep.parse_rows(direct.read_text(), len(keys))
        for r, e in zip(rows, expected):
            for metric, value in e.items():
                got = r[metric]
                same = got == value or (isinstance(value, float) and value != value and got != got)
                assert same, f"{case} {r['controller.law']} ε={r['controller.epsilon']}: " \
                             f"{metric} {got!r} against {value!r}"
            assert not r["diverged"] and r["error"] is None
            compared += 1
    print(f"sweep: {compared} rows equal crane-batch's bit for bit")
    assert compared == 24


@pytest.mark.parametrize("body, expected", [
    ('name = "a"\nstop_time = 1.0\nstep = 1e-3\n[grid]\n"plant.mass" = [1]\n',
     'plant.mass: plant has no variable "mass"'),
    ('name = "a"\nstop_time = 1.0\nstep = 1e-3\n[grid]\n"plant.m" = [1, -2]\n',
     "m = -2"),
    ('name = "a"\nstop_time = 1.0\nstep = 1e-3\n[grid]\n"plant.disturbance" = ["drag"]\n',
     'not an integer or an item: 1 = none, 2 = paper'),
    ('name = "a"\nstop_time = 1.0\nstep = 1e-3\n[grid]\n',
     "[grid] is empty"),
    ('name = "a"\nstop_time = 1.0\nstep = 1e-3\nsteps = 5\n[grid]\n"plant.m" = [1]\n',
     "unknown key 'steps'"),
    ('name = "a"\nstop_time = -1.0\nstep = 1e-3\n[grid]\n"plant.m" = [1]\n[random]\nsamples = 0\n',
     "stop_time = -1.0"),
])
def test_spec_errors_are_refused_before_anything_runs(tmp_path, body, expected):
    spec = write_spec(tmp_path, body)
    run = run_sweep(spec, tmp_path / "out", "--workers", "1", check=False)
    assert run.returncode != 0
    assert expected in run.stderr, run.stderr
    assert not (tmp_path / "out").exists(), "nothing is written for a refused spec"


def test_an_unreachable_scheduler_is_a_clear_error(tmp_path):
    spec = write_spec(tmp_path, 'name = "a"\nstop_time = 1.0\nstep = 1e-3\n[grid]\n"plant.m" = [1]\n')
    port = free_port()
    run = run_sweep(spec, tmp_path / "out", "--scheduler", f"tcp://127.0.0.1:{port}",
                    "--connect-timeout", "1", check=False)
    assert run.returncode != 0
    assert f"cannot reach the Dask scheduler tcp://127.0.0.1:{port}" in run.stderr, run.stderr


def test_random_draws_are_seeded_and_shared_by_the_grid_points(tmp_path):
    spec = sweep.load_spec(write_spec(tmp_path, """
name = "mc"
stop_time = 1.0
step = 1e-3
[grid]
"plant.L" = [0.5, 1.2]
[random]
samples = 3
seed = 7
"plant.m" = { uniform = [1.0, 40.0] }
"plant.x_noise" = { normal = [0.0, 1e-4] }
"""))
    pts = sweep.points(spec)
    assert len(pts) == 6 and pts == sweep.points(spec)
    assert [p["plant.m"] for p in pts[:3]] == [p["plant.m"] for p in pts[3:]]
    assert len({p["plant.m"] for p in pts[:3]}) == 3
    assert all(1.0 <= p["plant.m"] <= 40.0 for p in pts)


def test_a_rerun_computes_only_the_missing_points(tmp_path):
    half = write_spec(tmp_path, """
name = "resume"
stop_time = 2.0
step = 1e-3
[grid]
"plant.m" = [1, 8]
"controller.law" = ["tde_smc", "wu"]
""", "half.toml")
    first = run_sweep(half, tmp_path / "out", "--workers", "2")
    assert "4 points, 0 done before, 4 to run" in first.stderr
    full = write_spec(tmp_path, half.read_text().replace("[1, 8]", "[1, 8, 20, 40]"), "full.toml")
    second = run_sweep(full, tmp_path / "out", "--workers", "2")
    assert "8 points, 4 done before, 4 to run" in second.stderr, second.stderr
    rows = results(tmp_path / "out", "resume")
    assert [(r["plant.m"], r["controller.law"]) for r in rows] == [
        (m, law) for m in (1, 8, 20, 40) for law in ("tde_smc", "wu")]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_parts(parts, n, proc, deadline=120):
    start = time.monotonic()
    while len(list(parts.glob("*.parquet"))) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - start < deadline, "no progress"
        time.sleep(0.05)


LONG = """
name = "long"
stop_time = 30.0
step = 1e-3
chunk = 2
[grid]
"plant.m" = [1, 2, 5, 8, 14, 20, 30, 40]
"plant.L" = [0.5, 0.8, 1.2, 1.8, 2.5]
[fixed]
"plant.disturbance" = "paper"
"controller.epsilon" = 4.0
"""


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_point(tmp_path):
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [PY, "-m", "distributed.cli.dask_scheduler"]
    scheduler = subprocess.Popen(dask + ["--host", "127.0.0.1", "--port", str(port),
                                         "--dashboard-address", ":0"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 start_new_session=True)
    workers = [subprocess.Popen([PY, "-m", "distributed.cli.dask_worker", address,
                                 "--nthreads", "1", "--no-nanny", "--dashboard-address", ":0"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True) for _ in range(2)]
    try:
        spec = write_spec(tmp_path, LONG)
        driver = subprocess.Popen(
            [PY, str(ROOT / "scripts" / "sweep.py"), str(spec), "--out", str(tmp_path / "out"),
             "--scheduler", address, "--batch", str(BATCH), "--fmus", str(FMU_DIR)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        wait_for_parts(tmp_path / "out" / "long" / "parts", 3, driver)
        os.killpg(workers[0].pid, signal.SIGKILL)
        _, err = driver.communicate(timeout=300)
        assert driver.returncode == 0, err
        rows = results(tmp_path / "out", "long")
        keys = [r["point"] for r in rows]
        assert len(rows) == 40 and len(set(keys)) == 40, f"{len(rows)} rows, {len(set(keys))} points"
        assert all(r["error"] is None for r in rows)
        print(f"kill: worker {workers[0].pid} killed after 3 chunks; 40 of 40 points, none twice")
    finally:
        for p in workers + [scheduler]:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def test_ctrl_c_keeps_the_finished_rows_and_a_rerun_completes(tmp_path):
    spec = write_spec(tmp_path, LONG)
    driver = subprocess.Popen(
        [PY, str(ROOT / "scripts" / "sweep.py"), str(spec), "--out", str(tmp_path / "out"),
         "--workers", "2", "--batch", str(BATCH), "--fmus", str(FMU_DIR)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
        # Ctrl-C as at a terminal, however the test suite was started: a shell without
        # job control starts its background commands with SIGINT ignored, and Python
        # then never raises KeyboardInterrupt (the sweep ran to its end).
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    wait_for_parts(tmp_path / "out" / "long" / "parts", 2, driver)
    driver.send_signal(signal.SIGINT)
    _, err = driver.communicate(timeout=120)
    assert driver.returncode == 130, err
    kept = results(tmp_path / "out", "long")
    assert 4 <= len(kept) < 40, f"{len(kept)} rows kept"
    again = run_sweep(spec, tmp_path / "out", "--workers", "2")
    assert f"40 points, {len(kept)} done before, {40 - len(kept)} to run" in again.stderr, again.stderr
    assert len(results(tmp_path / "out", "long")) == 40


def test_variant_axes_match_the_deployment_study_bit_for_bit(tmp_path):
    """The shipped study's axes (studies/robustness.toml: laws and sensing scenarios as
    bundles of values, R3 at its own step) at the nominal load: the deployable set's rows
    and every law's R0 rows equal docs/deployment/map.csv, which studies::deployment wrote
    without any FMU."""
    import csv
    import tomllib
    study = tomllib.loads((ROOT / "studies" / "robustness.toml").read_text())
    study["name"] = "nominal-load"
    study["grid"] = {"plant.m": [8], "plant.L": [1.2]}
    study["chunk"] = 3
    spec = tmp_path / "study.toml"
    spec.write_text(to_toml(study))
    run_sweep(spec, tmp_path / "out", "--workers", "2")
    rows = results(tmp_path / "out", "nominal-load")
    assert len(rows) == 12
    # A variable a variant does not set is null there, and stays at the FMU's start value.
    assert {r["controller.law"] for r in rows} == {None, "wu"}
    names = {"deployable": "deployable", "paper": "paper (ϵ = 4)", "wu": "Wu et al."}
    reference = {(r["scenario"], r["controller"]): r
                 for r in csv.DictReader((ROOT / "docs" / "deployment" / "map.csv").open())
                 if float(r["m"]) == 8 and float(r["L"]) == 1.2}
    compared = 0
    for r in rows:
        if r["law"] != "deployable" and r["scenario"] != "R0":
            continue
        e = reference[(r["scenario"], names[r["law"]])]
        for ours, theirs in [("theta_max_deg", "theta_max_deg"), ("E_ss", "final_error"),
                             ("F_rest_rms", "rest_rms"), ("F_rest_pp", "rest_pp")]:
            assert r[ours] == float(e[theirs]), (r["law"], r["scenario"], ours)
        settled = float(e["t_s"]) if e["t_s"] else None
        assert (None if r["t_s"] != r["t_s"] else r["t_s"]) == settled, (r["law"], r["scenario"])
        compared += 1
    assert compared == 6
    report = (tmp_path / "out" / "nominal-load" / "report.md").read_text()
    assert "law = deployable, scenario = R3" in report


def to_toml(spec):
    """A spec back as TOML (strings, numbers and one level of tables are enough here)."""
    def value(v):
        return f'"""{v}"""' if isinstance(v, str) and "\n" in v else (
            f'"{v}"' if isinstance(v, str) else repr(v) if not isinstance(v, list)
            else "[" + ", ".join(value(x) for x in v) + "]")
    lines = [f"{k} = {value(v)}" for k, v in spec.items() if not isinstance(v, dict)]
    for k, v in spec.items():
        if isinstance(v, dict) and k != "variants":
            lines += [f"[{k}]"] + [f'"{kk}" = {value(vv)}' for kk, vv in v.items()]
    for axis, named in spec.get("variants", {}).items():
        for name, table in named.items():
            lines += [f"[variants.{axis}.{name}]"] + [
                (f'"{kk}"' if "." in kk else kk) + f" = {value(vv)}" for kk, vv in table.items()]
    return "\n".join(lines) + "\n"


class _Stream:
    """A stderr stand-in: a log file (not a terminal) or a terminal."""

    def __init__(self, tty):
        self.tty, self.text = tty, ""

    def isatty(self):
        return self.tty

    def write(self, s):
        self.text += s

    def flush(self):
        pass


def test_progress_in_a_log_is_plain_lines_at_each_tenth_and_every_30_s():
    now = [0.0]
    log = _Stream(tty=False)
    shown = sweep.Progress(1000, 0, stream=log, clock=lambda: now[0])
    for done in range(1, 1001):
        now[0] += 0.01
        shown.update(done)
    shown.end()
    lines = log.text.splitlines()
    assert "\r" not in log.text
    assert [line.split()[0] for line in lines] == [f"{k * 100}/1000" for k in range(1, 11)]
    # A slow sweep: a line every 30 s between the tenths too.
    log = _Stream(tty=False)
    shown = sweep.Progress(1000, 0, stream=log, clock=lambda: now[0])
    for done in range(1, 50):
        now[0] += 10.0
        shown.update(done)
    assert [line.split()[0] for line in log.text.splitlines()] == \
        ["3/1000", "6/1000", "9/1000", "12/1000", "15/1000", "18/1000", "21/1000",
         "24/1000", "27/1000", "30/1000", "33/1000", "36/1000", "39/1000", "42/1000",
         "45/1000", "48/1000"]


def test_progress_on_a_terminal_rewrites_one_line():
    tty = _Stream(tty=True)
    shown = sweep.Progress(10, 0, stream=tty, clock=lambda: 1.0)
    for done in range(1, 11):
        shown.update(done)
    shown.end()
    assert tty.text.count("\r") == 10 and tty.text.endswith("\n")
    assert tty.text.count("\n") == 1
