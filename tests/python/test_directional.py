"""The plant's directional derivatives through fmpy (issue 30), checked against what
nobody here wrote: central differences of the FMU's own derivatives and outputs, taken
by fmpy's calls (setContinuousStates, setReal, getDerivatives, getReal), and the
textbook poles of the crane at the hanging rest. FMI 2.0 and 3.0 Model Exchange, and
FMI 3.0's adjoint; with respect to the parameters M, m, L, g against instances with them
moved, and in Initialization Mode with respect to the parameters the states start from.

The tolerance of a difference quotient is its own error estimate: the central
differences D(h) and D(h/2) differ by about 3/4 of D(h)'s O(h²) truncation error, so
|D(h/2) - D(h)| bounds the error of D(h/2); rounding, eps * (1 + |f|) / h, is added. An
exact derivative must lie within 10 times that (near rest the friction's tanh(50 v)
makes the third derivative large, which the estimate follows).
"""

import json
import math
import subprocess

import numpy as np
import pytest

from conftest import FMU_DIR, ROOT, packaged
from crane_master import CASES
from linearize import DERIVATIVES, INPUTS, KNOWNS, OUTPUTS, PARAMETERS, STATES

UNKNOWNS = DERIVATIVES + OUTPUTS

POINTS = [
    [0.5, 0.4, 0.2, -0.3, 12.0, 1.5, -0.25],
    [-1.0, -1.2, -0.6, 0.9, -40.0, 0.0, 0.2],
    # Near rest, where the friction's tanh(50 v) is steepest.
    [3.0, 1e-3, 1e-3, 0.0, 0.5, 0.0, 0.0],
    [3.0, -2e-4, 0.0, 2e-3, 0.0, 0.0, 0.0],
]
# The paper's three load cases.
LOADS = [(c["m"], c["L"]) for name, c in CASES.items() if name != "disturbed"]


class Plant:
    """The plant's Model Exchange instance through fmpy (`linearize.Plant`), and every
    unknown at a point."""

    def __init__(self, standard, disturbance=2, m=8.0, length=1.2, initialized=True, **parameters):
        import linearize

        path = packaged("fmu_plant") if standard == 2 else str(FMU_DIR / "fmi3" / "fmu_plant.fmu")
        self.inner = linearize.Plant(
            path, standard, {"disturbance": disturbance, "m": m, "L": length, **parameters}, initialized
        )
        self.md, self.vr, self.fmu = self.inner.md, self.inner.vr, self.inner.fmu

    def place(self, p):
        self.inner.place(p)

    def unknowns(self, p):
        self.place(p)
        return self.inner.get(UNKNOWNS)

    def matrix(self, unknowns=UNKNOWNS, knowns=KNOWNS):
        return self.inner.matrix(unknowns, knowns)

    def free(self):
        self.inner.free()


@pytest.fixture(params=[2, 3], ids=["fmi2", "fmi3"])
def standard(request):
    return request.param


@pytest.mark.parametrize("disturbance", [1, 2], ids=["frictionless", "paper"])
def test_every_entry_agrees_with_central_differences_of_the_fmu(standard, disturbance):
    plant = Plant(standard, disturbance)
    checked = 0
    for p in POINTS:
        plant.place(p)
        exact = plant.matrix()
        for k in range(len(KNOWNS)):
            def at(h):
                q = list(p)
                q[k] += h
                return plant.unknowns(q)

            def diff(h):
                return (at(h) - at(-h)) / (2 * h)

            h = 1e-5
            coarse, fine, f = diff(h), diff(h / 2), at(0.0)
            error = np.abs(fine - coarse) + 4 * np.finfo(float).eps * (1 + np.abs(f)) / h
            bad = np.abs(exact[:, k] - fine) > 10 * error + 1e-9 * np.abs(fine)
            assert not bad.any(), [
                (UNKNOWNS[u], KNOWNS[k], exact[u, k], fine[u], error[u]) for u in np.flatnonzero(bad)
            ]
            checked += len(UNKNOWNS)
    plant.free()
    assert checked == len(POINTS) * len(KNOWNS) * len(UNKNOWNS)


def central(at, h=1e-5):
    """The central difference of `at` (a function of the step) at h/2 and its error
    estimate (the module's docstring)."""
    coarse = (at(h) - at(-h)) / (2 * h)
    fine = (at(h / 2) - at(-h / 2)) / h
    return fine, np.abs(fine - coarse) + 4 * np.finfo(float).eps * (1 + np.abs(at(0.0))) / h


