"""The closed loop in the two OSP masters, as thin clients over the packaged FMUs:
libcosim (libcosimpy) and Ecos (ecospy). Both are Jacobi masters: every FMU steps from
t_k on the values exchanged at t_k, so a force computed at t_k reaches the plant one
step later, as in the Rust runner's Jacobi mode. Both give a coupled input the other
FMU's output before the first step (its initial value: the plant's initial state, the
controller's F = 0), which is what the runner hands over at t_0 too.

Each run returns the plant's x, v, theta, omega, F_applied at t_0 … t_n and the
controller's F computed at t_0 … t_{n−1}, aligned with `reference.trace(…, "jacobi")`.
Parameters are set by name with the type the FMU declares (choices are Integer codes).
"""

import ctypes
import os
import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from crane_master import CASES, COUPLING, H, METHODS, SIGNALS, STEPS

FMU_DIR = Path(__file__).resolve().parents[2] / "target" / "fmu"
PLANT, CONTROLLER = FMU_DIR / "fmu_plant.fmu", FMU_DIR / "fmu_controller.fmu"


def variables(path):
    return {v.name: v for v in read_model_description(str(path)).modelVariables}


def parameters(case, method, extra=()):
    """(instance, name, value) of a run: the load case on the plant, the method (a key of
    METHODS, or None: the controller's defaults) on the controller, then `extra`."""
    return (
        [("plant", k, v) for k, v in CASES[case].items()]
        + [("controller", k, v) for k, v in (METHODS[method] if method else {}).items()]
        + list(extra)
    )


def run_libcosim(case, method, steps=STEPS, h=H, extra=()):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(step_size=libcosim_ns(h))  # nanoseconds
    p = execution.add_local_slave(CosimLocalSlave(fmu_path=str(PLANT), instance_name="plant"))
    c = execution.add_local_slave(CosimLocalSlave(fmu_path=str(CONTROLLER), instance_name="controller"))
    pv, cv = variables(PLANT), variables(CONTROLLER)
    for out, inp in COUPLING:
        assert execution.connect_real_variables(p, pv[out].valueReference, c, cv[inp].valueReference) == 0
    assert execution.connect_real_variables(c, cv["F"].valueReference, p, pv["F"].valueReference) == 0
    return libcosim_run(execution, parameters(case, method, extra), steps, h)


def run_libcosim_ssp(ssd, case, steps=STEPS, h=H):
    """The system of `ssd` (an SSD file of the SSP, unpacked), loaded by libcosim's own
    SSP loader: its connections and its parameter bindings; the load case on top."""
    from libcosimpy.CosimExecution import CosimExecution

    execution = CosimExecution.from_ssp_file(str(ssd), step_size=libcosim_ns(h))
    return libcosim_run(execution, parameters(case, None), steps, h)


def libcosim_ns(h):
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)
    return round(h * 1e9)


