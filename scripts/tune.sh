#!/usr/bin/env bash
# A controller parameter set from a rig's datasheet: SPEC.toml (sensors, drive, loop step,
# load range, target; scripts/tune.py says the format) in, DIR/controller.ssv (the
# controller FMU's variables) and DIR/report.md (the chosen values, why, and what the
# closed loop does over the load range) out, every number measured through the two FMUs
# by the sweep machinery (crane-batch on Dask, scripts/sweep.py). Bad input is refused
# before anything runs, each problem named by its key. A rig on which no set meets the
# targets gets DIR/closest.ssv and a report that says so, and exit status 3.
# Installs what the sweep needs (libclang-dev for crane-batch, the venv with Dask and
# pyarrow) and packs the FMUs (scripts/package.sh). About 2 min on 2 cores at a 1 ms step.
# Usage: scripts/tune.sh SPEC.toml --out DIR [--scheduler ADDRESS] [--workers N]
# Example: scripts/tune.sh studies/rigs/slow-drive.toml --out target/tune/slow-drive
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/tune.sh SPEC.toml --out DIR [--scheduler ADDRESS] [--workers N]" >&2; exit 2; }

PY=$(scripts/sweep-env.sh)
cargo build --quiet --release -p fmu-controller --features pack --bin pack_controller
PYTHONPATH=scripts exec "$PY" scripts/tune.py "$@" --batch target/release/crane-batch \
  --fmus target/fmu --pack target/release/pack_controller
