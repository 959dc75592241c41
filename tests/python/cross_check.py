"""The FMI cross-check evidence (scripts/cross-check.sh): writes the vendor tree of the
FMI cross-check rules for both FMUs, runs each FMU alone in three importers, and
validates everything with fmpy's own cross-check validator.

- fmus/2.0/cs/<platform>/crane-fmu/<version>/<model>/, for each platform of the rules
  (linux64, win64, darwin64) whose binary the FMU carries: the FMU, <model>_ref.csv (the
  reference, every 10 ms), <model>_in.csv (every 1 ms: the plant driven by the closed
  loop's force, the controller by the closed loop's plant outputs), <model>_ref.opt and
  ReadMe.txt. The closed loop is the Rust runner's Gauss–Seidel run with both FMUs at
  their start values (nominal load, no disturbance, TDE-SMC with the printed ϵ = 0.1):
  target/reference/nominal_proposed_eps0.1_gs.csv.
- results/2.0/cs/linux64/<importer>/<version>/crane-fmu/<version>/<model>/: <model>_out.csv
  and `passed` (or `failed`) from fmpy.cross_check.validate_result, for fmpy
  (simulate_fmu), rust-fmi (the fmi crate, through target/release/run-fmu) and libcosim
  (libcosimpy, inputs set by an override manipulator before each step).

The results are this machine's: linux64.

Usage: python tests/python/cross_check.py <tree> <path of the run-fmu binary> [<FMU dir>]
  (the FMU dir defaults to target/fmu; scripts/test.sh gives the release's, target/dist)
"""

import importlib.metadata
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import fmpy
import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_repo

import reference
from crane_master import CASES, FMU_DIR, METHODS
from osp_masters import libcosim_samples

TOOL, START, STOP, STEP, EVERY = "crane-fmu", 0.0, 8.0, 1e-3, 10
CLOSED_LOOP = ("nominal", "proposed_eps0.1")
MODELS = {
    # model: (inputs, reference outputs)
    "fmu_plant": (["F", "d1_ext", "d2_ext"], ["x", "v", "theta", "omega", "F_applied"]),
    "fmu_controller": (["x", "v", "theta", "omega", "F_applied"], ["F", "x_ref", "e"]),
}


def write_csv(path, names, columns, fmt):
    header = ",".join(f'"{n}"' for n in names)
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="", fmt=fmt)


def closed_loop_signals():
    """Inputs and reference outputs of both FMUs from the runner's closed loop, t_0 … t_N."""
    case, method = CLOSED_LOOP
    r = reference.trace(case, method, "gs")
    n = int(round((STOP - START) / STEP))
    t = r["t"][: n + 1]
    # The controller's outputs at t_k are what it computed at t_{k-1} (0 before its first step).
    held = lambda s: np.concatenate(([0.0], s[:n]))  # noqa: E731
    force = r["F"][: n + 1].copy()
    force[n] = force[n - 1]  # held to the stop time
    zero = np.zeros(n + 1)
    return t, {
        "fmu_plant": (
            [force, zero, zero],
            [r["x"][: n + 1], r["v"][: n + 1], r["theta"][: n + 1], r["omega"][: n + 1], r["F_applied"][: n + 1]],
        ),
        "fmu_controller": (
            [r[s][: n + 1] for s in ("x", "v", "theta", "omega", "F_applied")],
            [held(r["F"]), held(r["x_ref"]), held(r["x"] - r["x_ref"])],
        ),
    }


def check_start_values():
    """The cross-check runs the FMUs at their start values: those of the closed loop."""
    case, method = CLOSED_LOOP
    for model, wanted in (("fmu_plant", CASES[case]), ("fmu_controller", METHODS[method])):
        md = read_model_description(str(FMU_DIR / f"{model}.fmu"))
        starts = {v.name: float(v.start) for v in md.modelVariables if v.name in wanted}
        assert starts == {k: float(v) for k, v in wanted.items()}, (model, starts, wanted)


# The platform folders of the cross-check rules (fmpy.cross_check.validate_vendor_repo).
RULES_PLATFORMS = ["linux64", "win64", "darwin64"]


