"""A parameter set for the controller FMU from a rig's datasheet (scripts/tune.sh is the
front): `DIR/controller.ssv` and `DIR/report.md`, every number measured through the two
FMUs by the sweep machinery (scripts/sweep.py: crane-batch on Dask), none by a model of
its own.

The spec (TOML, SI units, every key required; docs/deployment.md, "Tuning a rig"):

    [sensors] x_resolution, x_noise, theta_resolution, theta_noise (m, rad; 0 = exact),
              velocity (true: v and omega are measured too, then also v_noise,
              omega_noise, and optionally v_resolution, omega_resolution)
    [drive]   tau, dead_time (s), F_max (N, 0 = none), dF_max (N/s, 0 = none),
              reports_force (true: plant.F_applied is wired to controller.F_applied)
    [loop]    step (s, the communication step)
    [loads]   m = [low, high] (kg), L = [low, high] (m): the range the set must hold over
    [target]  P_d (m)

Bad input is refused before anything runs, every problem named by its key. Then:

1. Screening: every candidate set (below) at the corners and middles of the load range
   (3 x 3 loads) on the rig, and the paper's law (epsilon = 4) on ideal sensors at 1 ms
   at the same loads, the reference of the targets.
2. Ranking: a set meets the targets at a load when the loop does not diverge, the force
   over the last 5 s has an RMS <= 10 N and a peak-to-peak <= 60 N, |x(t_end) - P_d| <=
   5 mm, t_s <= 1.3 x the paper's (<= 12 s where the paper's never settles) and
   theta_max <= the paper's + 1 deg. Its *load* is the largest ratio of a metric to its
   limit over the targets and loads (theta: the excess over the paper's in degrees);
   the sets that meet every target rank by load, lowest first (the largest margin).
3. Confirmation: the best sets, in order, on a denser grid (4 x 4 loads) with three
   noise seeds, until one meets every target at every point. That one is written.

A rig on which no set meets the targets gets no controller.ssv: the report says so and
shows what is closest (DIR/closest.ssv), and the command exits with status 3.

Candidates (the search space, docs/deployment.md says why): the TDE-SMC with sat(s/phi)
switching, phi = 0.05 m/s, the wash-out T_w = 2 s and epsilon = 4 of the deployable
set; Lambda in {3, 5, 8} kg; k = k_x in {5, 7, 10} 1/s; tau_N in {0.03, 0.1} s; a
Kalman filter on x and theta with sigma_x, sigma_theta from the sensors (noise and
quantisation, r / sqrt(12)) and q_x, q_theta = (100, 1000) times {1, 0.1, 0.01}; with
velocity sensors also the measured velocities (estimator = measured); force_source
applied (when the drive reports its force) or none; with F_max > 0 the controller's own
limit |F| <= F_max.
"""

import argparse
import itertools
import math
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import pyarrow.parquet as pq

import sweep

LIMITS = {"F_rest_rms": 10.0, "F_rest_pp": 60.0, "E_ss": 0.005}
T_S_RATIO, T_S_NEVER, THETA_EXCESS = 1.3, 12.0, 1.0
STOP_TIME = 20.0
SEEDS = [2026, 1, 2]

# (section, key, low, high, unit): a number in [low, high]; None: a Boolean.
KEYS = [
    ("sensors", "x_resolution", 0.0, 1.0, "m"),
    ("sensors", "x_noise", 0.0, 1.0, "m"),
    ("sensors", "theta_resolution", 0.0, 1.0, "rad"),
    ("sensors", "theta_noise", 0.0, 1.0, "rad"),
    ("sensors", "velocity", None, None, None),
    ("drive", "tau", 0.0, 10.0, "s"),
    ("drive", "dead_time", 0.0, 1.0, "s"),
    ("drive", "F_max", 0.0, 1e9, "N"),
    ("drive", "dF_max", 0.0, 1e12, "N/s"),
    ("drive", "reports_force", None, None, None),
    ("loop", "step", 1e-5, 0.05, "s"),
    ("target", "P_d", 0.01, 1e3, "m"),
]
VELOCITY_KEYS = [("v_noise", True), ("omega_noise", True), ("v_resolution", False),
                 ("omega_resolution", False)]
