"""fmpy's CVode given the FMU's own Jacobian: `with fmu_jacobian(md): simulate_fmu(...)`
runs fmpy's Model Exchange loop unchanged, with its CVode solver told (CVodeSetJacFn) to
take ∂der/∂states from the FMU's directional derivatives (one call per column) instead
of its difference quotients. fmpy binds neither CVodeSetJacFn nor SUNDenseMatrix_Data:
both are bound here against fmpy's own SUNDIALS libraries. A thin client: every entry is
the FMU's.

`python cvode_jacobian.py [ROUNDS]` times the nominal closed loop's plant both ways, side
by side (medians of ROUNDS, default 7), counts the FMU calls, and measures both runs'
error against SciPy's DOP853 on the FMU's own right-hand side (`reference_run`).
"""

import contextlib
import ctypes
import sys
import time

import fmpy.sundials
from fmpy.sundials.libraries import sundials_cvode, sundials_sunmatrixdense
from fmpy.sundials.sundials_matrix import SUNMatrix
from fmpy.sundials.sundials_nvector import N_Vector
from fmpy.sundials.sundials_types import realtype

# int (*CVLsJacFn)(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void *user_data,
#                  N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
CVLsJacFn = ctypes.CFUNCTYPE(
    ctypes.c_int, realtype, N_Vector, N_Vector, SUNMatrix, ctypes.c_void_p, N_Vector, N_Vector, N_Vector
)
CVodeSetJacFn = sundials_cvode.CVodeSetJacFn
CVodeSetJacFn.argtypes = [ctypes.c_void_p, CVLsJacFn]
CVodeSetJacFn.restype = ctypes.c_int
SUNDenseMatrix_Data = sundials_sunmatrixdense.SUNDenseMatrix_Data
SUNDenseMatrix_Data.argtypes = [SUNMatrix]
SUNDenseMatrix_Data.restype = ctypes.POINTER(realtype)


def state_references(md):
    """The value references of the continuous states and of their derivatives, in the
    order of the state vector."""
    derivatives = [u.variable for u in md.derivatives]
    return [d.derivative.valueReference for d in derivatives], [d.valueReference for d in derivatives]


@contextlib.contextmanager
def fmu_jacobian(md, counts=None, jacobian=True):
    """Within, fmpy's CVode takes its Jacobian from the FMU (model description `md`);
    `counts`, a dict, gets the number of Jacobians and of derivative evaluations (with
    `jacobian=False` only counted: CVode's own difference quotients)."""
    states, derivatives = state_references(md)
    n = len(states)
    original = fmpy.sundials.CVodeSolver
    counts = counts if counts is not None else {}
    counts.update(jacobians=0, derivatives=0)

    class Solver(original):
        def __init__(self, **kwargs):
            get_dx = kwargs["get_dx"]

            def counted(*args):
                counts["derivatives"] += 1
                return get_dx(*args)

            kwargs["get_dx"] = counted
            super().__init__(**kwargs)
            fmu = get_dx.__self__
            three = md.fmiVersion.startswith("3")

            def jac(t, y, fy, matrix, user_data, tmp1, tmp2, tmp3):
                counts["jacobians"] += 1
                self.set_time(t)
                self.set_x(fmpy.sundials.NV_DATA_S(y), self.nx)
                data = SUNDenseMatrix_Data(matrix)
                for j, known in enumerate(states):
                    if three:
                        column = fmu.getDirectionalDerivative(derivatives, [known], [1.0], n)
                    else:
                        column = fmu.getDirectionalDerivative(derivatives, [known], [1.0])
                    for i, value in enumerate(column):
                        data[j * n + i] = value  # column-major
                return 0

            self.jac_ = CVLsJacFn(jac)
            if jacobian and CVodeSetJacFn(self.cvode_mem, self.jac_) != 0:
                raise RuntimeError("CVodeSetJacFn failed")

    fmpy.sundials.CVodeSolver = Solver
    try:
        yield counts
    finally:
        fmpy.sundials.CVodeSolver = original


def recorded_force(case, seconds):
    """The first `seconds` of the closed loop of `case` (the proposed controller,
    Gauss-Seidel) as recorded by the Rust master: the sample times and forces."""
    from crane_master import recorded

    run = recorded(case, "proposed_eps0.1")
    h = run["t"][1] - run["t"][0]
    return run[: int(round(seconds / h)) + 1], h


