"""The closed loop as the SSP file, run by fmpy's simulate_ssp (a Jacobi master: every
FMU steps, then values are exchanged; coupled inputs start at 0). Load cases are an SSV
parameter set on the plant; methods set the controller's law and trajectory preset. The
SSP's own parameter sets (`resources/*.ssv`) are read with fmpy's SSV reader."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssv

from crane_master import CASES, H, METHODS, STEPS

SSP = Path(__file__).resolve().parents[2] / "target" / "fmu" / "crane.ssp"


def shipped_set(name, component):
    """(component, name, value) of the parameter set `resources/<name>.ssv` of the SSP,
    validated against the SSV schema by fmpy."""
    return [(component, p.name, p.value) for p in read_ssv(str(SSP), resource=f"resources/{name}.ssv").parameters]


def run_ssp(case, method, steps=STEPS, h=H, extra=()):
    """Returns t, x, theta, F_applied at t_0 … t_steps (the plant starts at rest at 0);
    `method` a key of METHODS or None (the controller's defaults), then `extra`
    (component, name, value) on top."""
    values = [("plant", k, v) for k, v in CASES[case].items()]
    values += [("controller", k, v) for k, v in (METHODS[method] if method else {}).items()]
    values += list(extra)
    parameters = [SimpleNamespace(name=f"{c}.{k}", value=v) for c, k, v in values]
    r = simulate_ssp(
        str(SSP), stop_time=steps * h, step_size=h, parameter_set=SimpleNamespace(parameters=parameters)
    )
    # Row k holds the values after the step from t_k, i.e. at t_{k+1}.
    t = np.concatenate(([0.0], r["time"] + h))
    return {
        "t": t,
        "x": np.concatenate(([0.0], r["plant.x"])),
        "theta": np.concatenate(([0.0], r["plant.theta"])),
        "F": np.concatenate((r["controller.F"], [np.nan])),
    }
