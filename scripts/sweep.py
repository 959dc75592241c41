"""A sweep of closed-loop runs of the two FMUs on Dask (scripts/sweep.sh is the front).

The work is the native master's batch mode (`crane-batch`, master/src/batch.rs): this
file expands the spec into points, has the batch binary check them all before anything
runs, cuts them into chunks and hands each chunk to a Dask worker, which runs it through
`crane-batch` and returns its rows. The binary and the two .fmu files travel with the
work (scattered to every worker, written to a cache named by their content hash), so a
remote cluster needs no shared filesystem, only the same kind of Linux machine.

Spec (TOML): `name`, `stop_time` [s], `step` [s], optional `band` (settling band, 0.05),
`[grid]` (full factorial: every key `<fmu>.<variable>` with a non-empty list of values),
`[fixed]` (one value per key), and optional `[random]`: `samples = N`, `seed = S` and keys
with `{ uniform = [low, high] }` or `{ normal = [mean, sd] }`. With `[random]` every grid
point runs the same N draws (sample i draws from seed S and i alone, so grid points are
compared on common random numbers). Choices are written by item name ("paper", "wu").
`chunk` (20) is how many points one task runs: one crane-batch process per chunk.
`[variants.<axis>.<name>]` tables make an axis whose values are bundles of settings (a
law's parameter set, a sensing scenario): each table holds `<fmu>.<variable>` values and
optionally `step`; the axis crosses the grid, its column holds the variant's name, and a
variable a variant does not set stays at the FMU's start value. `description` (text)
opens the report.

Results: DIR/<name>/results.parquet, one row per point: the point's parameters under
their spec keys, `sample` (with [random]), the metrics `t_s` (NaN: never settled),
`M_p, theta_max_deg, E_ss, F_rest_rms, F_rest_pp`, `diverged`, `error` (the FMU's
message where a run failed), and `point`, the key of the point: a hash of its values,
the settings and both FMUs' GUIDs. Finished chunks are kept in DIR/<name>/parts/ as they
arrive; a rerun (or a run after Ctrl-C) computes only the points not yet there.
DIR/<name>/report.md (or the file of --report) holds heatmaps and the worst points.
"""

import argparse
import hashlib
import itertools
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time
import tomllib
import zipfile
from contextlib import ExitStack
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
from dask.distributed import Client, LocalCluster, as_completed

import sweep_report

METRICS = ["t_s", "M_p", "theta_max_deg", "E_ss", "F_rest_rms", "F_rest_pp", "diverged", "error"]
TOP_KEYS = {"name", "description", "stop_time", "step", "band", "grid", "fixed", "random",
            "chunk", "variants"}


class SpecError(Exception):
    pass


def load_spec(path):
    """The spec at `path`, its structure checked; every problem in one SpecError."""
    try:
        spec = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SpecError(f"{path}: {e}") from e
    problems = [f"unknown key {k!r} (allowed: {', '.join(sorted(TOP_KEYS))})"
                for k in spec if k not in TOP_KEYS]
    if not isinstance(spec.get("name"), str) or not re.fullmatch(r"[\w.-]+", spec.get("name", "")):
        problems.append("name: a word of letters, digits, '.', '-', '_' is required")
    for key, low, high in [("stop_time", 0, 1e6), ("step", 0, 1), ("band", 0, 1)]:
        if key not in spec and key == "band":
            continue
        v = spec.get(key)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not low < v <= high:
            problems.append(f"{key} = {v!r}: a number in ({low}, {high}] is required")
    grid = spec.get("grid", {})
    if not isinstance(grid, dict) or not grid:
        problems.append("[grid] is empty: give at least one key with a list of values")
    else:
        for k, values in grid.items():
            if not isinstance(values, list) or not values:
                problems.append(f"grid {k!r}: a non-empty list of values is required")
    for k, v in spec.get("fixed", {}).items():
        if isinstance(v, (list, dict)):
            problems.append(f"fixed {k!r}: one value is required, not {v!r}")
    rnd = spec.get("random")
    if rnd is not None:
        n = rnd.get("samples")
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            problems.append(f"random samples = {n!r}: a positive integer is required")
        if not isinstance(rnd.get("seed", 0), int):
            problems.append("random seed: an integer is required")
        for k, d in rnd.items():
            if k in ("samples", "seed"):
                continue
            ok = isinstance(d, dict) and len(d) == 1 and next(iter(d)) in ("uniform", "normal")
            pair = next(iter(d.values())) if ok else None
            if not ok or not (isinstance(pair, list) and len(pair) == 2
                              and all(isinstance(x, (int, float)) for x in pair)):
                problems.append(f"random {k!r}: {{ uniform = [low, high] }} or "
                                f"{{ normal = [mean, sd] }} is required")
    variants = spec.get("variants", {})
    if not isinstance(variants, dict):
        problems.append("[variants]: tables [variants.<axis>.<name>] are required")
        variants = {}
    for axis, named in variants.items():
        if not isinstance(named, dict) or not named or not all(
                isinstance(v, dict) for v in named.values()):
            problems.append(f"variants {axis!r}: one or more tables "
                            f"[variants.{axis}.<name>] are required")
            continue
        if axis in grid or "." in axis:
            problems.append(f"variants {axis!r}: an axis name without '.', not a grid key")
        for name, table in named.items():
            for k, v in table.items():
                if k == "step":
                    if not isinstance(v, (int, float)) or isinstance(v, bool) or not 0 < v <= 1:
                        problems.append(f"variants {axis}.{name} step = {v!r}: a number in "
                                        f"(0, 1] is required")
                elif isinstance(v, (list, dict)):
                    problems.append(f"variants {axis}.{name} {k!r}: one value is required")
    keys = list(grid) + list(spec.get("fixed", {})) + [
        k for k in (rnd or {}) if k not in ("samples", "seed")]
    for k in {k for k in keys if keys.count(k) > 1}:
        problems.append(f"{k!r} is given twice")
    chunk = spec.get("chunk", 20)
    if not isinstance(chunk, int) or chunk < 1:
        problems.append(f"chunk = {chunk!r}: a positive integer is required")
    if problems:
        raise SpecError(f"{path}: {len(problems)} problem(s):\n  " + "\n  ".join(problems))
    return spec


