#!/usr/bin/env bash
# The crane linearised from the plant FMU (scripts/python/linearize.py): A, B, C, D from
# the FMU's own exact directional derivatives through fmpy, the poles and a Bode plot from
# F to x and to theta for each load case, P = ∂der/∂(M, m, L, g), and OUT/index.html showing
# them (rendered in Chromium by scripts/check-docs.sh). Needs
# target/fmu/fmu_plant.fmu (scripts/package.sh) and the main job's venv.
# Usage: scripts/linearize.sh [--fmi3] [--case NAME]... [--set NAME=VALUE]...
#                             [--state x,v,theta,omega] [--input F,d1_ext,d2_ext] OUT
# e.g. scripts/linearize.sh target/linearize
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh
PY=$(scripts/python-env.sh main)
exec "$PY" scripts/python/linearize.py "$@"