def write_fmus(tree, version, fmus):
    """The exported FMUs' folders, each platform of the rules the FMU carries; the linux64
    folders (where this machine's results point), by model."""
    t, signals = closed_loop_signals()
    dirs = {}
    for model, (inputs, outputs) in MODELS.items():
        fmu = fmus / f"{model}.fmu"
        platforms = [p for p in RULES_PLATFORMS if p in fmpy.supported_platforms(str(fmu))]
        assert "linux64" in platforms, f"{fmu} has no linux64 binary"
        for platform in platforms:
            d = tree / "fmus" / "2.0" / "cs" / platform / TOOL / version / model
            d.mkdir(parents=True)
            shutil.copy(fmu, d / f"{model}.fmu")
            in_columns, ref_columns = signals[model]
            write_csv(d / f"{model}_in.csv", ["time", *inputs], [t, *in_columns], "%.12g")
            k = slice(None, None, EVERY)
            write_csv(d / f"{model}_ref.csv", ["time", *outputs],
                      [t[k], *(c[k] for c in ref_columns)], "%.12g")
            (d / f"{model}_ref.opt").write_text(
                f"StartTime,{START}\nStopTime,{STOP}\nStepSize,{STEP}\nRelTol,1e-06\n"
            )
            (d / "ReadMe.txt").write_text(
                README[model].format(version=version, stop=STOP, platforms=", ".join(platforms)))
        dirs[model] = tree / "fmus" / "2.0" / "cs" / "linux64" / TOOL / version / model
    return dirs


README = {
    "fmu_plant": textwrap.dedent("""\
        crane-fmu {version}: fmu_plant.fmu, FMI 2.0 Co-Simulation, {platforms}

        The exact nonlinear overhead crane (cart + payload) of Lin & Wu 2026, integrated
        by the FMU itself (RK4, 10 sub-steps per 1 ms step), at its start values: M = 24 kg,
        m = 8 kg, L = 1.2 m, no friction or drag (disturbance = 1).

        Inputs (fmu_plant_in.csv, every 1 ms): the force F [N] of the closed loop with the
        controller fmu_controller.fmu at its start values, recorded by the project's Rust
        reference runner (Gauss-Seidel, 1 ms); the row at t holds the force applied over
        [t, t + 1 ms), so an importer that steps at 1 ms and sets the inputs at each
        communication point reproduces the closed loop. d1_ext, d2_ext are 0.
        Reference (fmu_plant_ref.csv, every 10 ms): the plant's outputs in that closed loop.
        Run: 0 to {stop} s, communication step 1 ms (fmu_plant_ref.opt).
        """),
    "fmu_controller": textwrap.dedent("""\
        crane-fmu {version}: fmu_controller.fmu, FMI 2.0 Co-Simulation, {platforms}

        The TDE sliding-mode anti-sway controller of Lin & Wu 2026 at its start values
        (law = 1, the paper's printed epsilon = 0.1). A sampled controller: each step reads
        the inputs at its start and holds the computed force F until the next step.

        Inputs (fmu_controller_in.csv, every 1 ms): the plant outputs x, v, theta, omega,
        F_applied of the closed loop with fmu_plant.fmu at its start values, recorded by the
        project's Rust reference runner (Gauss-Seidel, 1 ms), to 12 significant digits.
        Reference (fmu_controller_ref.csv, every 10 ms): F, x_ref, e as the FMU shows them
        after each step (0 before the first).
        Run: 0 to {stop} s, communication step 1 ms (fmu_controller_ref.opt).
        """),
}


def run_fmpy(model_dir, model, inputs, outputs, times):
    signals = read_csv(model_dir / f"{model}_in.csv")
    result = simulate_fmu(
        str(model_dir / f"{model}.fmu"), start_time=START, stop_time=STOP, output_interval=STEP,
        input=signals, output=outputs,
    )
    return sample(result["time"], [result[o] for o in outputs], times)


