#!/usr/bin/env bash
# What the sweep machinery needs, for scripts/sweep.sh and scripts/tune.sh: libclang-dev
# (crane-batch is built on the fmi importer, whose bindgen needs it; installed from Debian
# if missing), the venv with Dask and pyarrow (scripts/python-env.sh sweep), the packed
# FMUs (scripts/package.sh) and target/release/crane-batch. Prints the venv's python.
# Usage: PY=$(scripts/sweep-env.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh
need libclang-dev
PY=$(scripts/python-env.sh sweep)
scripts/package.sh >&2
cargo build --quiet --release -p master --bin crane-batch >&2
echo "$PY"
