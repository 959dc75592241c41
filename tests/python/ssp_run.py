"""The closed loop as the SSP file, run by fmpy's simulate_ssp (a Jacobi master: every
FMU steps, then values are exchanged; coupled inputs start at 0). Load cases are an SSV
parameter set on the plant; methods set the controller's law and trajectory preset."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
from fmpy.ssp.simulation import simulate_ssp

from crane_master import CASES, H, METHODS, STEPS

SSP = Path(__file__).resolve().parents[2] / "target" / "fmu" / "crane.ssp"


def run_ssp(case, method, steps=STEPS, h=H):
    """Returns t, x, theta, F_applied at t_0 … t_steps (the plant starts at rest at 0)."""
    parameters = [SimpleNamespace(name=f"plant.{k}", value=v) for k, v in CASES[case].items()]
    parameters += [SimpleNamespace(name=f"controller.{k}", value=v) for k, v in METHODS[method].items()]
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
