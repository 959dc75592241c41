"""The instruction-budget check (tests/python/instructions.py, scripts/instructions.sh):
its verdicts, its budget file, and one real count under callgrind against a budget set
below it, which must fail naming the call and the growth."""

import shutil
import subprocess

import pytest

import instructions as ib
from conftest import ROOT, packaged

BUDGET = ib.Budget("fmu_plant", "fmi2DoStep", "rig", 10_000)


def test_more_than_three_percent_over_fails_naming_the_call_and_the_growth():
    ok, line = ib.judge(BUDGET, 10_301)
    assert not ok
    assert "fmu_plant fmi2DoStep (rig)" in line and "+3.0%" in line and "budget 10000" in line
    ok, line = ib.judge(BUDGET, 10_350)
    assert not ok and "+3.5%" in line


def test_within_three_percent_passes_and_a_lower_count_prints_the_new_line():
    assert ib.judge(BUDGET, 10_300)[0]
    assert ib.judge(BUDGET, 10_000) == (True, "ok   fmu_plant fmi2DoStep (rig): 10000 "
                                               "instructions per call, budget 10000 (+0.0%)")
    ok, line = ib.judge(BUDGET, 9_500)
    assert ok and "-5.0%" in line
    assert line.splitlines()[-1].strip() == BUDGET.line(9_500).strip()
    assert BUDGET.line(9_500).split() == ["fmu_plant", "fmi2DoStep", "rig", "9500"]


def test_the_committed_budgets_cover_every_hot_call_and_set(tmp_path):
    budgets = ib.read_budgets(ib.BUDGETS)
    keys = {(b.fmu, b.call, b.set) for b in budgets}
    for fmu, sets in (("fmu_plant", ("default", "rig")),
                      ("fmu_controller", ("default", "deployable"))):
        for call in ("fmi2DoStep", "fmi3DoStep"):
            for s in sets:
                assert (fmu, call, s) in keys
    assert ("fmu_plant", "fmi2GetDerivatives", "default") in keys
    assert len(keys) == len(budgets), "a budget appears twice"
    assert {b.set for b in budgets} <= set(ib.parameter_sets())
    bad = tmp_path / "budgets.txt"
    bad.write_text("fmu_plant fmi2DoStep default many\n")
    with pytest.raises(SystemExit, match="budgets.txt:1"):
        ib.read_budgets(bad)


def test_the_shipped_sets_resolve_to_their_variables(tmp_path):
    build = ib.unpack(ROOT / "target/fmu", tmp_path)
    sets = ib.parameter_sets()
    deployable = ib.assignments(build, sets["deployable"])
    # estimator = 2 (Kalman) is an Integer at value reference 50.
    assert "controller.i.50=2.0" in deployable
    assert len(deployable) == len(sets["deployable"]["fmu_controller"])
    assert ib.assignments(build, sets["disturbed"]) == ["plant.i.4=2.0"]


@pytest.mark.skipif(shutil.which("valgrind") is None,
                    reason="valgrind is not installed (scripts/instructions.sh installs it)")
def test_a_real_count_over_a_lowered_budget_fails(tmp_path):
    packaged("fmu_controller")
    if not ib.HOST.exists():
        pytest.fail(f"{ib.HOST} is missing: scripts/instructions.sh builds it")
    budget = next(b for b in ib.read_budgets(ib.BUDGETS)
                  if (b.fmu, b.call, b.set) == ("fmu_controller", "fmi2DoStep", "default"))
    lowered = tmp_path / "budgets.txt"
    lowered.write_text(ib.Budget(budget.fmu, budget.call, budget.set,
                                 budget.instructions * 9 // 10).line() + "\n")
    run = subprocess.run(["python3", str(ROOT / "tests/python/instructions.py"),
                          "--budgets", str(lowered)], capture_output=True, text=True)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "FAIL fmu_controller fmi2DoStep (default)" in run.stdout
    assert "instruction budgets: 0 passed, 1 failed" in run.stdout
