"""The crane linearised from the plant FMU at an operating point: the state-space matrices
A, B, C, D from the FMU's own exact directional derivatives through the FMI API (fmpy,
Model Exchange, FMI 2.0 or 3.0), their poles, and for each load case a Bode plot from F
to x and to theta. A thin client: every entry is a call of the FMU; what is computed
here is linear algebra on those entries (eigenvalues, C (sI - A)^-1 B + D).

Usage (scripts/linearize.sh puts it on the project's venv):
  linearize.py [--fmu FMU] [--fmi3] [--case NAME]... [--set NAME=VALUE]...
               [--state x,v,theta,omega] [--input F,d1_ext,d2_ext] OUT
Writes OUT/<case>/{A,B,C,D,P}.csv and linearization.json (the matrices with their row
and column names, the point, the parameters, the poles), OUT/<case>/bode.png, and
OUT/index.html, the page that shows them (self-contained but for the PNGs beside it;
scripts/check-docs.sh renders it in Chromium). P = ∂der/∂(M, m, L, g), the right-hand
side's sensitivity to the crane's parameters. Default: the paper's three load cases
(crane_master.CASES without the disturbance) at the hanging rest.
"""

import argparse
import ctypes
import html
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
PARAMETERS = ["M", "m", "L", "g"]
DERIVATIVES = ["der(x)", "der(v)", "der(theta)", "der(omega)"]
OUTPUTS = ["x", "v", "theta", "omega", "d1", "d2", "F_applied"]


class Plant:
    """The plant FMU's Model Exchange instance through fmpy, in Continuous-Time Mode,
    with parameters `parameters` (name: value; `disturbance` an Integer); with
    `initialized=False` left in Initialization Mode."""

    def __init__(self, path, standard, parameters, initialized=True):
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
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
            self.fmu.setInt32([self.vr[k] for k in integers], list(integers.values()))
            self.fmu.setFloat64([self.vr[k] for k in reals], list(reals.values()))
        self.initialized = initialized
        if not initialized:
            return
        self.fmu.exitInitializationMode()
        if standard == 2:
            self.fmu.newDiscreteStates()
        else:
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

    def set(self, values):
        """Sets the real variables `values` (name: value)."""
        refs = [self.vr[n] for n in values]
        if self.standard == 2:
            self.fmu.setReal(refs, list(values.values()))
        else:
            self.fmu.setFloat64(refs, list(values.values()))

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
        if self.initialized:  # fmi*Terminate is not allowed in Initialization Mode
            self.fmu.terminate()
        self.fmu.freeInstance()


def linearize(plant, point):
    """A, B, C, D and P = ∂der/∂parameters at `point`."""
    plant.place(point)
    return (
        plant.matrix(DERIVATIVES, STATES),
        plant.matrix(DERIVATIVES, INPUTS),
        plant.matrix(OUTPUTS, STATES),
        plant.matrix(OUTPUTS, INPUTS),
        plant.matrix(DERIVATIVES, PARAMETERS),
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
    sections = []
    summary = {}
    for name in cases:
        parameters = {**CASES[name], **extra}
        plant = Plant(str(fmu), standard, parameters)
        a, b, c, d, p = linearize(plant, point)
        params = {k: plant.value(k) if k not in parameters else parameters[k] for k in PARAMETERS}
        plant.free()
        poles = np.linalg.eigvals(a)
        poles = sorted(poles, key=lambda z: (round(z.imag, 12), z.real))
        folder = args.out / name
        folder.mkdir(exist_ok=True)
        matrices = [
            ("A", a, DERIVATIVES, STATES),
            ("B", b, DERIVATIVES, INPUTS),
            ("C", c, OUTPUTS, STATES),
            ("D", d, OUTPUTS, INPUTS),
            ("P", p, DERIVATIVES, PARAMETERS),
        ]
        for label, m, rows, columns in matrices:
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
            "parameter_names": PARAMETERS,
            "A": a.tolist(),
            "B": b.tolist(),
            "C": c.tolist(),
            "D": d.tolist(),
            "P": p.tolist(),
            "poles": [[z.real, z.imag] for z in poles],
        }
        (folder / "linearization.json").write_text(json.dumps(result, indent=1) + "\n")
        responses = [(f"F → {o}", frequency_response(a, b, c, d, o, w)) for o in ("x", "theta")]
        bode(folder / "bode.png", f"{name}: m = {params['m']} kg, L = {params['L']} m", responses, w)
        summary[name] = result
        big_m, m_, l_, g = params["M"], params["m"], params["L"], params["g"]
        analytic = math.sqrt(g * (big_m + m_) / (big_m * l_))
        sections.append(case_section(name, parameters, params, poles, analytic, matrices))
    point_text = (
        f"x, v, θ, ω = {', '.join(f'{v:g}' for v in point[:4])}; "
        f"F, d1_ext, d2_ext = {', '.join(f'{v:g}' for v in point[4:])}"
    )
    (args.out / "index.html").write_text(PAGE.format(
        fmu=html.escape(str(fmu)), standard=standard, point=html.escape(point_text),
        sections="\n".join(sections),
    ))
    for name, r in summary.items():
        poles = ", ".join(f"{re:.6g}{im:+.6g}j" for re, im in r["poles"])
        print(f"{name}: poles {poles}; wrote {args.out / name}/")
    print(f"wrote {args.out / 'index.html'}")


