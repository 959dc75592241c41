"""The crane linearised from the plant FMU at an operating point: the state-space matrices
A, B, C, D from the FMU's own exact directional derivatives through the FMI API (fmpy,
Model Exchange, FMI 2.0 or 3.0), their poles, and for each load case a Bode plot from F
to x and to theta. A thin client: every entry is a call of the FMU; what is computed
here is linear algebra on those entries (eigenvalues, C (sI - A)^-1 B + D).

Usage (scripts/linearize.sh puts it on the project's venv):
  linearize.py [--fmu FMU] [--fmi3] [--case NAME]... [--set NAME=VALUE]...
               [--state x,v,theta,omega] [--input F,d1_ext,d2_ext] OUT
Writes OUT/<case>/{A,B,C,D}.csv and linearization.json (the matrices with their row and
column names, the point, the parameters, the poles), OUT/<case>/bode.png, and OUT/index.md,
the page that shows them. Default: the paper's three load cases (crane_master.CASES
without the disturbance) at the hanging rest.
"""

import argparse
import ctypes
import json
import math
import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

STATES = ["x", "v", "theta", "omega"]
INPUTS = ["F", "d1_ext", "d2_ext"]
KNOWNS = STATES + INPUTS
DERIVATIVES = ["der(x)", "der(v)", "der(theta)", "der(omega)"]
OUTPUTS = ["x", "v", "theta", "omega", "d1", "d2", "F_applied"]


class Plant:
    """The plant FMU's Model Exchange instance through fmpy, in Continuous-Time Mode,
    with parameters `parameters` (name: value; `disturbance` an Integer)."""

    def __init__(self, path, standard, parameters):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.standard = standard
        cls = FMU2Model if standard == 2 else FMU3Model
        # fmpy's guid is FMI 3.0's instantiationToken there.
        self.fmu = cls(
            guid=self.md.guid,
            unzipDirectory=extract(path),
            modelIdentifier="fmu_plant",
            instanceName="linearize",
        )
        self.fmu.instantiate()
        integers = {k: int(v) for k, v in parameters.items() if k == "disturbance"}
        reals = {k: float(v) for k, v in parameters.items() if k != "disturbance"}
        for name in list(integers) + list(reals):
            if name not in self.vr:
                raise SystemExit(f"linearize: the plant has no parameter {name}")
        if standard == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
            self.fmu.setInteger([self.vr[k] for k in integers], list(integers.values()))
            self.fmu.setReal([self.vr[k] for k in reals], list(reals.values()))
            self.fmu.exitInitializationMode()
            self.fmu.newDiscreteStates()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
            self.fmu.setInt32([self.vr[k] for k in integers], list(integers.values()))
            self.fmu.setFloat64([self.vr[k] for k in reals], list(reals.values()))
            self.fmu.exitInitializationMode()
            self.fmu.updateDiscreteStates()
        self.fmu.enterContinuousTimeMode()

    def value(self, name):
        """The start value of parameter `name` in the FMU's description."""
        return float(next(v.start for v in self.md.modelVariables if v.name == name))

    def place(self, point):
        """Sets the states and inputs `point` (x, v, theta, omega, F, d1_ext, d2_ext)."""
        self.fmu.setContinuousStates((ctypes.c_double * 4)(*point[:4]), 4)
        refs = [self.vr[n] for n in INPUTS]
        if self.standard == 2:
            self.fmu.setReal(refs, list(point[4:]))
        else:
            self.fmu.setFloat64(refs, list(point[4:]))

    def get(self, names):
        refs = [self.vr[n] for n in names]
        if self.standard == 2:
            return np.array(self.fmu.getReal(refs))
        return np.array(self.fmu.getFloat64(refs))

    def matrix(self, unknowns, knowns):
        """∂unknowns/∂knowns at the current point, one directional derivative per
        column (a unit seed)."""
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


def linearize(plant, point):
    """A, B, C, D at `point`."""
    plant.place(point)
    return (
        plant.matrix(DERIVATIVES, STATES),
        plant.matrix(DERIVATIVES, INPUTS),
        plant.matrix(OUTPUTS, STATES),
        plant.matrix(OUTPUTS, INPUTS),
    )


def frequency_response(a, b, c, d, output, w):
    """G(jw) from F to `output`: C (jw I - A)^-1 B + D, column F."""
    i, j = OUTPUTS.index(output), INPUTS.index("F")
    return np.array([(c @ np.linalg.solve(1j * x * np.eye(4) - a, b) + d)[i, j] for x in w])


def write_csv(path, m, rows, columns):
    lines = ["," + ",".join(columns)]
    lines += [r + "," + ",".join(repr(float(v)) for v in row) for r, row in zip(rows, m)]
    path.write_text("\n".join(lines) + "\n")