RANGES = {"m": (1e-3, 1e6, "kg"), "L": (1e-2, 1e3, "m")}


class SpecError(Exception):
    pass


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def load_spec(path):
    """The spec at `path`, checked; every problem in one SpecError, named by its key."""
    try:
        spec = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{path}: {e}") from e
    problems = []
    known = {"sensors", "drive", "loop", "loads", "target"}
    problems += [f"[{k}]: unknown section (allowed: {', '.join(sorted(known))})"
                 for k in spec if k not in known]
    for section in sorted(known):
        if not isinstance(spec.get(section), dict):
            problems.append(f"[{section}]: missing")
            spec[section] = {}
    allowed = {s: set() for s in known}
    for section, key, low, high, unit in KEYS:
        allowed[section].add(key)
        v = spec[section].get(key)
        name = f"{section}.{key}"
        if key not in spec[section]:
            problems.append(f"{name}: missing")
        elif low is None:
            if not isinstance(v, bool):
                problems.append(f"{name} = {v!r}: true or false is required")
        elif not number(v) or not low <= v <= high:
            problems.append(f"{name} = {v!r}: a number in [{low:g}, {high:g}] {unit} is required")
    sensors = spec["sensors"]
    for key, required in VELOCITY_KEYS:
        allowed["sensors"].add(key)
        name = f"sensors.{key}"
        if sensors.get("velocity") is True:
            if key not in sensors:
                if required:
                    problems.append(f"{name}: missing (required with velocity = true)")
                continue
            v = sensors[key]
            unit = "m/s" if key.startswith("v_") else "rad/s"
            if not number(v) or not 0.0 <= v <= 1.0:
                problems.append(f"{name} = {v!r}: a number in [0, 1] {unit} is required")
        elif key in sensors:
            problems.append(f"{name}: only with velocity = true")
    for key, (low, high, unit) in RANGES.items():
        allowed["loads"].add(key)
        v = spec["loads"].get(key)
        name = f"loads.{key}"
        if key not in spec["loads"]:
            problems.append(f"{name}: missing")
        elif not (isinstance(v, list) and len(v) == 2 and all(number(x) for x in v)):
            problems.append(f"{name} = {v!r}: [low, high] in {unit} is required")
        elif not low <= v[0] <= v[1] <= high:
            problems.append(f"{name} = {v!r}: an interval low <= high within "
                            f"[{low:g}, {high:g}] {unit} is required (this one is empty "
                            f"or out of range)" if v[0] > v[1] else
                            f"{name} = {v!r}: within [{low:g}, {high:g}] {unit} is required")
    for section in known:
        problems += [f"{section}.{k}: unknown key (allowed: {', '.join(sorted(allowed[section]))})"
                     for k in spec[section] if k not in allowed[section]]
    drive, step = spec["drive"], spec["loop"].get("step")
    if number(drive.get("dead_time")) and number(step) and step > 0 \
            and drive["dead_time"] / step > 4095:
        problems.append(f"loop.step = {step!r}: the plant holds at most 4095 steps of dead "
                        f"time (drive.dead_time = {drive['dead_time']!r}): a step >= "
                        f"{drive['dead_time'] / 4095:.3g} s is required")
    if problems:
        raise SpecError(f"{path}: {len(problems)} problem(s):\n  " + "\n  ".join(problems))
    return spec


def rig(spec):
    """The plant's and the master's values of the rig (`<fmu>.<variable>` keys)."""
    s, d = spec["sensors"], spec["drive"]
    values = {
        "plant.x_resolution": float(s["x_resolution"]),
        "plant.x_noise": float(s["x_noise"]),
        "plant.theta_resolution": float(s["theta_resolution"]),
        "plant.theta_noise": float(s["theta_noise"]),
        "plant.tau_drive": float(d["tau"]),
        "plant.dead_time": float(d["dead_time"]),
        "plant.F_drive_max": float(d["F_max"]),
        "plant.dF_drive_max": float(d["dF_max"]),
        "master.F_applied": bool(d["reports_force"]),
    }
    if s["velocity"]:
        for key, _ in VELOCITY_KEYS:
            values[f"plant.{key}"] = float(s.get(key, 0.0))
    return values