def run_libcosim(model_dir, model, inputs, outputs, times):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    path = model_dir / f"{model}.fmu"
    variables = {v.name: v.valueReference for v in read_model_description(str(path)).modelVariables}
    signals = read_csv(model_dir / f"{model}_in.csv")
    n = int(round((STOP - START) / STEP))
    execution = CosimExecution.from_step_size(step_size=round(STEP * 1e9))
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name=model))
    override = CosimManipulator.create_override()
    execution.add_manipulator(override)
    observer = CosimObserver.create_time_series(buffer_size=n + 2)
    execution.add_observer(observer)
    in_vrs = [variables[i] for i in inputs]
    for o in outputs:
        assert observer.start_time_series(index, variables[o], CosimVariableType.REAL)
    # The inputs at t_k, set by the override manipulator before the step from t_k.
    for k in range(n):
        t = START + k * STEP
        values = [float(np.interp(t, signals["time"], signals[i])) for i in inputs]
        assert override.slave_real_values(index, in_vrs, values)
        assert execution.step(1), f"libcosim failed at t = {t}"
    t = START + np.arange(n + 1) * STEP
    return sample(t, [libcosim_samples(observer, index, variables[o], n) for o in outputs], times)


def sample(t, columns, times):
    """The columns at the reference's times (communication points of the run)."""
    idx = np.searchsorted(t, times - 1e-9)
    assert np.allclose(t[idx], times, atol=1e-9), "the run misses reference times"
    return [c[idx] for c in columns]


def main(tree, run_fmu, fmus=FMU_DIR):
    check_start_values()
    if tree.exists():
        shutil.rmtree(tree)
    model_dirs = write_fmus(tree, crate_version(), fmus)
    importers = {
        ("fmpy", fmpy.__version__): run_fmpy,
        ("rust-fmi", fmi_crate_version()): None,
        ("libcosim", importlib.metadata.version("libcosimpy")): run_libcosim,
    }
    verdicts = []
    for (importer, importer_version), run in importers.items():
        for model, (inputs, outputs) in MODELS.items():
            model_dir = model_dirs[model]
            result_dir = (tree / "results" / "2.0" / "cs" / "linux64" / importer / importer_version
                          / TOOL / crate_version() / model)
            result_dir.mkdir(parents=True)
            out = result_dir / f"{model}_out.csv"
            ref = read_csv(model_dir / f"{model}_ref.csv")
            if run is None:
                subprocess.run([str(run_fmu), str(model_dir), str(out)], check=True)
            else:
                columns = run(model_dir, model, inputs, outputs, ref["time"])
                write_csv(out, ["time", *outputs], [ref["time"], *columns], "%.12g")
            result = read_csv(out)
            problem = validate_result(result=result, reference=ref, t_start=START, t_stop=STOP)
            (result_dir / ("passed" if problem is None else "failed")).touch()
            worst = max(float(np.max(np.abs(result[o] - ref[o]) / max(1.0, np.max(np.abs(ref[o])))))
                        for o in outputs)
            verdicts.append((importer, importer_version, model, problem, worst))
    # The signal check can fail: the plant's reference with the cart's travel halved is refused.
    ref = read_csv(model_dirs["fmu_plant"] / "fmu_plant_ref.csv")
    wrong = ref.copy()
    wrong["x"] *= 0.5
    refusal = validate_result(result=wrong, reference=ref, t_start=START, t_stop=STOP)
    assert refusal is not None, "fmpy's validation accepts a result with half the travel"
    fmu_count, result_count, problems = validate_repo(str(tree))
    print("| importer | model | verdict | largest deviation from the reference (of its peak) |")
    print("|---|---|---|---|")
    for importer, importer_version, model, problem, worst in verdicts:
        verdict = "passed" if problem is None else f"failed: {problem}"
        print(f"| {importer} {importer_version} | {model} | {verdict} | {worst:.2g} |")
    print(f"\nfmpy.cross_check.validate_vendor_repo: {len(problems)} problems found in {tree}; "
          f"validated {fmu_count} FMUs and {result_count} results")
    for problem in problems:
        print(problem)
    failed = [v for v in verdicts if v[3] is not None]
    if problems or failed:
        sys.exit(1)


def crate_version():
    return read_model_description(str(FMU_DIR / "fmu_plant.fmu")).version


def fmi_crate_version():
    lock = (Path(__file__).resolve().parents[2] / "Cargo.lock").read_text()
    block = lock.split('name = "fmi"\n', 1)[1]
    return block.split('version = "', 1)[1].split('"', 1)[0]


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(Path(sys.argv[1]), Path(sys.argv[2]), *map(Path, sys.argv[3:]))
