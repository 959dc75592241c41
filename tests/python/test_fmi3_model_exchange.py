"""FMI 3.0 Co-Simulation (both FMUs) and Model Exchange (the plant, FMI 2.0 and 3.0)
through fmpy: validation, simulate_fmu on every new FMU and interface, the FMI 3.0
closed loop bit for bit against the FMI 2.0 one, and the Model Exchange plant under
fmpy's CVode and Euler against the Co-Simulation plant."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, packaged
from crane_master import CASES, METHODS, recorded

FMI3 = FMU_DIR / "fmi3"


def fmi3(model_identifier):
    packaged(model_identifier)  # the FMI 2.0 FMU of the same library is current
    path = FMI3 / f"{model_identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/package.sh first")
    return str(path)


@pytest.mark.parametrize("model_identifier", ["fmu_plant", "fmu_controller"])
def test_fmpy_validates_the_fmi3_fmus_with_no_problem(model_identifier):
    assert validate_fmu(fmi3(model_identifier)) == []


@pytest.mark.parametrize(
    "path, interface",
    [
        (lambda: fmi3("fmu_plant"), "CoSimulation"),
        (lambda: fmi3("fmu_controller"), "CoSimulation"),
        (lambda: fmi3("fmu_plant"), "ModelExchange"),
        (lambda: packaged("fmu_plant"), "ModelExchange"),
    ],
    ids=["fmi3-plant-cs", "fmi3-controller-cs", "fmi3-plant-me", "fmi2-plant-me"],
)
def test_simulate_fmu_runs_every_new_fmu_and_interface(path, interface):
    plant = "plant" in path()
    result = simulate_fmu(
        path(),
        fmi_type=interface,
        stop_time=2.0,
        output_interval=0.1,
        start_values={"theta0": 0.1} if plant else {},
    )
    assert len(result) == 21 and result["time"][-1] == pytest.approx(2.0)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), name
    if plant:
        # A free swing from 0.1 rad: the angle changes sign within 2 s.
        assert result["theta"].min() < 0 < result["theta"].max()


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", CASES)
def test_the_fmi3_closed_loop_is_the_fmi2_one_bit_for_bit(case, method):
    fmi2 = recorded(case, method)
    fmi3_run = recorded(case, method, standard=3)
    for name in fmi2.dtype.names:
        a, b = fmi2[name], fmi3_run[name]
        same = (a.view(np.uint64) == b.view(np.uint64)) | (np.isnan(a) & np.isnan(b))
        assert same.all(), f"{name} differs at {np.count_nonzero(~same)} points"


def zero_order_hold(t, values, name):
    """An fmpy input that holds `values[k]` over [t_k, t_k+1): each t_k > 0 appears twice,
    the value before and after the jump, as the Co-Simulation plant holds its input."""
    h = t[1] - t[0]
    times = np.append(np.repeat(t, 2)[1:], t[-1] + h)
    held = np.append(np.repeat(values, 2)[:-1], values[-1])
    return np.array(list(zip(times, held)), dtype=[("time", float), (name, float)])


@pytest.fixture(scope="module")
def recorded_loop():
    """The nominal case under the paper's law through the FMI 2.0 Co-Simulation FMUs:
    the force the controller applied at each t_k and the plant's state."""
    return recorded("nominal", "proposed_eps0.1")


@pytest.mark.parametrize("standard", [2, 3])
def test_model_exchange_under_cvode_reproduces_the_co_simulation_plant(recorded_loop, standard):
    run = recorded_loop
    t, force = run["t"][:-1], run["F"][:-1]
    path = packaged("fmu_plant") if standard == 2 else fmi3("fmu_plant")
    result = simulate_fmu(
        path,
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-10,
        stop_time=t[-1] + (t[1] - t[0]),
        output_interval=t[1] - t[0],
        input=zero_order_hold(t, force, "F"),
        start_values=CASES["nominal"],
        output=["x", "theta"],
    )
    # fmpy records both sides of each input jump: keep the last row of each time.
    last = np.append(np.diff(result["time"]) > 0, True)
    times, x, theta = result["time"][last], result["x"][last], result["theta"][last]
    assert np.allclose(times, run["t"], atol=1e-9)
    dx = np.max(np.abs(x - run["x"]))
    dtheta = np.max(np.abs(theta - run["theta"]))
    print(f"FMI {standard}.0 Model Exchange (CVode, rtol 1e-10) vs Co-Simulation over 20 s: "
          f"max |dx| = {dx:.2e} m, max |dtheta| = {dtheta:.2e} rad")
    assert dx <= 1e-6 and dtheta <= 1e-6


def euler_error(path, step):
    """The end-point error of fmpy's explicit Euler at `step` against CVode at rtol 1e-12:
    a free swing from 0.3 rad with the paper's friction and drag over 1 s."""
    common = dict(fmi_type="ModelExchange", stop_time=1.0,
                  start_values={"theta0": 0.3, "v0": 0.2, "disturbance": 2}, output=["x", "theta"])
    exact = simulate_fmu(path, solver="CVode", relative_tolerance=1e-12, output_interval=0.05, **common)[-1]
    # fmpy's Euler takes one step per output interval.
    euler = simulate_fmu(path, solver="Euler", step_size=step, output_interval=step, **common)[-1]
    return math.hypot(euler["x"] - exact["x"], euler["theta"] - exact["theta"])


@pytest.mark.parametrize("standard", [2, 3])
def test_explicit_euler_converges_at_first_order(standard):
    path = packaged("fmu_plant") if standard == 2 else fmi3("fmu_plant")
    steps = [2e-3, 1e-3, 5e-4]
    errors = [euler_error(path, h) for h in steps]
    orders = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
    print(f"FMI {standard}.0 Euler: errors {['%.3e' % e for e in errors]}, orders {['%.3f' % p for p in orders]}")
    for p in orders:
        assert 0.9 <= p <= 1.1, orders


@pytest.mark.parametrize("model_identifier", ["fmu_plant", "fmu_controller"])
def test_fmi3_serialized_states_continue_bit_identically(model_identifier):
    from crane_master import Slave

    s = Slave.load(model_identifier, "round-trip", standard=3)
    try:
        inputs = s.vr(["F"] if model_identifier == "fmu_plant" else ["x", "theta"])
        outputs = s.vr(["x", "theta", "F_applied"] if model_identifier == "fmu_plant" else ["F", "x_ref"])
        s.initialize(10.0)

        def run(k0, n):
            rows = []
            for k in range(k0, k0 + n):
                s.set(inputs, [10.0 * math.sin(k * 1e-3)] * len(inputs))
                s.step(k * 1e-3, 1e-3)
                rows.append(s.get(outputs))
            return np.array(rows)

        run(0, 500)
        bytes_ = s.fmu.serializeFMUState(s.fmu.getFMUState())
        first = run(500, 500)
        s.fmu.setFMUState(s.fmu.deserializeFMUState(bytes_))
        again = run(500, 500)
        assert first.view(np.uint64).tolist() == again.view(np.uint64).tolist()
    finally:
        s.free()
