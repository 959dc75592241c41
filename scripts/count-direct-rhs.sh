#!/usr/bin/env bash
# Instructions per direct call of the plant's right-hand side (master/c-host/direct-rhs:
# `PlantConfig::derivative` in Rust, fat LTO), at defaults and with the paper's
# disturbance, beside what scripts/instructions.sh counts for fmi2GetDerivatives
# (docs/performance.md, "fmi2GetDerivatives against a direct call"). Not in the suite.
# Usage: scripts/count-direct-rhs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
dir=master/c-host/direct-rhs
CARGO_TARGET_DIR=target/direct-rhs cargo build -q --release --manifest-path "$dir/Cargo.toml"
for mode in default disturbed; do
  out=$(mktemp)
  valgrind --tool=callgrind --toggle-collect='direct_rhs::direct_rhs' \
    --callgrind-out-file="$out" target/direct-rhs/release/direct-rhs "$mode" >/dev/null 2>&1
  total=$(sed -n 's/^totals: //p' "$out")
  rm -f "$out"
  echo "direct right-hand side ($mode): $((total / 2000)) instructions per call"
done