@pytest.mark.parametrize("disturbance", [1, 2], ids=["frictionless", "paper"])
def test_the_parameters_columns_agree_with_central_differences_over_instances(standard, disturbance):
    """∂unknowns/∂(M, m, L, g) in Continuous-Time Mode against central differences of the
    unknowns of instances initialised with the parameter moved (a fixed parameter cannot
    be set after initialisation)."""
    nominal = {"M": 24.0, "m": 8.0, "L": 1.2, "g": 9.8}
    plant = Plant(standard, disturbance)
    for k, name in enumerate(PARAMETERS):
        moved = {}

        def at(h):
            if h not in moved:
                p = {**nominal, name: nominal[name] + h}
                moved[h] = Plant(standard, disturbance, p.pop("m"), p.pop("L"), **p)
            return np.array([moved[h].unknowns(q) for q in POINTS])

        fine, error = central(at)
        nonzero = False
        for i, q in enumerate(POINTS):
            plant.place(q)
            exact = plant.matrix(UNKNOWNS, [name])[:, 0]
            bad = np.abs(exact - fine[i]) > 10 * error[i] + 1e-9 * np.abs(fine[i])
            assert not bad.any(), [(UNKNOWNS[u], name, exact[u], fine[i][u]) for u in np.flatnonzero(bad)]
            nonzero |= bool(np.any(exact != 0))
        assert nonzero, f"every partial with respect to {name} is 0"
        for p in moved.values():
            p.free()
    plant.free()


def test_in_initialization_mode_the_initial_unknowns_depend_on_the_parameters(standard):
    """In Initialization Mode (FMI 2.0.5 §2.2.8: the knowns are the inputs and the
    variables with initial = exact): the initial unknowns against central differences of
    themselves with the parameter or input set again, on the same instance; the
    integrator's and the drive's parameters enter none (exactly 0)."""
    start = {"v0": 0.3, "theta0": 0.2, "omega0": -0.4, "F": 5.0}
    plant = Plant(standard, disturbance=2, initialized=False)
    plant.inner.set(start)
    knowns = ["x0", "v0", "theta0", "omega0", "F", "d1_ext", "d2_ext"] + PARAMETERS
    exact = plant.matrix(UNKNOWNS, knowns)
    for k, name in enumerate(knowns):
        value = start.get(name, 0.0 if name in INPUTS else plant.inner.value(name))

        def at(h):
            plant.inner.set({name: value + h})
            return plant.inner.get(UNKNOWNS)

        fine, error = central(at)
        plant.inner.set({name: value})
        bad = np.abs(exact[:, k] - fine) > 10 * error + 1e-9 * np.abs(fine)
        assert not bad.any(), [(UNKNOWNS[u], name, exact[u, k], fine[u]) for u in np.flatnonzero(bad)]
    assert exact[UNKNOWNS.index("der(v)"), knowns.index("theta0")] != 0
    zero = plant.matrix(UNKNOWNS, ["h_max", "tau_drive", "F_drive_max", "dF_drive_max", "dead_time"])
    assert (zero == 0).all()
    plant.free()


def test_both_standards_give_the_same_bits_and_the_adjoint_is_the_transpose():
    fmi2, fmi3 = Plant(2), Plant(3)
    u = [fmi3.vr[n] for n in UNKNOWNS]
    k = [fmi3.vr[n] for n in KNOWNS]
    for p in POINTS:
        fmi2.place(p)
        fmi3.place(p)
        a, b = fmi2.matrix(), fmi3.matrix()
        assert (a.view(np.uint64) == b.view(np.uint64)).all()
        for i, unknown in enumerate(u):
            row = np.array(fmi3.fmu.getAdjointDerivative([unknown], k, [1.0], len(k)))
            assert (row.view(np.uint64) == b[i].view(np.uint64)).all(), UNKNOWNS[i]
    fmi2.free()
    fmi3.free()


@pytest.mark.parametrize(
    "m, length",
    LOADS + [tuple(v) for v in np.random.default_rng(30).uniform([0.5, 0.3], [60.0, 5.0], (5, 2))],
)
def test_at_the_hanging_rest_without_friction_the_poles_are_the_analytic_ones(standard, m, length):
    """A from the FMU's own directional derivatives, its eigenvalues against
    0, 0, ±j sqrt(g (M + m) / (M L)) to 1e-12 relative (M and g the FMU's)."""
    plant = Plant(standard, disturbance=1, m=m, length=length)
    big_m, g = plant.inner.value("M"), plant.inner.value("g")
    plant.place([0.0] * 7)
    a = plant.matrix(DERIVATIVES, STATES)
    poles = np.linalg.eigvals(a)
    w = math.sqrt(g * (big_m + m) / (big_m * length))
    swing = sorted(poles, key=lambda z: z.imag)
    assert abs(swing[0] - (-1j * w)) <= 1e-12 * w and abs(swing[-1] - 1j * w) <= 1e-12 * w, poles
    assert all(abs(z) <= 1e-12 * w for z in swing[1:3]), poles
    plant.free()


