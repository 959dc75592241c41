#!/usr/bin/env bash
# What the sweep machinery needs, for scripts/sweep.sh and scripts/tune.sh: libclang-dev
# (crane-batch is built on the fmi importer, whose bindgen needs it; installed from Debian
# if missing), the venv with Dask and pyarrow (scripts/python-env.sh sweep), the packed
# FMUs (scripts/package.sh) and target/release/crane-batch. Prints the venv's python.
# Usage: PY=$(scripts/sweep-env.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
if ! dpkg -s libclang-dev >/dev/null 2>&1; then
  apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libclang-dev >&2
fi
PY=$(scripts/python-env.sh sweep)
scripts/package.sh >&2
cargo build --quiet --release -p crane-fmu-tests --bin crane-batch >&2
echo "$PY"
