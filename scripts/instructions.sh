#!/usr/bin/env bash
# The instruction budgets of the FMUs' hot calls (docs/performance.md, "Instruction
# budgets"): builds the C host master/c-host/host.c and counts, under callgrind,
# fmi2DoStep and fmi3DoStep of both FMUs (at their defaults, the controller with
# modelDescription/deployable.ssv, the plant with modelDescription/rig.ssv) and
# fmi2GetDerivatives of the plant, over 2,000 replayed closed-loop steps each, against
# tests/budgets.txt. Fails when a count is more than 3 % over its budget, naming
# the call and the growth; prints the one-line change that lowers a budget a count is
# under. Deterministic: the same library counts the same, whatever the machine's load.
# Installs valgrind (Debian; its headers give the host callgrind's client requests) if
# missing. Needs target/fmu/*.fmu (scripts/package.sh). Takes about 30 s.
# Usage: scripts/instructions.sh [--fmus DIR] [--budgets FILE]
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/lib.sh
need valgrind:valgrind valgrind:/usr/include/valgrind/callgrind.h
master/c-host/build.sh
exec python3 tests/python/instructions.py "$@"
