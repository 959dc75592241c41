#!/usr/bin/env bash
# Every check the project has: formatting, clippy (warnings are errors), a build of the
# benchmarks, packing both FMUs, the Rust tests (cargo test, including the black-box
# tests that load the .fmu files through the fmi importer: conformance suite, fuzzer,
# panic safety, concurrency), valgrind memcheck over both FMUs (scripts/valgrind.sh) and
# the Python tests (pytest with fmpy). Installs what a fresh machine lacks: the
# rustfmt/clippy components, libclang-dev (bindgen, for the fmi crate), valgrind and a
# venv with the pinned requirements.
# Ends with one line: "tests: N passed, M failed".
# Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain and system packages"
if ! cargo fmt --version >/dev/null 2>&1 || ! cargo clippy --version >/dev/null 2>&1; then
  rustup component add rustfmt clippy
fi
missing=()
for pkg in libclang-dev valgrind; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
PY=$(scripts/python-env.sh)

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "benches build"
cargo bench --workspace --no-run

step "package the FMUs, write the reference runner's results"
scripts/package.sh
cargo run --quiet --release -p crane --bin reference -- target/reference

step "HIL latency, briefly (10^4 steps through both FMUs' C ABI)"
cargo run --quiet --release -p crane-fmu-tests --bin hil-latency -- --steps 10000

log=$(mktemp)
trap 'rm -f "$log"' EXIT

step "cargo test"
cargo test --workspace 2>&1 | tee "$log"

step "valgrind memcheck: instance and FMU-state cycles, fuzzed calls"
scripts/valgrind.sh

step "pytest"
"$PY" -m pytest -q tests/python 2>&1 | tee -a "$log"

# `set -o pipefail` has already stopped the script if a suite failed.
awk '/^test result:/ { p += $4; f += $6 }
     /^[0-9]+ passed/ { p += $1 }
     END { printf "\ntests: %d passed, %d failed\n", p, f }' "$log"