def sigma(noise, resolution):
    """The measurement's standard deviation: noise and quantisation (r / sqrt(12))."""
    return max(math.hypot(noise, resolution / math.sqrt(12.0)), 1e-9)


def candidates(spec):
    """{name: controller values} of the search space (module docs)."""
    s, d = spec["sensors"], spec["drive"]
    base = {
        "controller.P_d": float(spec["target"]["P_d"]),
        "controller.epsilon": 4.0,
        "controller.switching": "sat",
        "controller.phi": 0.05,
        "controller.theta_washout": 2.0,
    }
    if d["F_max"] > 0:
        base |= {"controller.limit_force": True, "controller.F_max": float(d["F_max"])}
    kalman = {
        "controller.estimator": "kalman",
        "controller.kf_sigma_x": sigma(s["x_noise"], s["x_resolution"]),
        "controller.kf_sigma_theta": sigma(s["theta_noise"], s["theta_resolution"]),
    }
    estimators = [("kf" + str(q), kalman | {"controller.kf_q_x": 100.0 * q,
                                            "controller.kf_q_theta": 1000.0 * q})
                  for q in (1, 0.1, 0.01)]
    if s["velocity"]:
        estimators.append(("meas", {"controller.estimator": "measured"}))
    sources = ["applied", "none"] if d["reports_force"] else ["none"]
    out = {}
    for (est, values), source, lam, k, tau_n in itertools.product(
            estimators, sources, (3.0, 5.0, 8.0), (5.0, 7.0, 10.0), (0.03, 0.1)):
        name = f"{est}-{source}-L{lam:g}-k{k:g}-tN{tau_n:g}".replace(".", "p")
        out[name] = base | values | {
            "controller.force_source": source, "controller.Lambda": lam,
            "controller.k": k, "controller.k_x": k, "controller.tau_N": tau_n}
    return out


def paper(spec):
    """The reference: the paper's law (epsilon = 4) on ideal sensors, no drive, 1 ms."""
    return {"controller.P_d": float(spec["target"]["P_d"]), "controller.epsilon": 4.0,
            "step": 0.001}


def loads(spec, n):
    """n masses (geometric) x n lengths (linear) over the spec's range."""
    (m0, m1), (l0, l1) = spec["loads"]["m"], spec["loads"]["L"]
    ms = sorted({m0 * (m1 / m0) ** (i / (n - 1)) for i in range(n)})
    ls = sorted({l0 + (l1 - l0) * i / (n - 1) for i in range(n)})
    return [round(m, 6) for m in ms], [round(l, 6) for l in ls]


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return str(v) if isinstance(v, int) else repr(float(v))


def sweep_spec(name, step, masses, lengths, setups):
    """A sweep spec (scripts/sweep.py's format): the loads as the grid, the setups as the
    variant axis `setup`, the paper's friction and drag everywhere."""
    lines = [f'name = "{name}"', f"stop_time = {STOP_TIME!r}", f"step = {step!r}",
             "chunk = 8", "", "[grid]", f'"plant.m" = {toml_value(masses)}',
             f'"plant.L" = {toml_value(lengths)}', "", "[fixed]",
             '"plant.disturbance" = "paper"', ""]
    for setup, values in setups.items():
        lines.append(f"[variants.setup.{setup}]")
        lines += [f'"{k}" = {toml_value(v)}' if "." in k else f"{k} = {toml_value(v)}"
                  for k, v in values.items()]
        lines.append("")
    return "\n".join(lines)


def run_sweep(out, name, text, a):
    """Runs one sweep spec through the sweep machinery; its rows."""
    path = Path(out) / "sweeps" / f"{name}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return sweep.sweep(str(path), str(Path(out) / "sweeps"), a.scheduler, a.workers,
                       a.batch, a.fmus, report=False)


def limit_t_s(ref):
    t = ref["t_s"]
    return T_S_NEVER if t is None or not math.isfinite(t) else T_S_RATIO * t