def libcosim_run(execution, values, steps, h):
    """Sets `values` (instance, name, value) as initial values, runs `steps` steps and
    returns the observed signals (`aligned`)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver

    slaves = {
        name: (execution.slave_index_from_instance_name(name), variables(path))
        for name, path in (("plant", PLANT), ("controller", CONTROLLER))
    }
    for instance, name, value in values:
        index, declared = slaves[instance]
        v = declared[name]
        if v.type == "Integer":
            ok = execution.integer_initial_value(index, v.valueReference, int(value))
        else:
            ok = execution.real_initial_value(index, v.valueReference, float(value))
        assert ok, f"libcosim refused {instance}.{name} = {value}"
    (p, pv), (c, cv) = slaves["plant"], slaves["controller"]
    observer = CosimObserver.create_time_series(buffer_size=steps + 2)
    execution.add_observer(observer)
    observed = [(p, pv[n].valueReference) for n in SIGNALS] + [(c, cv["F"].valueReference)]
    for index, vr in observed:
        assert observer.start_time_series(index, vr, CosimVariableType.REAL)
    assert execution.simulate_until(steps * libcosim_ns(h)), "libcosim stopped early"
    series = [libcosim_samples(observer, index, vr, steps) for index, vr in observed]
    return aligned(series)


def libcosim_samples(observer, slave, vr, steps):
    """The Real samples of steps 0 … `steps` of a time-series observer, read with libcosim's
    own C call (libcosimpy's reader trims its buffer by counting zero step numbers, which
    drops the last sample whenever step 0 is among them)."""
    from ctypes import POINTER, c_double, c_int, c_int64, c_size_t, c_uint32

    from libcosimpy._internal import libcosimc
    from libcosimpy.CosimObserver import CosimObserver

    n = steps + 1
    values, step_numbers, times = (c_double * n)(), (c_int64 * n)(), (c_int64 * n)()
    read = libcosimc().cosim_observer_slave_get_real_samples
    read.argtypes = [POINTER(CosimObserver), c_int, c_uint32, c_int64, c_size_t,
                     c_double * n, c_int64 * n, c_int64 * n]
    read.restype = c_int64
    count = read(observer.ptr(), slave, vr, 0, n, values, step_numbers, times)
    assert count == n and list(step_numbers) == list(range(n)), f"libcosim recorded {count} of {n} samples"
    return np.array(values[:])


def run_ecos(case, method, steps=STEPS, h=H, extra=()):
    # ecospy's library needs libtbb.so.12, which PyPI's tbb installs into the venv's lib/.
    ctypes.CDLL(os.path.join(sys.prefix, "lib", "libtbb.so.12"), mode=ctypes.RTLD_GLOBAL)
    from ecospy.EcosSimulation import EcosSimulation
    from ecospy.EcosSimulationStructure import EcosSimulationStructure
    from ecospy.lib import EcosLib

    EcosLib.set_log_level("warn")
    structure = EcosSimulationStructure()
    structure.add_model("plant", str(PLANT))
    structure.add_model("controller", str(CONTROLLER))
    for out, inp in COUPLING:
        structure.make_real_connection(f"plant::{out}", f"controller::{inp}")
    structure.make_real_connection("controller::F", "plant::F")
    types = {"plant": variables(PLANT), "controller": variables(CONTROLLER)}
    values = {
        f"{instance}::{name}": int(value) if types[instance][name].type == "Integer" else float(value)
        for instance, name, value in parameters(case, method, extra)
    }
    structure.add_parameter_set("run", values)
    simulation = EcosSimulation(structure=structure, step_size=h)
    simulation.init(parameter_set="run")
    for identifier, value in values.items():
        read = simulation.get_integer(identifier) if isinstance(value, int) else simulation.get_real(identifier)
        assert read == value, f"Ecos did not set {identifier}: {read} != {value}"
    names = [f"plant::{n}" for n in SIGNALS] + ["controller::F"]
    rows = np.empty((steps + 1, len(names)))
    for k in range(steps + 1):
        rows[k] = [simulation.get_real(n) for n in names]
        if k < steps:
            simulation.step()
    simulation.terminate()
    return aligned(list(rows.T))


def aligned(series):
    """The plant's signals at t_0 … t_n; F as computed at t_k (a Jacobi master shows it as
    the controller's output from t_{k+1} on)."""
    run = dict(zip(SIGNALS, series[: len(SIGNALS)]))
    run["F"] = series[len(SIGNALS)][1:]
    return run


def main():
    """Prints, for every case × law and both masters, the largest difference from the
    runner's Jacobi mode: states (m, m/s, rad, rad/s) and forces relative to their peak."""
    import reference

    print("| case | law | master | x | v | theta | omega | F_applied / peak | F / peak |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case in CASES:
        for method in METHODS:
            ref = reference.trace(case, method, "jacobi")
            peak = np.nanmax(np.abs(ref["F"]))
            for name, master in (("libcosim", run_libcosim), ("Ecos", run_ecos)):
                r = master(case, method)
                cells = [np.max(np.abs(r[s] - ref[s])) for s in ("x", "v", "theta", "omega")]
                cells.append(np.max(np.abs(r["F_applied"] - ref["F_applied"])) / peak)
                cells.append(np.max(np.abs(r["F"] - ref["F"][:-1])) / peak)
                print(f"| {case} | {method} | {name} | " + " | ".join(f"{c:.1e}" for c in cells) + " |")


if __name__ == "__main__":
    main()