def points(spec):
    """The points of `spec`: a list of {key: value}, with each variant axis's name and
    "step" where a variant sets it, and "sample" with [random]."""
    grid, fixed, rnd = spec["grid"], spec.get("fixed", {}), spec.get("random")
    variants = spec.get("variants", {})
    out = []
    bundles = itertools.product(*([(axis, name, table) for name, table in named.items()]
                                  for axis, named in variants.items()))
    for combo, chosen in itertools.product(list(itertools.product(*grid.values())),
                                           list(bundles)):
        base = dict(zip(grid, combo))
        for axis, name, table in chosen:
            base[axis] = name
            base |= table
        base |= fixed
        if rnd is None:
            out.append(base)
            continue
        for i in range(rnd["samples"]):
            draw = random.Random(f"{rnd.get('seed', 0)}-{i}")
            p = dict(base)
            for k, d in rnd.items():
                if k in ("samples", "seed"):
                    continue
                (kind, (a, b)), = d.items()
                p[k] = draw.uniform(a, b) if kind == "uniform" else draw.gauss(a, b)
            p["sample"] = i
            out.append(p)
    return out


def text(v):
    """A value as crane-batch reads it."""
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v) if isinstance(v, float) else str(v)


def guid(fmu):
    with zipfile.ZipFile(fmu) as z:
        m = re.search(r'guid="([^"]+)"', z.read("modelDescription.xml").decode())
    return m.group(1)


def point_key(p, settings, guids):
    blob = json.dumps([sorted((k, text(v)) for k, v in p.items()), settings, guids])
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


def table(keys, pts):
    """The points as crane-batch's CSV: an empty field where a point leaves a key unset."""
    return ",".join(keys) + "\n" + "".join(
        ",".join(text(p[k]) if k in p else "" for k in keys) + "\n" for p in pts)


def parameter_keys(spec, pts):
    """Every `<fmu>.<variable>` key of the points, in the order they first appear."""
    meta = {"sample", "step", *spec.get("variants", {})}
    return list(dict.fromkeys(k for p in pts for k in p if k not in meta))


def parse_rows(csv_text, n_keys):
    """The metric fields of crane-batch's rows (the error field may hold commas)."""
    rows = []
    for line in csv_text.splitlines()[1:]:
        fields = line.split(",", n_keys + 7)[n_keys:]
        t_s, m_p, th, e_ss, rms, pp, div, err = fields
        rows.append({
            "t_s": float(t_s), "M_p": float(m_p), "theta_max_deg": float(th),
            "E_ss": float(e_ss), "F_rest_rms": float(rms), "F_rest_pp": float(pp),
            "diverged": div == "true",
            "error": err[1:-1].replace('""', '"') if err else None,
        })
    return rows


def cached(folder, name, blob, mode=0o644):
    """`blob` written once into this machine's cache folder `folder` (named by hashes)."""
    d = Path(tempfile.gettempdir()) / "crane-sweep-cache" / folder
    path = d / name
    if not path.exists():
        d.mkdir(parents=True, exist_ok=True)
        tmp = d / f".{name}.{os.getpid()}"
        tmp.write_bytes(blob)
        tmp.chmod(mode)
        tmp.replace(path)
    return path