def cvode_run(path, case="nominal", rtol=1e-10, seconds=20.0):
    """The plant of `case`'s closed loop under fmpy's CVode over its first `seconds`: the
    recorded force held per step, as `tests/python/test_fmi3_model_exchange.py` runs
    it; returns the recorded run and the result at its sample times."""
    import numpy as np
    from fmpy import simulate_fmu

    from crane_master import CASES

    run, h = recorded_force(case, seconds)
    t, force = run["t"][:-1], run["F"][:-1]
    times = np.append(np.repeat(t, 2)[1:], t[-1] + h)
    held = np.append(np.repeat(force, 2)[:-1], force[-1])
    zero = np.zeros_like(held)
    signal = np.array(
        list(zip(times, held, zero, zero)),
        dtype=[("time", float), ("F", float), ("d1_ext", float), ("d2_ext", float)],
    )
    result = simulate_fmu(
        path,
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=rtol,
        stop_time=t[-1] + h,
        output_interval=h,
        input=signal,
        start_values=CASES[case],
        output=["x", "theta"],
    )
    last = np.append(np.diff(result["time"]) > 0, True)
    return run, result[last]


def reference_run(path, case="nominal", seconds=2.0, rtol=1e-13):
    """An integrator nobody here wrote on the FMU's own right-hand side: SciPy's DOP853
    (`solve_ivp`, rtol `rtol`, atol rtol·1e-3) over each step of the recorded force, from
    the FMU's Model Exchange instance (fmpy's setContinuousStates, getDerivatives): x and
    theta at the sample times."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from crane_master import CASES
    from linearize import Plant

    run, h = recorded_force(case, seconds)
    plant = Plant(path, 2, CASES[case])
    buffer, dx = (ctypes.c_double * 4)(), (ctypes.c_double * 4)()
    plant.fmu.getContinuousStates(buffer, 4)
    y = np.array(buffer)

    def rhs(t, state):
        plant.fmu.setTime(t)
        plant.fmu.setContinuousStates((ctypes.c_double * 4)(*state), 4)
        plant.fmu.getDerivatives(dx, 4)
        return np.array(dx)

    x, theta = [y[0]], [y[2]]
    for k in range(len(run) - 1):
        plant.set({"F": float(run["F"][k])})
        t0 = run["t"][k]
        y = solve_ivp(rhs, (t0, t0 + h), y, method="DOP853", rtol=rtol, atol=rtol * 1e-3).y[:, -1]
        x.append(y[0])
        theta.append(y[2])
    plant.free()
    return np.array(x), np.array(theta)


def main(argv):
    import statistics
    from pathlib import Path

    from fmpy import read_model_description

    rounds = int(argv[1]) if len(argv) > 1 else 7
    path = str(Path(__file__).resolve().parents[2] / "target/fmu/fmu_plant.fmu")
    md = read_model_description(path)
    labels = {False: "CVode's difference quotients", True: "the FMU's Jacobian"}
    times = {j: [] for j in labels}
    counts = {j: {} for j in labels}
    for _ in range(rounds):
        for j in labels:
            start = time.perf_counter()
            with fmu_jacobian(md, counts[j], jacobian=j):
                cvode_run(path)
            times[j].append(time.perf_counter() - start)
    import numpy as np

    reference = dict(zip(("x", "theta"), reference_run(path, seconds=20.0)))
    errors = {}
    for j in labels:
        with fmu_jacobian(md, {}, jacobian=j):
            _, result = cvode_run(path)
        errors[j] = max(np.max(np.abs(result[n] - reference[n])) for n in ("x", "theta"))
    base = statistics.median(times[False])
    for j, label in labels.items():
        m = statistics.median(times[j])
        print(
            f"{label}: median {m:.3f} s over {rounds} rounds, side by side "
            f"({m / base:.3f} x the difference quotients); {counts[j]['derivatives']} derivative "
            f"calls, {counts[j]['jacobians']} Jacobians from the FMU (the last round); "
            f"max |error| of x, theta against DOP853 {errors[j]:.4e}"
        )


if __name__ == "__main__":
    main(sys.argv)
