"""A Gauss–Seidel co-simulation master for the two crane FMUs, on fmpy's FMU2Slave
(FMI 2.0, target/fmu/) or FMU3Slave (FMI 3.0, target/fmu/fmi3/).

At each communication point t_k = k·h: read the plant's outputs, hand them to the
controller, step the controller (it samples them and computes F_k), hand F_k to the
plant and step the plant over [t_k, t_k + h]. That is the coupling of the Rust
reference runner's `Coupling::GaussSeidel`. Load cases change only plant parameters.
The controller reads the plant's sensors `x_meas`, `v_meas`, `theta_meas`, `omega_meas`
(exact unless the plant's sensor parameters are set, as the runner's measurement is); the results record
the plant's true state.
"""

from dataclasses import dataclass
import functools
from pathlib import Path
import shutil

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
H = 1e-3
STEPS = 20_000
P_D = 3.0

# Plant parameters of the paper's load cases (§6): only the plant changes.
CASES = {
    "nominal": {"m": 8.0, "L": 1.2, "disturbance": 1},
    "light-short": {"m": 2.0, "L": 0.8, "disturbance": 1},
    "heavy-long": {"m": 20.0, "L": 1.8, "disturbance": 1},
    "disturbed": {"m": 8.0, "L": 1.2, "disturbance": 2},
}
# Controller parameters of each method: the law, and the trajectory preset.
METHODS = {
    "proposed_eps0.1": {"law": 1, "epsilon": 0.1},
    "proposed_eps4": {"law": 1, "epsilon": 4.0},
    "wu": {"law": 2},
    "lei": {"law": 3},
}
SIGNALS = ["x", "v", "theta", "omega", "F_applied"]
# Plant output -> controller input.
COUPLING = [("x_meas", "x"), ("v_meas", "v"), ("theta_meas", "theta"), ("omega_meas", "omega"), ("F_applied", "F_applied")]


@dataclass
class Slave:
    """An instantiated FMU with its variables by name, of FMI `standard` 2 or 3."""

    fmu: object
    variables: dict
    unzipdir: str
    standard: int = 2

    @classmethod
    def load(cls, model_identifier, instance_name, standard=2, fmu_dir=FMU_DIR):
        directory = fmu_dir if standard == 2 else fmu_dir / "fmi3"
        path = str(directory / f"{model_identifier}.fmu")
        md = read_model_description(path)
        unzipdir = extract(path)
        kind = FMU2Slave if standard == 2 else FMU3Slave
        fmu = kind(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        fmu.instantiate()
        return cls(fmu, {v.name: v for v in md.modelVariables}, unzipdir, standard)

    def vr(self, names):
        return [self.variables[n].valueReference for n in names]

    def get(self, vrs):
        return self.fmu.getReal(vrs) if self.standard == 2 else self.fmu.getFloat64(vrs)

    def set(self, vrs, values):
        if self.standard == 2:
            self.fmu.setReal(vrs, values)
        else:
            self.fmu.setFloat64(vrs, values)

    def set_parameters(self, values):
        for name, value in values.items():
            variable = self.variables[name]
            if variable.type in ("Integer", "Enumeration", "Int32"):
                setter = self.fmu.setInteger if self.standard == 2 else self.fmu.setInt32
                setter([variable.valueReference], [int(value)])
            elif variable.type == "Boolean":
                # An .ssv read by fmpy gives "true"/"false".
                self.fmu.setBoolean([variable.valueReference], [value in (True, 1, "true", "1")])
            else:
                self.set([variable.valueReference], [float(value)])

    def initialize(self, stop):
        if self.standard == 2:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def run_gauss_seidel(case, method, steps=STEPS, h=H, extra=(), standard=2, fmu_dir=FMU_DIR):
    """Runs `case` with `method` (a key of METHODS, or None: the controller's defaults),
    then `extra` (instance, name, value) on top, through the FMUs of FMI `standard`
    (in `fmu_dir`, FMI 3.0 in its fmi3/); returns a structured array with one row per
    t_k, k = 0 … steps (the controller's F and x_ref at t_steps are NaN: never computed)."""
    plant = Slave.load("fmu_plant", "plant", standard, fmu_dir)
    controller = Slave.load("fmu_controller", "controller", standard, fmu_dir)
    slaves = {"plant": plant, "controller": controller}
    try:
        plant.set_parameters(CASES[case])
        controller.set_parameters(METHODS[method] if method else {})
        for instance, name, value in extra:
            slaves[instance].set_parameters({name: value})
        for s in (plant, controller):
            s.initialize(steps * h)
        y_out = plant.vr(SIGNALS)
        coupled_out, u_in = plant.vr([o for o, _ in COUPLING]), controller.vr([i for _, i in COUPLING])
        force_out, force_in = controller.vr(["F", "x_ref"]), plant.vr(["F"])
        rows = np.full((steps + 1, 8), np.nan)
        for k in range(steps):
            t = k * h
            y = plant.get(y_out)
            controller.set(u_in, plant.get(coupled_out))
            controller.step(t, h)
            force, x_ref = controller.get(force_out)
            plant.set(force_in, [force])
            plant.step(t, h)
            rows[k] = [t, *y, force, x_ref]
        rows[steps, :6] = [steps * h, *plant.get(y_out)]
    finally:
        plant.free()
        controller.free()
    names = ["t", *SIGNALS, "F", "x_ref"]
    return np.rec.fromarrays(rows.T, names=names)


@functools.cache
def recorded(case, method, standard=2):
    """`run_gauss_seidel(case, method, standard=standard)`, run once per test session
    (several tests compare against the same run; never a benchmark's)."""
    run = run_gauss_seidel(case, method, standard=standard)
    run.flags.writeable = False
    return run


def metrics(t, x, theta, band, p_d=P_D):
    """t_s, M_p, θ_max, E_ss as defined in SPEC §4 (and crane::metrics)."""
    outside = np.nonzero(np.abs(x - p_d) > band * abs(p_d))[0]
    if outside.size == 0:
        t_s = t[0]
    elif outside[-1] + 1 < len(t):
        t_s = t[outside[-1] + 1]
    else:
        t_s = None
    return {
        "t_s": t_s,
        "M_p": max(0.0, (np.max(x) - p_d) / p_d) * 100.0,
        "theta_max": np.degrees(np.max(np.abs(theta))),
        "E_ss": abs(x[-1] - p_d),
    }


def band(case):
    """Settling band: 2 % in Table 1, 5 % in Table 2 (disturbed)."""
    return 0.05 if case == "disturbed" else 0.02
