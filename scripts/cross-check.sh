#!/usr/bin/env bash
# FMI cross-check evidence: writes the cross-check vendor tree under target/cross-check/
# (fmus/2.0/cs/<platform>/crane-fmu/<version>/<model>/, for each of the rules' linux64,
# win64 and darwin64 that the FMU carries, with the FMU, its reference, inputs, options
# and ReadMe.txt; results/2.0/cs/linux64/<importer>/<version>/crane-fmu/<version>/
# <model>/ with <model>_out.csv and passed) for the importers fmpy, rust-fmi (the fmi
# crate, target/release/run-fmu) and libcosim, checks every result with fmpy's signal
# validation and the whole tree with fmpy.cross_check.validate_vendor_repo, and prints
# the verdicts. Fails on any problem. Needs target/fmu (scripts/package.sh), or the FMUs
# of FMU_DIR (scripts/test.sh gives the release's five-platform ones, target/dist).
# Usage: scripts/cross-check.sh [FMU_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

PY=$(scripts/python-env.sh tests)
cargo run --quiet --release -p studies --bin reference -- target/reference
. scripts/tools-profile.sh
build_tools run-fmu
"$PY" tests/python/cross_check.py target/cross-check "$tools_dir"/run-fmu "$@"