def test_the_linearize_command_writes_the_matrices_poles_and_bode_plots(tmp_path):
    """scripts/linearize.sh for the three load cases at the hanging rest: A, B, C, D as
    CSV and JSON equal to the FMU's directional derivatives, the poles the analytic ones,
    a PNG per case, and the page naming them; a bad argument is refused by name."""
    packaged("fmu_plant")
    run = subprocess.run(
        [str(ROOT / "scripts/linearize.sh"), str(tmp_path)], capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    page = (tmp_path / "index.html").read_text()
    for name, case in CASES.items():
        if name == "disturbed":
            continue
        folder = tmp_path / name
        result = json.loads((folder / "linearization.json").read_text())
        plant = Plant(2, disturbance=1, m=case["m"], length=case["L"])
        plant.place([0.0] * 7)
        for label, rows, columns in [
            ("A", DERIVATIVES, STATES),
            ("B", DERIVATIVES, INPUTS),
            ("C", OUTPUTS, STATES),
            ("D", OUTPUTS, INPUTS),
            ("P", DERIVATIVES, PARAMETERS),
        ]:
            expected = plant.matrix(rows, columns)
            assert np.array_equal(np.array(result[label]), expected), (name, label)
            csv = np.loadtxt(folder / f"{label}.csv", delimiter=",", skiprows=1, usecols=range(1, len(columns) + 1), ndmin=2)
            assert np.array_equal(csv, expected), (name, label)
        plant.free()
        p = result["parameters"]
        w = math.sqrt(p["g"] * (p["M"] + p["m"]) / (p["M"] * p["L"]))
        imag = sorted(im for _, im in result["poles"])
        assert abs(imag[0] + w) <= 1e-12 * w and abs(imag[-1] - w) <= 1e-12 * w, result["poles"]
        assert (folder / "bode.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f'<section id="{name}">' in page and f'src="{name}/bode.png"' in page
    bad = subprocess.run(
        [str(ROOT / "scripts/linearize.sh"), "--case", "nope", str(tmp_path)], capture_output=True, text=True
    )
    assert bad.returncode != 0 and "no load case nope" in bad.stderr


@pytest.mark.parametrize("case", ["nominal", "disturbed"])
def test_fmpys_cvode_with_the_fmus_jacobian_is_no_less_accurate_and_calls_the_rhs_less(case):
    """The plant of `case`'s closed loop under fmpy's CVode over its first 2 s (rtol
    1e-10, the recorded force held per step), once with CVode's difference quotients and
    once with the FMU's Jacobian (`cvode_jacobian.fmu_jacobian`), each against an
    integrator nobody here wrote, SciPy's DOP853 at rtol 1e-13 on the FMU's own
    right-hand side (`cvode_jacobian.reference_run`); the Co-Simulation plant against the
    same reference for scale. The time of both, side by side:
    `scripts/python/cvode_jacobian.py` (not a test)."""
    from fmpy import read_model_description

    from cvode_jacobian import cvode_run, fmu_jacobian, reference_run

    path = packaged("fmu_plant")
    md = read_model_description(path)
    reference = dict(zip(("x", "theta"), reference_run(path, case, seconds=2.0)))
    errors, counts = {}, {}
    for jacobian in (False, True):
        counts[jacobian] = {}
        with fmu_jacobian(md, counts[jacobian], jacobian=jacobian):
            run, result = cvode_run(path, case, seconds=2.0)
        errors[jacobian] = max(np.max(np.abs(result[n] - reference[n])) for n in ("x", "theta"))
    co_simulation = max(np.max(np.abs(run[n] - reference[n])) for n in ("x", "theta"))
    print(f"{case}: CVode vs DOP853 on the FMU: {errors[False]:.4e} with difference quotients, "
          f"{errors[True]:.4e} with the FMU's Jacobian (the Co-Simulation plant: {co_simulation:.2e}); "
          f"derivative calls {counts[False]['derivatives']} and {counts[True]['derivatives']}, "
          f"{counts[True]['jacobians']} Jacobians from the FMU")
    assert errors[True] <= 1e-6 and errors[True] <= errors[False] * (1 + 1e-3), errors
    assert co_simulation <= 1e-7, co_simulation
    assert counts[True]["jacobians"] > 0 and counts[False]["jacobians"] == 0
    assert counts[True]["derivatives"] < counts[False]["derivatives"], counts
