"""Bad input through the FMI 3.0 and Model Exchange entry points of the shipped
libraries, called with ctypes as a C host would: each refusal is NULL or fmi3Error and
a log line that says why."""

import ctypes as C
import shutil

import pytest
from fmpy import extract, read_model_description

from conftest import FMU_DIR, packaged

LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
OK, ERROR = 0, 3


class Library:
    """The FMI 3.0 library of `model_identifier`, with the log lines it sent."""

    def __init__(self, model_identifier):
        packaged(model_identifier)
        path = FMU_DIR / "fmi3" / f"{model_identifier}.fmu"
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.lib = C.CDLL(f"{self.dir}/binaries/x86_64-linux/{model_identifier}.so")
        self.lines = []
        self.log = LOG(lambda env, status, category, message: self.lines.append(message.decode()))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        f = self.lib
        f.fmi3InstantiateCoSimulation.restype = C.c_void_p
        f.fmi3InstantiateCoSimulation.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool,
                                                  C.c_bool, C.c_bool, C.c_void_p, C.c_size_t, C.c_void_p, LOG, C.c_void_p]
        f.fmi3InstantiateModelExchange.restype = C.c_void_p
        f.fmi3InstantiateModelExchange.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool, C.c_void_p, LOG]
        f.fmi3InstantiateScheduledExecution.restype = C.c_void_p
        f.fmi3InstantiateScheduledExecution.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool, C.c_void_p,
                                                        LOG, C.c_void_p, C.c_void_p, C.c_void_p]
        for name in ["fmi3ExitInitializationMode", "fmi3EnterContinuousTimeMode", "fmi3FreeInstance"]:
            getattr(f, name).argtypes = [C.c_void_p]
        f.fmi3EnterInitializationMode.argtypes = [C.c_void_p, C.c_bool, C.c_double, C.c_double, C.c_bool, C.c_double]
        f.fmi3SetContinuousStates.argtypes = [C.c_void_p, C.POINTER(C.c_double), C.c_size_t]
        f.fmi3GetContinuousStateDerivatives.argtypes = [C.c_void_p, C.POINTER(C.c_double), C.c_size_t]

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def co_simulation(self, token=None, event_mode_used=False):
        token = (token or self.md.guid).encode()
        return self.lib.fmi3InstantiateCoSimulation(b"cs", token, b"", False, False, event_mode_used, False,
                                                    None, 0, None, self.log, None)

    def model_exchange(self):
        return self.lib.fmi3InstantiateModelExchange(b"me", self.md.guid.encode(), b"", False, False, None, self.log)


@pytest.fixture
def plant():
    library = Library("fmu_plant")
    yield library
    library.close()


@pytest.fixture
def controller():
    library = Library("fmu_controller")
    yield library
    library.close()


def test_a_wrong_instantiation_token_gives_null_and_a_log_line(plant):
    assert plant.co_simulation(token="{00000000-0000-0000-0000-000000000000}") is None
    assert any("instantiationToken {00000000" in m and "does not match" in m for m in plant.lines), plant.lines


def test_an_interface_the_fmu_lacks_gives_null_and_a_log_line(plant, controller):
    assert controller.model_exchange() is None
    assert any("no Model Exchange interface" in m for m in controller.lines), controller.lines
    assert plant.lib.fmi3InstantiateScheduledExecution(b"se", plant.md.guid.encode(), b"", False, False, None,
                                                       plant.log, None, None, None) is None
    assert any("no Scheduled Execution interface" in m for m in plant.lines), plant.lines
    assert plant.co_simulation(event_mode_used=True) is None
    assert any("eventModeUsed" in m for m in plant.lines), plant.lines


def test_states_are_refused_outside_continuous_time_mode_and_when_not_finite(plant):
    f = plant.lib
    x = (C.c_double * 4)(0.1, 0.0, 0.2, 0.0)
    me = plant.model_exchange()
    assert me is not None
    assert f.fmi3EnterInitializationMode(me, False, 0.0, 0.0, False, 0.0) == OK
    assert f.fmi3ExitInitializationMode(me) == OK  # to Event Mode
    assert f.fmi3SetContinuousStates(me, x, 4) == ERROR
    assert any("illegal call sequence: fmi3SetContinuousStates is not allowed in state EventMode" in m
               for m in plant.lines), plant.lines
    f.fmi3FreeInstance(me)
    me = plant.model_exchange()
    assert f.fmi3EnterInitializationMode(me, False, 0.0, 0.0, False, 0.0) == OK
    assert f.fmi3ExitInitializationMode(me) == OK
    assert f.fmi3EnterContinuousTimeMode(me) == OK
    assert f.fmi3SetContinuousStates(me, x, 4) == OK
    dx = (C.c_double * 4)()
    assert f.fmi3GetContinuousStateDerivatives(me, dx, 4) == OK
    assert dx[0] == 0.0 and dx[2] == 0.0 and dx[3] < 0.0  # v, omega, and the swing falls back
    for bad in [float("nan"), float("inf")]:
        y = (C.c_double * 4)(0.1, 0.0, bad, 0.0)
        assert f.fmi3SetContinuousStates(me, y, 4) == ERROR
        assert any(f"continuous state theta = {bad}".replace("nan", "NaN").replace("inf", "inf") in m
                   for m in plant.lines), plant.lines
        # An error leads to Terminated (FMI 3.0): a new instance for the next value.
        f.fmi3FreeInstance(me)
        me = plant.model_exchange()
        f.fmi3EnterInitializationMode(me, False, 0.0, 0.0, False, 0.0)
        f.fmi3ExitInitializationMode(me)
        f.fmi3EnterContinuousTimeMode(me)
    assert f.fmi3SetContinuousStates(me, x, 3) == ERROR
    assert any("the state vector has 3 elements; this FMU has 4" in m for m in plant.lines), plant.lines
    f.fmi3FreeInstance(me)
