"""The plant's directional derivatives through fmpy (issue 30), checked against what
nobody here wrote: central differences of the FMU's own derivatives and outputs, taken
by fmpy's calls (setContinuousStates, setReal, getDerivatives, getReal), and the
textbook poles of the crane at the hanging rest. FMI 2.0 and 3.0 Model Exchange, and
FMI 3.0's adjoint.

The tolerance of a difference quotient is its own error estimate: the central
differences D(h) and D(h/2) differ by about 3/4 of D(h)'s O(h²) truncation error, so
|D(h/2) - D(h)| bounds the error of D(h/2); rounding, eps * (1 + |f|) / h, is added. An
exact derivative must lie within 10 times that (near rest the friction's tanh(50 v)
makes the third derivative large, which the estimate follows).
"""

import ctypes
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from conftest import FMU_DIR, packaged

STATES = ["x", "v", "theta", "omega"]
INPUTS = ["F", "d1_ext", "d2_ext"]
KNOWNS = STATES + INPUTS
DERIVATIVES = ["der(x)", "der(v)", "der(theta)", "der(omega)"]
OUTPUTS = ["x", "v", "theta", "omega", "d1", "d2", "F_applied"]
UNKNOWNS = DERIVATIVES + OUTPUTS

POINTS = [
    [0.5, 0.4, 0.2, -0.3, 12.0, 1.5, -0.25],
    [-1.0, -1.2, -0.6, 0.9, -40.0, 0.0, 0.2],
    # Near rest, where the friction's tanh(50 v) is steepest.
    [3.0, 1e-3, 1e-3, 0.0, 0.5, 0.0, 0.0],
    [3.0, -2e-4, 0.0, 2e-3, 0.0, 0.0, 0.0],
]


class Plant:
    """The plant's Model Exchange instance through fmpy, in Continuous-Time Mode."""

    def __init__(self, standard, disturbance=2, m=8.0, length=1.2, big_m=50.0):
        path = packaged("fmu_plant") if standard == 2 else str(FMU_DIR / "fmi3" / "fmu_plant.fmu")
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.unzipped = extract(path)
        cls = FMU2Model if standard == 2 else FMU3Model
        # fmpy's guid is FMI 3.0's instantiationToken there.
        self.fmu = cls(
            guid=self.md.guid,
            unzipDirectory=self.unzipped,
            modelIdentifier="fmu_plant",
            instanceName="directional",
        )
        self.standard = standard
        self.fmu.instantiate()
        if standard == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
            self.fmu.setInteger([self.vr["disturbance"]], [disturbance])
            self.fmu.setReal([self.vr["m"], self.vr["L"], self.vr["M"]], [m, length, big_m])
            self.fmu.exitInitializationMode()
            self.fmu.newDiscreteStates()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
            self.fmu.setInt32([self.vr["disturbance"]], [disturbance])
            self.fmu.setFloat64([self.vr["m"], self.vr["L"], self.vr["M"]], [m, length, big_m])
            self.fmu.exitInitializationMode()
            self.fmu.updateDiscreteStates()
        self.fmu.enterContinuousTimeMode()

    def place(self, p):
        x = (ctypes.c_double * 4)(*p[:4])
        self.fmu.setContinuousStates(x, 4)
        refs = [self.vr[n] for n in INPUTS]
        if self.standard == 2:
            self.fmu.setReal(refs, list(p[4:]))
        else:
            self.fmu.setFloat64(refs, list(p[4:]))

    def unknowns(self, p):
        self.place(p)
        refs = [self.vr[n] for n in UNKNOWNS]
        if self.standard == 2:
            return np.array(self.fmu.getReal(refs))
        return np.array(self.fmu.getFloat64(refs))

    def matrix(self, unknowns=UNKNOWNS, knowns=KNOWNS):
        """The Jacobian, column by column: one directional derivative per unit seed."""
        u = [self.vr[n] for n in unknowns]
        columns = []
        for k in knowns:
            if self.standard == 2:
                columns.append(self.fmu.getDirectionalDerivative(u, [self.vr[k]], [1.0]))
            else:
                columns.append(self.fmu.getDirectionalDerivative(u, [self.vr[k]], [1.0], len(u)))
        return np.array(columns).T

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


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
    [(8.0, 1.2), (2.0, 0.8), (40.0, 3.0)]
    + [tuple(v) for v in np.random.default_rng(30).uniform([0.5, 0.3], [60.0, 5.0], (5, 2))],
)
def test_at_the_hanging_rest_without_friction_the_poles_are_the_analytic_ones(standard, m, length):
    """A from the FMU's own directional derivatives, its eigenvalues against
    0, 0, ±j sqrt(g (M + m) / (M L)) to 1e-12 relative (M = 50 kg, g the FMU's)."""
    big_m = 50.0
    plant = Plant(standard, disturbance=1, m=m, length=length, big_m=big_m)
    g = float(next(v.start for v in plant.md.modelVariables if v.name == "g"))
    plant.place([0.0] * 7)
    a = plant.matrix(DERIVATIVES, STATES)
    poles = np.linalg.eigvals(a)
    w = math.sqrt(g * (big_m + m) / (big_m * length))
    swing = sorted(poles, key=lambda z: z.imag)
    assert abs(swing[0] - (-1j * w)) <= 1e-12 * w and abs(swing[-1] - 1j * w) <= 1e-12 * w, poles
    assert all(abs(z) <= 1e-12 * w for z in swing[1:3]), poles
    plant.free()
