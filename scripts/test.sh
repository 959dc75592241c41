#!/usr/bin/env bash
# Every check the project has: formatting, clippy (warnings are errors), a build of the
# benchmarks, and the tests. Installs what a fresh machine lacks (the rustfmt and clippy
# components). Ends with one line: "tests: N passed, M failed".
# Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain components"
if ! cargo fmt --version >/dev/null 2>&1 || ! cargo clippy --version >/dev/null 2>&1; then
  rustup component add rustfmt clippy
fi

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "benches build"
cargo bench --workspace --no-run

step "cargo test"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cargo test --workspace 2>&1 | tee "$log"
# `set -o pipefail` has already stopped the script if cargo test failed.
awk '/^test result:/ { p += $4; f += $6 } END { printf "\ntests: %d passed, %d failed\n", p, f }' "$log"
