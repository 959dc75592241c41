"""Every parameter is reachable in the OSP masters: all 16 case × law runs through
libcosim (libcosimpy) and through Ecos (ecospy), which skip FMI 2.0 Enumerations and set
the choice parameters (`disturbance`, `law`) as the Integer codes the FMUs declare. Each
equals the Rust runner's Jacobi mode: the states to 1e-9 (m, m/s, rad, rad/s), the
forces to 1e-9 of their peak, the metrics to 1e-9. (Measured: states to 3e-13, forces to
2e-11 of their peak; the masters' own clocks — libcosim's integer nanoseconds, Ecos's
t += h — move the sample times by round-off, and the TDE divides by the interval.)"""

import ctypes
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import pytest

import reference
from crane_master import CASES, METHODS, band, metrics
from conftest import FMU_DIR
from osp_masters import run_ecos, run_libcosim

RUNS = [(case, method) for case in CASES for method in METHODS]
STATES = ("x", "v", "theta", "omega")


@pytest.mark.parametrize("master", [run_libcosim, run_ecos], ids=["libcosim", "ecos"])
@pytest.mark.parametrize("case,method", RUNS)
def test_osp_master_equals_the_runner_in_jacobi_mode(master, case, method):
    r = master(case, method)
    ref = reference.trace(case, method, "jacobi")
    assert len(r["x"]) == len(ref["t"]), f"{len(r['x'])} samples"
    for name in STATES:
        assert np.max(np.abs(r[name] - ref[name])) <= 1e-9, name
    peak = np.nanmax(np.abs(ref["F"]))
    assert np.max(np.abs(r["F_applied"] - ref["F_applied"])) <= 1e-9 * peak
    assert np.max(np.abs(r["F"] - ref["F"][:-1])) <= 1e-9 * peak
    ours = metrics(ref["t"], r["x"], r["theta"], band(case))
    for name, value in reference.metrics(case, method, "jacobi").items():
        if value is None:
            assert ours[name] is None, name
        else:
            assert ours[name] == pytest.approx(value, abs=1e-9), name


ECOS_FMI3 = """
import ctypes, os, sys
ctypes.CDLL(os.path.join(sys.prefix, "lib", "libtbb.so.12"), mode=ctypes.RTLD_GLOBAL)
from ecospy.EcosSimulation import EcosSimulation
from ecospy.EcosSimulationStructure import EcosSimulationStructure
from ecospy.lib import EcosLib
EcosLib.set_log_level("warn")
s = EcosSimulationStructure()
for name in ("plant", "controller"):
    print(f"adding {name}", flush=True)
    s.add_model(name, sys.argv[1] + f"/fmu_{name}.fmu")
s.make_real_connection("controller::F", "plant::F")
simulation = EcosSimulation(structure=s, step_size=1e-3)
simulation.init()
for _ in range(100):
    simulation.step()
print("x", simulation.get_real("plant::x"), flush=True)
simulation.terminate()
"""


def test_ecos_asks_fmi4c_for_fmi3GetVersion_before_fmi4c_loads_the_library():
    """Ecos prints `Function "fmi3GetVersion" is not provided by this FMU.` once per FMI 3.0
    FMU: its model description (`fmi3_model_description.cpp`) asks fmi4c's
    `fmi3_getVersion` when the FMU is added, and fmi4c binds the library's functions only
    at instantiation (`loadFunctionsFmi3`, "Loading FMI version 3..."), so the call reaches
    fmi4c's placeholder, which prints the line and returns NULL (Ecos then takes "3.0").
    The FMUs' own fmi3GetVersion, exported, returns "3.0", and the loop runs."""
    fmi3 = FMU_DIR / "fmi3"
    run = subprocess.run([sys.executable, "-c", ECOS_FMI3, str(fmi3)], capture_output=True,
                         text=True, check=True)
    lines = run.stdout.splitlines()
    message = 'Function "fmi3GetVersion" is not provided by this FMU.'
    assert lines.count(message) == 2, lines
    # Each before fmi4c has loaded a single function of either library.
    first_load = lines.index("Loading FMI version 3...")
    assert [i for i, line in enumerate(lines) if line == message] == \
        [lines.index("adding plant") + 1, lines.index("adding controller") + 1]
    assert max(i for i, line in enumerate(lines) if line == message) < first_load
    assert float(lines[-1].split()[1]) != 0.0, "the loop ran"
    for name in ("plant", "controller"):
        with tempfile.TemporaryDirectory() as tmp:
            with zipfile.ZipFile(fmi3 / f"fmu_{name}.fmu") as z:
                so = z.extract(f"binaries/x86_64-linux/fmu_{name}.so", tmp)
            lib = ctypes.CDLL(so)
            lib.fmi3GetVersion.restype = ctypes.c_char_p
            assert lib.fmi3GetVersion() == b"3.0"
