#!/usr/bin/env bash
# The main job: builds and packs both FMUs, runs every load case × method through fmpy
# (the Gauss–Seidel master over the .fmu files) with a progress display, prints the
# table next to the paper's numbers, and writes out/: table.md, a CSV per run, one
# figure per case and report.html (all of it in one self-contained page). A second run reuses the build and the venv.
# Usage: scripts/run-cases.sh [out dir]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}

PY=$(scripts/python-env.sh main)
scripts/package.sh
cargo run --quiet --release -p studies --bin reference -- target/reference
"$PY" scripts/python/run_cases.py "$out"