def bode(path, title, responses, w):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (mag, phase) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for label, g in responses:
        mag.semilogx(w, 20 * np.log10(np.abs(g)), label=label)
        phase.semilogx(w, np.degrees(np.unwrap(np.angle(g))), label=label)
    mag.set_ylabel("magnitude [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("ω [rad/s]")
    mag.set_title(title)
    mag.legend()
    for ax in (mag, phase):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--fmu", type=Path, default=None)
    parser.add_argument("--fmi3", action="store_true")
    parser.add_argument("--case", action="append", default=[])
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--state", default="0,0,0,0")
    parser.add_argument("--input", default="0,0,0")
    args = parser.parse_args(argv)
    from crane_master import CASES

    root = Path(__file__).resolve().parents[2]
    standard = 3 if args.fmi3 else 2
    fmu = args.fmu or root / "target/fmu" / ("fmi3" if args.fmi3 else "") / "fmu_plant.fmu"
    if not fmu.exists():
        raise SystemExit(f"linearize: {fmu} is missing: run scripts/package.sh first")
    try:
        point = [float(v) for v in args.state.split(",")] + [float(v) for v in args.input.split(",")]
    except ValueError:
        raise SystemExit("linearize: --state takes 4 numbers and --input 3, comma-separated")
    if len(point) != 7 or not all(math.isfinite(v) for v in point):
        raise SystemExit("linearize: --state takes 4 finite numbers and --input 3, comma-separated")
    extra = {}
    for s in args.set:
        name, _, value = s.partition("=")
        try:
            extra[name] = float(value)
        except ValueError:
            raise SystemExit(f"linearize: --set {s}: NAME=VALUE with a number")
    cases = args.case or ["nominal", "light-short", "heavy-long"]
    for c in cases:
        if c not in CASES:
            raise SystemExit(f"linearize: no load case {c} (one of {', '.join(CASES)})")
    args.out.mkdir(parents=True, exist_ok=True)
    w = np.logspace(-1, 2, 400)
    page = [
        "# The crane linearised from the plant FMU",
        "",
        f"`{fmu}` (FMI {standard}.0 Model Exchange), at the point "
        f"x, v, theta, omega = {point[:4]}, F, d1_ext, d2_ext = {point[4:]}: A = ∂der/∂states, "
        "B = ∂der/∂inputs, C = ∂outputs/∂states, D = ∂outputs/∂inputs, each entry the FMU's "
        "exact directional derivative (`scripts/linearize.sh`).",
        "",
    ]
    summary = {}
    for name in cases:
        parameters = {**CASES[name], **extra}
        plant = Plant(str(fmu), standard, parameters)
        a, b, c, d = linearize(plant, point)
        params = {k: plant.value(k) if k not in parameters else parameters[k] for k in ("M", "m", "L", "g")}
        plant.free()
        poles = np.linalg.eigvals(a)
        poles = sorted(poles, key=lambda z: (round(z.imag, 12), z.real))
        folder = args.out / name
        folder.mkdir(exist_ok=True)
        for label, m, rows, columns in [
            ("A", a, DERIVATIVES, STATES),
            ("B", b, DERIVATIVES, INPUTS),
            ("C", c, OUTPUTS, STATES),
            ("D", d, OUTPUTS, INPUTS),
        ]:
            write_csv(folder / f"{label}.csv", m, rows, columns)
        result = {
            "fmu": str(fmu),
            "standard": f"{standard}.0",
            "case": name,
            "parameters": {**parameters, **params},
            "point": dict(zip(KNOWNS, point)),
            "states": STATES,
            "inputs": INPUTS,
            "outputs": OUTPUTS,
            "derivatives": DERIVATIVES,
            "A": a.tolist(),
            "B": b.tolist(),
            "C": c.tolist(),
            "D": d.tolist(),
            "poles": [[z.real, z.imag] for z in poles],
        }
        (folder / "linearization.json").write_text(json.dumps(result, indent=1) + "\n")
        responses = [(f"F → {o}", frequency_response(a, b, c, d, o, w)) for o in ("x", "theta")]
        bode(folder / "bode.png", f"{name}: m = {params['m']} kg, L = {params['L']} m", responses, w)
        summary[name] = result
        big_m, m_, l_, g = params["M"], params["m"], params["L"], params["g"]
        analytic = math.sqrt(g * (big_m + m_) / (big_m * l_))
        page += [
            f"## {name}: m = {m_} kg, L = {l_} m, disturbance {parameters.get('disturbance', 1)}",
            "",
            "Poles: " + ", ".join(f"{z.real:.6g}{z.imag:+.6g}j" for z in poles)
            + f" (the frictionless hanging rest's analytic swing pole: ±{analytic:.6g}j)",
            "",
            "| A | " + " | ".join(STATES) + " | B | " + " | ".join(INPUTS) + " |",
            "|---|" + "---|" * len(STATES) + "---|" + "---|" * len(INPUTS),
        ]
        for r, (ra, rb) in enumerate(zip(a, b)):
            page.append(
                f"| {DERIVATIVES[r]} | " + " | ".join(f"{v:.6g}" for v in ra)
                + f" | | " + " | ".join(f"{v:.6g}" for v in rb) + " |"
            )
        page += ["", f"![Bode plot of {name}]({name}/bode.png)", ""]
    (args.out / "index.md").write_text("\n".join(page) + "\n")
    for name, r in summary.items():
        poles = ", ".join(f"{re:.6g}{im:+.6g}j" for re, im in r["poles"])
        print(f"{name}: poles {poles}; wrote {args.out / name}/")
    print(f"wrote {args.out / 'index.md'}")


if __name__ == "__main__":
    sys.exit(main())