def verdict(row, ref):
    """[(target, value, limit, ratio)] of one run against the paper's run at its load."""
    if row["diverged"]:
        return [("no divergence", row.get("error") or "diverged", "-", math.inf)]
    t_s = row["t_s"] if row["t_s"] is not None and math.isfinite(row["t_s"]) else math.inf
    out = [
        ("rest RMS", row["F_rest_rms"], LIMITS["F_rest_rms"],
         row["F_rest_rms"] / LIMITS["F_rest_rms"]),
        ("rest p-p", row["F_rest_pp"], LIMITS["F_rest_pp"],
         row["F_rest_pp"] / LIMITS["F_rest_pp"]),
        ("final error", row["E_ss"], LIMITS["E_ss"], row["E_ss"] / LIMITS["E_ss"]),
        ("t_s", t_s, limit_t_s(ref), t_s / limit_t_s(ref)),
        ("theta_max", row["theta_max_deg"], ref["theta_max_deg"] + THETA_EXCESS,
         (row["theta_max_deg"] - ref["theta_max_deg"]) / THETA_EXCESS),
    ]
    return out


def score(rows, refs):
    """(failing points, load, worst target, sum over the targets of each one's worst
    ratio) of one setup's rows."""
    failing, load, worst, per_target = 0, -math.inf, None, {}
    for r in rows:
        v = verdict(r, refs[(r["plant.m"], r["plant.L"])])
        if any(ratio > 1.0 for *_, ratio in v):
            failing += 1
        for target, *_, ratio in v:
            per_target[target] = max(per_target.get(target, -math.inf), ratio)
        top = max(v, key=lambda x: x[3])
        if top[3] > load:
            load, worst = top[3], (top, r)
    return failing, load, worst, sum(per_target.values())


def rank_key(result):
    """Meeting first (fewest failing points), then the load to two digits (a t_s the
    trajectory sets alike for every set ties there), then the margins on every target."""
    failing, load, _, total = result
    return failing, round(load, 2), total


def by_setup(rows):
    out = {}
    for r in rows:
        out.setdefault(r["setup"], []).append(r)
    return out


def references(rows):
    return {(r["plant.m"], r["plant.L"]): r for r in rows if r["setup"] == "paper"}