def run_chunk(files, keys, pts, settings):
    """On a worker: runs one chunk through crane-batch; its rows, in order. `files` are
    (bytes, hash) of the binary and the two FMUs."""
    (binary, h_bin), (plant, h_plant), (controller, h_controller) = files
    exe = cached(h_bin, "crane-batch", binary, 0o755)
    pair = f"{h_plant}-{h_controller}"
    cached(pair, "fmu_plant.fmu", plant)
    fmu_dir = cached(pair, "fmu_controller.fmu", controller).parent
    with tempfile.TemporaryDirectory() as tmp:
        src, out = Path(tmp) / "points.csv", Path(tmp) / "rows.csv"
        src.write_text(table(keys, pts))
        run = subprocess.run(
            [str(exe), str(src), str(out), "--fmus", str(fmu_dir),
             "--stop-time", repr(settings["stop_time"]), "--step", repr(settings["step"]),
             "--band", repr(settings["band"])],
            capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(f"crane-batch failed: {run.stderr.strip()}")
        return parse_rows(out.read_text(), len(keys))


def check_points(exe, fmu_dir, keys, pts):
    """crane-batch --check over every point: one message naming each refusal."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "points.csv"
        src.write_text(table(keys, pts))
        run = subprocess.run([str(exe), str(src), "--check", "--fmus", str(fmu_dir)],
                             capture_output=True, text=True)
    if run.returncode != 0:
        raise SpecError(run.stderr.strip())


class Progress:
    """The sweep's progress on stderr: on a terminal one line rewritten in place (``\\r``)
    at every finished chunk; in a log (stderr not a terminal) a plain line at every tenth
    of the runs and at least every 30 s, so a long sweep leaves short lines."""

    EVERY_S = 30.0

    def __init__(self, total, done, stream=sys.stderr, clock=time.monotonic):
        self.total, self.first, self.stream, self.clock = total, done, stream, clock
        self.started = self.last_time = clock()
        self.last_tenth = 10 * done // max(total, 1)
        self.tty = stream.isatty()

    def text(self, done):
        rate = (done - self.first) / max(self.clock() - self.started, 1e-9)
        eta = (self.total - done) / rate if rate > 0 else math.inf
        eta_text = f"{eta:.0f} s" if math.isfinite(eta) else "?"
        return f"{done}/{self.total} runs, {rate:.1f} runs/s, ETA {eta_text}"

    def update(self, done):
        if self.tty:
            print(f"\r{self.text(done)}   ", end="", file=self.stream, flush=True)
            return
        tenth, now = 10 * done // max(self.total, 1), self.clock()
        if tenth > self.last_tenth or now - self.last_time >= self.EVERY_S:
            self.last_tenth, self.last_time = tenth, now
            print(self.text(done), file=self.stream, flush=True)

    def end(self):
        """Ends the rewritten line (a terminal's); a log's lines are ended already."""
        if self.tty:
            print(file=self.stream)


def sweep(spec_path, out, scheduler, workers, exe, fmu_dir, report=None, connect_timeout=10.0):
    spec = load_spec(spec_path)
    settings = {"stop_time": float(spec["stop_time"]), "step": float(spec["step"]),
                "band": float(spec.get("band", 0.05))}
    fmus = [Path(fmu_dir) / "fmu_plant.fmu", Path(fmu_dir) / "fmu_controller.fmu"]
    guids = [guid(f) for f in fmus]
    pts = points(spec)
    keys = parameter_keys(spec, pts)
    check_points(exe, fmu_dir, keys, pts)
    for p in pts:
        p["point"] = point_key(p, settings | {"step": p.get("step", settings["step"])}, guids)
    home = Path(out) / spec["name"]
    parts = home / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    done = set()
    for part in parts.glob("*.parquet"):
        done.update(pq.read_table(part, columns=["point"]).column("point").to_pylist())
    todo = [p for p in pts if p["point"] not in done]
    print(f"{spec['name']}: {len(pts)} points, {len(pts) - len(todo)} done before, "
          f"{len(todo)} to run", file=sys.stderr)
    chunk = spec.get("chunk", 20)
    # A chunk runs at one step: the points of each step apart.
    by_step = {}
    for p in todo:
        by_step.setdefault(p.get("step", settings["step"]), []).append(p)
    chunks = [(step, group[i:i + chunk]) for step, group in by_step.items()
              for i in range(0, len(group), chunk)]
    if chunks:
        with ExitStack() as stack:
            try:
                if scheduler:
                    client = stack.enter_context(Client(scheduler, timeout=f"{connect_timeout}s"))
                else:
                    cluster = stack.enter_context(LocalCluster(
                        n_workers=workers or os.cpu_count(), threads_per_worker=1,
                        processes=True, dashboard_address=None))
                    client = stack.enter_context(Client(cluster))
            except (OSError, TimeoutError) as e:
                raise SpecError(f"cannot reach the Dask scheduler {scheduler}: {e}") from e
            blobs = [Path(exe).read_bytes()] + [f.read_bytes() for f in fmus]
            files = [(b, hashlib.sha256(b).hexdigest()[:16]) for b in blobs]
            files = client.scatter(files, broadcast=True)
            futures = {}
            for step, c in chunks:
                f = client.submit(run_chunk, files, keys,
                                  [{k: p[k] for k in keys if k in p} for p in c],
                                  settings | {"step": float(step)}, pure=False)
                futures[f] = c
            finished = len(pts) - len(todo)
            started, shown = time.monotonic(), Progress(len(pts), finished)
            try:
                for f in as_completed(futures):
                    c = futures[f]
                    rows = f.result()
                    records = [p | r for p, r in zip(c, rows)]
                    name = hashlib.sha256("".join(p["point"] for p in c).encode()).hexdigest()[:16]
                    tmp = parts / f".{name}.tmp"
                    pq.write_table(arrow_table(records), tmp)
                    tmp.replace(parts / f"{name}.parquet")
                    finished += len(c)
                    shown.update(finished)
            except KeyboardInterrupt:
                shown.end()
                print("interrupted: the finished rows are kept; rerun to go on", file=sys.stderr)
                merge(home, pts)
                raise
            elapsed = time.monotonic() - started
            shown.end()
            print(f"ran {len(todo)} points in {elapsed:.2f} s "
                  f"({len(todo) / elapsed:.1f} points/s, from submission to the last row)",
                  file=sys.stderr)
    rows = merge(home, pts)
    if report is False:  # a caller with a report of its own (scripts/tune.py)
        print(f"wrote {home / 'results.parquet'} ({len(rows)} rows)", file=sys.stderr)
        return rows
    report = Path(report) if report else home / "report.md"
    sweep_report.write(report, spec, rows)
    print(f"wrote {home / 'results.parquet'} ({len(rows)} rows) and {report}", file=sys.stderr)
    return rows


def arrow_table(records):
    """`records` as an Arrow table, every key of any record a column (null where a record
    lacks it), the metric columns always of their own types."""
    columns = list(dict.fromkeys(k for r in records for k in r))
    # A choice given by code at one point and by name at another: the column as text.
    mixed = {k for k in columns if len({type(r[k]) is str for r in records
                                         if r.get(k) is not None}) > 1}
    table = pa.Table.from_pylist([{k: text(r[k]) if k in mixed and r.get(k) is not None
                                   else r.get(k) for k in columns} for r in records])
    types = {"t_s": pa.float64(), "M_p": pa.float64(), "theta_max_deg": pa.float64(),
             "E_ss": pa.float64(), "F_rest_rms": pa.float64(), "F_rest_pp": pa.float64(),
             "diverged": pa.bool_(), "error": pa.string(), "point": pa.string()}
    schema = pa.schema([pa.field(f.name, types.get(f.name, f.type)) for f in table.schema])
    return table.cast(schema)


def merge(home, pts):
    """results.parquet from the parts: one row per point of the spec, in its order."""
    by_key = {}
    for part in sorted((home / "parts").glob("*.parquet")):
        for r in pq.read_table(part).to_pylist():
            by_key[r["point"]] = r
    rows = [by_key[p["point"]] for p in pts if p["point"] in by_key]
    if rows:
        names = dict.fromkeys(k for r in rows for k in r)
        order = [k for k in names if k not in METRICS + ["point"]] + METRICS + ["point"]
        pq.write_table(arrow_table([{k: r.get(k) for k in order} for r in rows]),
                       home / "results.parquet")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    ap.add_argument("--out", default="target/sweeps", help="results folder (target/sweeps)")
    ap.add_argument("--workers", type=int, help="local worker processes (one per core)")
    ap.add_argument("--batch", required=True, help="the crane-batch binary")
    ap.add_argument("--fmus", required=True, help="folder of fmu_plant.fmu, fmu_controller.fmu")
    ap.add_argument("--report", help="where the report goes (DIR/<name>/report.md)")
    ap.add_argument("--connect-timeout", type=float, default=10.0,
                    help="seconds to wait for --scheduler before giving up (10)")
    a = ap.parse_args()
    if a.workers is not None and a.workers < 1:
        sys.exit("--workers: at least 1")
    if not a.connect_timeout > 0:
        sys.exit("--connect-timeout: more than 0 s")
    try:
        sweep(a.spec, a.out, a.scheduler, a.workers, a.batch, a.fmus, a.report,
              a.connect_timeout)
    except SpecError as e:
        sys.exit(str(e))
    except KeyboardInterrupt:
        sys.exit(130)


if __name__ == "__main__":
    main()
