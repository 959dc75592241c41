"""Each FMU alone in fmpy: the validators find no problem (fmpy's and fmutool's), every
choice parameter says what its codes mean, and simulate_fmu runs it."""

import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

H = 1e-3


def test_validator_finds_no_problem(plant_fmu, controller_fmu):
    for fmu in (plant_fmu, controller_fmu):
        assert validate_fmu(fmu) == [], fmu


def test_fmutool_check_finds_no_semantic_error(plant_fmu, controller_fmu):
    # fmu-manipulation-toolbox's checker: XSD conformity, then its semantic checks.
    fmutool = Path(sys.executable).parent / "fmutool"
    for fmu in (plant_fmu, controller_fmu):
        run = subprocess.run([str(fmutool), "-input", fmu, "-check"], capture_output=True, text=True)
        out = run.stdout + run.stderr
        assert run.returncode == 0, out
        assert "This FMU seems to be compliant with FMI-2.0." in out, out
        assert "No semantic error against the FMI-2 standard." in out, out
        flagged = [line for line in out.splitlines() if line.startswith(("ERROR", "WARNING"))]
        assert flagged == [], flagged


def test_choices_are_integers_that_say_what_each_code_means(plant_fmu, controller_fmu):
    # Integer (not Enumeration: libcosim and Ecos skip those) with min 1, max n, whose
    # description (what fmpy shows) and declared type's description (which fmpy does not
    # read) give every code and its meaning.
    expected = {"disturbance": ["none", "paper"], "law": ["tde_smc", "wu", "lei"],
                "force_source": ["applied", "own_output", "none"], "wu_reading": ["literal", "product", "split"],
                "lei_reading": ["gains_on_cart", "gains_on_chi"],
                "estimator": ["measured", "kalman", "levant"], "switching": ["sign", "sat", "tanh"]}
    seen = {}
    for fmu in (plant_fmu, controller_fmu):
        md = read_model_description(fmu)
        with zipfile.ZipFile(fmu) as z:
            xml = ElementTree.fromstring(z.read("modelDescription.xml"))
        types = {t.get("name"): t.get("description") for t in xml.iter("SimpleType")}
        for v in md.modelVariables:
            if v.declaredType is None or v.name not in expected:
                continue
            assert v.type == "Integer", v.name
            items = expected[v.name]
            assert (int(v.min), int(v.max)) == (1, len(items)), v.name
            for code, item in enumerate(items, start=1):
                assert f"{code} = {item}: " in v.description, v.description
                assert f"{code} = {item}: " in types[v.declaredType.name], v.name
            seen[v.name] = v.type
    assert set(seen) == set(expected)


def test_model_structure_has_no_direct_feedthrough(plant_fmu, controller_fmu):
    """The controller (Co-Simulation only): no output depends on an input. The plant's
    XML also serves Model Exchange: its outputs and derivatives list the knowns they
    depend on, the sparsity of its exact Jacobian (fmu-plant/tests/directional.rs checks
    that these are exactly the nonzero entries), as fmpy reads them."""
    for fmu in (plant_fmu, controller_fmu):
        md = read_model_description(fmu)
        outputs = [v for v in md.modelVariables if v.causality == "output"]
        assert [u.variable for u in md.outputs] == outputs
    controller = read_model_description(controller_fmu)
    assert all(u.dependencies == [] for u in controller.outputs)
    assert controller.modelExchange is None and controller.derivatives == []
    assert not controller.coSimulation.providesDirectionalDerivative
    plant = read_model_description(plant_fmu)
    assert plant.coSimulation.providesDirectionalDerivative
    assert plant.modelExchange.providesDirectionalDerivative
    states = {u.variable.derivative.name: u.variable for u in plant.derivatives}
    assert list(states) == ["x", "v", "theta", "omega"]
    assert [u.variable.name for u in plant.derivatives] == ["der(x)", "der(v)", "der(theta)", "der(omega)"]
    motion = ["F", "d1_ext", "d2_ext", "v", "theta", "omega"]
    expected = {
        "der(x)": ["v"], "der(v)": motion, "der(theta)": ["omega"], "der(omega)": motion,
        "x": ["x"], "v": ["v"], "theta": ["theta"], "omega": ["omega"],
        "x_meas": ["x"], "v_meas": ["v"], "theta_meas": ["theta"], "omega_meas": ["omega"],
        "d1": ["d1_ext", "v", "theta", "omega"], "d2": ["d2_ext", "v", "theta", "omega"],
        "F_applied": ["F"],
    }
    for u in plant.outputs + plant.derivatives:
        assert [d.name for d in u.dependencies] == expected[u.variable.name], u.variable.name


def force_step(plant_fmu, force, stop_time=5.0):
    signal = np.array(
        [(0.0, force, 0.0, 0.0), (stop_time, force, 0.0, 0.0)],
        dtype=[("time", float), ("F", float), ("d1_ext", float), ("d2_ext", float)],
    )
    return simulate_fmu(
        plant_fmu,
        stop_time=stop_time,
        step_size=H,
        output_interval=H,
        input=signal,
        output=["x", "v", "theta", "omega", "F_applied"],
    )


def test_plant_force_step_obeys_the_momentum_balance(plant_fmu):
    # Without disturbance the horizontal momentum (M + m) v + m L ω cos θ grows as F t.
    force, big_m, m, length = 10.0, 24.0, 8.0, 1.2
    r = force_step(plant_fmu, force)
    momentum = (big_m + m) * r["v"] + m * length * r["omega"] * np.cos(r["theta"])
    assert np.max(np.abs(momentum - force * r["time"])) < 1e-9
    assert np.all(r["F_applied"][1:] == force)
    assert r["theta"].min() < -0.01, "the payload lags behind the accelerating cart"


def test_controller_with_recorded_inputs(plant_fmu, controller_fmu):
    recorded = force_step(plant_fmu, 10.0, stop_time=2.0)
    signal = np.array(
        [tuple(row) for row in recorded[["time", "x", "v", "theta", "omega", "F_applied"]]],
        dtype=[(n, float) for n in ("time", "x", "v", "theta", "omega", "F_applied")],
    )
    r = simulate_fmu(
        controller_fmu,
        stop_time=2.0,
        step_size=H,
        output_interval=H,
        input=signal,
        start_values={"epsilon": 4.0},
        output=["F", "x_ref", "e", "N_hat"],
    )
    for name in ("F", "x_ref", "e", "N_hat"):
        assert np.all(np.isfinite(r[name])), name
    # The output after the step from t_k was computed from the inputs sampled at t_k.
    x_sampled = np.interp(r["time"][1:] - H, recorded["time"], recorded["x"])
    assert np.max(np.abs(r["e"][1:] - (x_sampled - r["x_ref"][1:]))) < 1e-9
    # x_ref is eq. (23): the smooth part plus k_θ times the trapezoidal ∫θ of the samples.
    t = recorded["time"][:-1]
    integral = np.concatenate(([0.0], np.cumsum(0.5 * H * (recorded["theta"][1:-1] + recorded["theta"][:-2]))))
    expected = smooth_reference(t, epsilon=4.0) + 3.5 * integral
    assert np.max(np.abs(r["x_ref"][1:] - expected)) < 1e-9


def smooth_reference(t, p_d=3.0, k_v=1.2, k_a=0.8, epsilon=4.0):
    """The smooth part of eq. (23), for the paper's trajectory parameters."""
    a = 2 * k_a * t / k_v - epsilon
    b = 2 * p_d * k_a / k_v**2
    return p_d / 2 + k_v**2 / (4 * k_a) * (np.log(np.cosh(a)) - np.log(np.cosh(a - b)))