def short(values):
    """A setup's controller values without the prefix, for the tables."""
    return {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("controller.")}


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def write_ssv(a, path, name, description, values):
    assignments = [f"{k}={fmt(v) if not isinstance(v, float) else repr(v)}"
                   for k, v in short(values).items()]
    run = subprocess.run([a.pack, "--ssv-with", name, description, str(path), *assignments],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise SpecError(f"the controller refuses the set: {run.stderr.strip()}")


def probe(a, spec, first):
    """One point of the rig run for two steps: a step or a value the FMUs refuse is named
    before the sweep (crane-batch --check has already judged the parameter values)."""
    values = rig(spec) | first | {"plant.m": spec["loads"]["m"][0],
                                 "plant.L": spec["loads"]["L"][0]}
    keys = list(values)
    with tempfile.TemporaryDirectory() as tmp:
        src, out = Path(tmp) / "p.csv", Path(tmp) / "r.csv"
        src.write_text(sweep.table(keys, [values]))
        check = subprocess.run([a.batch, str(src), "--check", "--fmus", a.fmus],
                               capture_output=True, text=True)
        if check.returncode != 0:
            raise SpecError(f"the FMUs refuse the rig: {check.stderr.strip()}")
        step = spec["loop"]["step"]
        run = subprocess.run([a.batch, str(src), str(out), "--fmus", a.fmus, "--stop-time",
                              repr(2 * step), "--step", repr(step)],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise SpecError(f"crane-batch failed: {run.stderr.strip()}")
        row = sweep.parse_rows(out.read_text(), len(keys))[0]
    if row["error"]:
        raise SpecError(f"loop.step = {step!r}: the FMUs refuse it: {row['error']}")


def tune(a):
    spec = load_spec(a.spec)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    plant = rig(spec)
    sets = candidates(spec)
    probe(a, spec, next(iter(sets.values())))
    step = float(spec["loop"]["step"])

    # 1. Screening.
    masses, lengths = loads(spec, 3)
    setups = {"paper": paper(spec)} | {n: plant | v for n, v in sets.items()}
    rows = run_sweep(out, "screen", sweep_spec("screen", step, masses, lengths, setups), a)
    refs = references(rows)
    scored = {n: score(r, refs) for n, r in by_setup(rows).items() if n != "paper"}
    ranked = sorted(scored, key=lambda n: rank_key(scored[n]))

    # 3. Confirmation, best first.
    cm, cl = loads(spec, 4)
    confirmed, tried = None, []
    for name in [n for n in ranked if scored[n][0] == 0][:3] or ranked[:1]:
        setups = {"paper": paper(spec)} | {
            f"{name}-s{seed}": plant | sets[name] | {"plant.noise_seed": seed}
            for seed in SEEDS}
        crows = run_sweep(out, f"confirm-{len(tried)}",
                          sweep_spec(f"confirm-{len(tried)}", step, cm, cl, setups), a)
        crefs = references(crows)
        mine = [r for r in crows if r["setup"] != "paper"]
        result = score(mine, crefs)
        tried.append((name, result, mine, crefs))
        if result[0] == 0 and scored[name][0] == 0:
            confirmed = name
            break

    chosen = confirmed or min(tried, key=lambda t: rank_key(t[1]))[0]
    description = (f"Tuned by scripts/tune.sh for {Path(a.spec).name}: "
                   + ("meets every target over the spec's loads" if confirmed else
                      "CLOSEST ONLY: does not meet every target (see report.md)"))
    target = out / ("controller.ssv" if confirmed else "closest.ssv")
    stale = out / ("closest.ssv" if confirmed else "controller.ssv")
    stale.unlink(missing_ok=True)
    write_ssv(a, target, "tuned", description, sets[chosen])
    (out / "report.md").write_text(report(a, spec, sets, scored, ranked, tried, chosen,
                                          confirmed, masses, lengths, rows))
    print(f"wrote {target} and {out / 'report.md'}", file=sys.stderr)
    return 0 if confirmed else 3


def report(a, spec, sets, scored, ranked, tried, chosen, confirmed, masses, lengths,
           rows):
    n_meet = sum(1 for n in scored if scored[n][0] == 0)
    lines = [f"# Tuned controller for `{Path(a.spec).name}`", ""]
    lines += ["Written by `scripts/tune.sh`; every number below is measured through the two "
              "FMUs (crane-batch on Dask, `scripts/sweep.py`): 20 s closed loops with the "
              "paper's friction and drag, Gauss–Seidel coupling.", ""]
    lines += ["## The rig", "", "| key | value |", "|---|---|"]
    for section in ("sensors", "drive", "loop", "loads", "target"):
        for k, v in spec[section].items():
            lines.append(f"| {section}.{k} | {fmt(v)} |")
    lines.append("")
    if confirmed:
        lines += [f"**Verdict: the set meets every target** at each of the "
                  f"{len(tried[-1][2])} confirmation points (4 × 4 loads × seeds "
                  f"{', '.join(map(str, SEEDS))}) and at the 9 screening loads. "
                  f"`controller.ssv` holds it.", ""]
    else:
        quiet = [min(r["F_rest_rms"] for r in rs) for n, rs in by_setup(rows).items()
                 if n != "paper" and not any(r["diverged"] for r in rs)]
        floor = (f" The quietest set that never diverged rests at {min(quiet):.1f} N RMS at "
                 f"its quietest load: where the rest-force targets fail at every set, the "
                 f"sensors' noise through the estimator is the floor." if quiet else "")
        lines += [f"**Verdict: no set of the search meets every target on this rig.** "
                  f"The closest (`closest.ssv`, not `controller.ssv`) fails at "
                  f"{min(t[1][0] for t in tried)} confirmation point(s); the table below "
                  f"shows where.{floor}", ""]
    lines += ["## The chosen values", "",
              "Names are the controller FMU's variables; everything else stays at its start "
              "value (the paper's).", "", "| variable | value |", "|---|---|"]
    lines += [f"| {k} | {fmt(v)} |" for k, v in short(sets[chosen]).items()]
    lines += ["", "## Why these", ""]
    lines += [f"{len(sets)} candidate sets (the search space of `scripts/tune.py`) ran at "
              f"m ∈ {{{', '.join(fmt(m) for m in masses)}}} kg × L ∈ "
              f"{{{', '.join(fmt(l) for l in lengths)}}} m, against the paper's law "
              f"(ϵ = 4) on ideal sensors at the same loads. {n_meet} met every target at "
              f"every screening load. A set's *load* is its largest ratio of a metric to "
              f"its limit (θ: the excess over the paper's, in degrees, over 1°); the "
              f"lowest load has the largest margin and was confirmed first.", ""]
    lines += ["The ten best of the screening (ties on the load broken by the sum of each "
              "target's worst ratio):", "",
              "| set | failing loads | load | worst |", "|---|---|---|---|"]
    for n in ranked[:10]:
        f, load, worst, _ = scored[n]
        (target, value, limit, _), r = worst
        where = f"{target} {fmt(value)} (limit {fmt(limit)}) at {fmt(r['plant.m'])} kg, {fmt(r['plant.L'])} m"
        lines.append(f"| {n} | {f} | {load:.3f} | {where} |")
    lines += ["", "Each choice on its own: the best set with that value, and how many sets "
              "with it met every target.", "", "| choice | sets meeting | best load |",
              "|---|---|---|"]
    for key in ("force_source", "estimator", "Lambda", "k", "tau_N", "kf_q_x"):
        values = sorted({short(v).get(key) for v in sets.values()}, key=str)
        for value in values:
            names = [n for n in scored if short(sets[n]).get(key) == value]
            meet = sum(1 for n in names if scored[n][0] == 0)
            best = min(scored[n][1] for n in names)
            lines.append(f"| {key} = {fmt(value)} | {meet} of {len(names)} | {best:.3f} |")
    lines += ["", "## What it does over the load range", ""]
    for name, (failing, load, *_), mine, crefs in tried:
        lines += [f"`{name}` at 4 × 4 loads × {len(SEEDS)} seeds: {failing} failing "
                  f"point(s), load {load:.3f}." + (" Chosen." if name == chosen else ""), ""]
    name, _, mine, crefs = next(t for t in tried if t[0] == chosen)
    lines += ["| m [kg] | L [m] | t_s [s] (limit) | θ_max [°] (limit) | final error [mm] | "
              "rest RMS [N] | rest p-p [N] | meets |", "|---|---|---|---|---|---|---|---|"]
    worst = {}
    for r in mine:
        key = (r["plant.m"], r["plant.L"])
        v = verdict(r, crefs[key])
        if key not in worst or max(x[3] for x in v) > max(x[3] for x in worst[key][1]):
            worst[key] = (r, v)
    for (m, l), (r, v) in sorted(worst.items()):
        ref = crefs[(m, l)]
        if r["diverged"]:
            lines.append(f"| {fmt(m)} | {fmt(l)} | diverged: {r.get('error')} | | | | | no |")
            continue
        ok = "yes" if all(x[3] <= 1.0 for x in v) else "no"
        t_s = "never" if r["t_s"] is None or not math.isfinite(r["t_s"]) else f"{r['t_s']:.2f}"
        lines.append(f"| {fmt(m)} | {fmt(l)} | {t_s} ({limit_t_s(ref):.2f}) | "
                     f"{r['theta_max_deg']:.2f} ({ref['theta_max_deg'] + THETA_EXCESS:.2f}) | "
                     f"{1e3 * r['E_ss']:.2f} | {r['F_rest_rms']:.1f} | {r['F_rest_pp']:.1f} | "
                     f"{ok} |")
    lines += ["", "Each row is the worst of the seeds at that load. Wire the set to the "
              "controller FMU (`ssd:ParameterBinding`, or fmpy's `start_values`); "
              + ("the plant's `F_applied` to the controller's, as the rig does."
                 if spec["drive"]["reports_force"] else
                 "the rig reports no force: leave `F_applied` unwired (the set does not "
                 "read it: force_source = none)."), ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec")
    ap.add_argument("--out", required=True, help="where controller.ssv and report.md go")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler")
    ap.add_argument("--workers", type=int, help="local worker processes (one per core)")
    ap.add_argument("--batch", required=True, help="the crane-batch binary")
    ap.add_argument("--fmus", required=True, help="folder of fmu_plant.fmu, fmu_controller.fmu")
    ap.add_argument("--pack", required=True, help="the controller's pack binary (writes the .ssv)")
    a = ap.parse_args()
    try:
        sys.exit(tune(a))
    except (SpecError, sweep.SpecError) as e:
        sys.exit(str(e))
    except KeyboardInterrupt:
        sys.exit(130)


if __name__ == "__main__":
    main()
