#!/usr/bin/env bash
# A sweep of closed-loop runs of the two FMUs on Dask: expands SPEC.toml into points,
# checks them all (every refused key or value named before anything runs), runs them in
# chunks through the native master's batch mode (crane-batch) on a local cluster (one
# worker process per core) or on the Dask cluster at --scheduler, with a progress line,
# and writes DIR/<name>/results.parquet and DIR/<name>/report.md (scripts/sweep.py says
# the spec format and the columns). A rerun computes only the points not yet done.
# Installs what it needs: libclang-dev (crane-batch is built on the fmi importer, whose
# bindgen needs it) and a venv with Dask and pyarrow (scripts/sweep-requirements.txt);
# packs the FMUs (scripts/package.sh).
# Usage: scripts/sweep.sh SPEC.toml [--scheduler ADDRESS] [--out DIR] [--workers N]
#                        [--report FILE] [--connect-timeout S]
# The shipped study: scripts/sweep.sh studies/robustness.toml --report docs/robustness.md
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/sweep.sh SPEC.toml [--scheduler ADDRESS] [--out DIR] [--workers N]" >&2; exit 2; }

PY=$(scripts/sweep-env.sh)
exec "$PY" scripts/sweep.py "$@" --batch target/release/crane-batch --fmus target/fmu