def table(label, m, rows, columns):
    """Matrix `label` as an HTML table with its row and column names."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join(
        f"<tr><th>{html.escape(r)}</th>" + "".join(f"<td>{v:.6g}</td>" for v in row) + "</tr>"
        for r, row in zip(rows, m)
    )
    return f'<table><caption>{label}</caption><tr><th></th>{head}</tr>{body}</table>'


def case_section(name, parameters, params, poles, analytic, matrices):
    poles_text = ", ".join(f"{z.real:.6g} {z.imag:+.6g}j" for z in poles)
    tables = "\n".join(table(*m) for m in matrices)
    return f"""<section id="{html.escape(name)}">
<h2>{html.escape(name)}: m = {params['m']:g} kg, L = {params['L']:g} m, disturbance {parameters.get('disturbance', 1)}</h2>
<p>M = {params['M']:g} kg, g = {params['g']:g} m/s². Poles: {poles_text}. The frictionless
hanging rest's analytic swing poles: ±{analytic:.6g}j.</p>
<div class="matrices">{tables}</div>
<p>The files: <a href="{name}/A.csv">A</a>, <a href="{name}/B.csv">B</a>,
<a href="{name}/C.csv">C</a>, <a href="{name}/D.csv">D</a>, <a href="{name}/P.csv">P</a> (CSV),
<a href="{name}/linearization.json">linearization.json</a>.</p>
<img src="{name}/bode.png" alt="Bode plot of {html.escape(name)}: F to x and to θ" width="700" height="600">
</section>"""


PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>The crane linearised from the plant FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 1000px; margin: 2em auto; line-height: 1.45; }}
table {{ border-collapse: collapse; margin: 0.5em 1em 0.5em 0; font-size: 0.9em; }}
caption {{ font-weight: bold; }}
td, th {{ border: 1px solid #bbb; padding: 0.15em 0.5em; text-align: right; }}
.matrices {{ display: flex; flex-wrap: wrap; align-items: flex-start; }}
img {{ max-width: 100%; height: auto; }}
</style></head>
<body>
<h1>The crane linearised from the plant FMU</h1>
<section id="point">
<p><code>{fmu}</code> (FMI {standard}.0 Model Exchange) at the operating point {point}:</p>
<math display="block"><mrow><mi>Δ</mi><mover><mi mathvariant="bold">x</mi><mo>˙</mo></mover><mo>=</mo>
<mi>A</mi><mi>Δ</mi><mi mathvariant="bold">x</mi><mo>+</mo><mi>B</mi><mi>Δ</mi><mi mathvariant="bold">u</mi>
<mo>+</mo><mi>P</mi><mi>Δ</mi><mi mathvariant="bold">p</mi><mo>,</mo><mspace width="1em"/>
<mi>Δ</mi><mi mathvariant="bold">y</mi><mo>=</mo><mi>C</mi><mi>Δ</mi><mi mathvariant="bold">x</mi>
<mo>+</mo><mi>D</mi><mi>Δ</mi><mi mathvariant="bold">u</mi></mrow></math>
<p>with the states x = (x, v, θ, ω), the inputs u = (F, d1_ext, d2_ext), the outputs
y = (x, v, θ, ω, d1, d2, F_applied) and the parameters p = (M, m, L, g) (to first order; P is
0 at an equilibrium that holds for every parameter value, such as the hanging rest). Every entry is the
FMU's exact directional derivative through the FMI API (<code>scripts/linearize.sh</code>),
not a difference quotient; the poles are the eigenvalues of A, the Bode plots
<math><mi>C</mi><msup><mrow><mo>(</mo><mi>s</mi><mi>I</mi><mo>−</mo><mi>A</mi><mo>)</mo></mrow><mn>−1</mn></msup><mi>B</mi><mo>+</mo><mi>D</mi></math>
from F to x and to θ.</p>
</section>
{sections}
</body></html>
"""


if __name__ == "__main__":
    sys.exit(main())
