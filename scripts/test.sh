#!/usr/bin/env bash
# Every check the project has: the main job as on a bare machine (libclang hidden, and
# the dependency graph of its packages free of the fmi importer), formatting, clippy
# (warnings are errors), packing both FMUs, the FMUs' documentation pages and the main
# job's report rendered in Chromium (scripts/check-docs.sh), the Rust tests (cargo test,
# including the black-box tests that load the .fmu files through the fmi importer:
# conformance suite, fuzzer, panic safety, concurrency, the glibc floor), the benchmarks
# built and each criterion benchmark run once, the instruction budgets of the FMUs' hot
# calls (scripts/instructions.sh, callgrind), the FMUs built for Windows x64 and aarch64
# Linux and run under wine and qemu-aarch64 against this machine's
# (scripts/check-platforms.sh), the source-code FMUs built from their descriptions and
# run against the native libraries (scripts/check-sources.sh), the release with six platforms and its sources (scripts/release.sh
# target/dist, checked by tests/python/test_release.py), the packages packed from a
# second checkout path byte for byte (scripts/check-reproducible.sh), valgrind
# memcheck over both FMUs
# (scripts/valgrind.sh), the FMUs in a Debian 11 userland (scripts/check-old-glibc.sh),
# the FMI cross-check tree (scripts/cross-check.sh), the mutation-testing setup
# (scripts/mutants.sh --list, which installs the pinned cargo-mutants) and the Python
# tests (pytest with fmpy, libcosim, Ecos and fmutool).
# Installs what a fresh
# machine lacks: the rustfmt/clippy components, libclang-dev (bindgen, for the fmi
# crate), valgrind, debootstrap, libxml2-utils (xmllint, the schema tests), chromium (and nodejs/npm if absent; check-docs.sh) and a
# venv with the pinned requirements.
# Every step's header shows the seconds since the start. Ends with one line:
# "tests: N passed, M failed".
# --quick: the inner loop, under 3 minutes warm: cargo fmt --check, clippy, and the
# unit and in-process tests of every crate (no packed FMU, no other platform, no
# pytest); CI runs everything.
# The tools (master/: crane-batch, run-fmu, hil-latency) and the valgrind workloads run
# as `cargo test` built them, in the test profile (CRANE_TOOLS_PROFILE=dev,
# scripts/tools-profile.sh): the same code without a release build of the fmi importer's
# tree, which cost a cold run 1.5 min. The tests venv installs while the main job builds.
# Usage: scripts/test.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf "\n==> [%d s] %s\n" "$SECONDS" "$*"; }
quick=false
case "${1:-}" in
  --quick) quick=true ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac

step "toolchain and system packages"
if ! cargo fmt --version >/dev/null 2>&1 || ! cargo clippy --version >/dev/null 2>&1; then
  rustup component add rustfmt clippy
fi
source scripts/lib.sh
# --quick needs what its tests build and run (bindgen's libclang for the fmi importer of
# the crates' dev-dependencies, xmllint for the schema tests); the whole suite more.
need libclang-dev libxml2-utils:xmllint
$quick || need valgrind:valgrind debootstrap:debootstrap
export CRANE_TOOLS_PROFILE=dev

if $quick; then
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  step "cargo fmt --check"
  cargo fmt --all -- --check
  step "cargo clippy --all-targets --all-features -- -D warnings"
  cargo clippy --workspace --all-targets --all-features -- -D warnings
  step "unit and in-process tests (crane, studies, fmi-export, the model crates, the packer; the house)"
  echo "skipped: packing_twice_gives_the_bytes_of_the_shipped_fmu (compares with the packed" \
    "target/fmu, which --quick does not build), the black-box suites of tests/ and pytest (they load" \
    "the packed FMUs): scripts/test.sh without --quick runs them"
  cargo test -q -p crane -p studies -p fmi-export -p fmu-plant -p fmu-controller -p model-description -- \
    --skip packing_twice_gives_the_bytes_of_the_shipped_fmu 2>&1 | tee "$log"
  cargo test -q -p crane-fmu-tests --test imports 2>&1 | tee -a "$log"
  step "done (--quick)"
  awk '/^test result:/ { p += $4; f += $6 } END { printf "\ntests: %d passed, %d failed\n", p, f }' "$log"
  exit 0
fi

# The main level of the venv now (the main job links with its cargo-zigbuild); the rest
# installs in the background while the main job builds, and is waited for below.
scripts/python-env.sh main >/dev/null
venv_log=$(mktemp)
scripts/python-env.sh tests >"$venv_log.out" 2>"$venv_log" &
venv_pid=$!
venv() {
  if [ -n "${venv_pid:-}" ]; then
    wait "$venv_pid" || { cat "$venv_log" >&2; echo "the tests venv failed to install" >&2; exit 1; }
    cat "$venv_log" >&2
    venv_pid=
  fi
  PY=$(cat "$venv_log.out")
}

step "the main job on a bare machine: no importer in its build, libclang hidden"
# What the main job builds (the FMU libraries, their packing binaries, crane's reference
# runner) must not pull the fmi importer, whose bindgen needs libclang.
graph=$(cargo tree -e normal,build --prefix none -p fmu-plant -p fmu-controller -p fmu-panic \
  -p model-description -p crane -p studies --features fmu-plant/pack,fmu-controller/pack,fmu-panic/pack)
if grep -E '^(fmi|fmi-sys|bindgen|clang-sys) ' <<<"$graph"; then
  echo "the main job's build pulls the fmi importer (above)" >&2
  exit 1
fi
scripts/without-libclang.sh scripts/run-cases.sh target/main-job

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --all-targets --all-features -- -D warnings"
cargo clippy --workspace --all-targets --all-features -- -D warnings

step "package the FMUs (portable; the main job built them), write the reference runner's results"
scripts/package.sh
cargo run --quiet --release -p studies --bin reference -- target/reference

step "the deployment study's document is what the study measures now (every number of docs/deployment.md and its map)"
cargo run --quiet --release -p studies --bin deployment -- --check

step "the documentation in a real browser: both FMUs' pages and the main job's report (Chromium)"
scripts/check-docs.sh target/main-job

log=$(mktemp)
trap 'rm -f "$log" "$log.sources" "$venv_log" "$venv_log.out"' EXIT

step "cargo test"
cargo test --workspace 2>&1 | tee "$log"

step "HIL latency, briefly (10^4 steps through both FMUs' C ABI; cargo test's build: scripts/bench.sh measures in release)"
# As cargo test built it (scripts/tools-profile.sh: `cargo run` rebuilt the tree under
# other features, 25 s of a cold run).
. scripts/tools-profile.sh
build_tools hil-latency
"$tools_dir"/hil-latency --steps 10000

step "the benchmarks: built, and each criterion benchmark run once (scripts/bench.sh measures)"
# In the test profile, on cargo test's artifacts (a release build of the benchmarks took
# 4.4 min of a cold run here; scripts/bench.sh builds them so), and with --workspace, the
# features cargo test built with (a -p selection rebuilt the tree: 12 s). link_flavour
# compares with a host-linked build that only scripts/bench.sh packs: built, not run.
cargo test --workspace --benches --no-run
cargo test --workspace --bench closed_loop --bench fmi_overhead --bench fmi3_overhead --bench c_floor

step "instruction budgets of the hot calls (callgrind; more than 3 % over a budget fails)"
scripts/instructions.sh | tee -a "$log"

step "Windows x64 and aarch64 Linux: the FMUs built for them and run under wine and qemu against this machine's (scripts/check-platforms.sh)"
scripts/check-platforms.sh | tee -a "$log"

step "the source-code FMUs: built from their descriptions with gcc and clang, for x86-64 and armv7, linked into one executable, run against the native libraries (scripts/check-sources.sh)"
scripts/check-sources.sh | tee "$log.sources"
tail -n 1 "$log.sources" >> "$log"

step "the release: FMUs with six platforms' binaries and their sources, the SSP, SBOMs, SHA256SUMS (scripts/release.sh target/dist)"
scripts/release.sh target/dist

step "the packages do not depend on the checkout's path (scripts/check-reproducible.sh)"
venv
scripts/check-reproducible.sh

step "valgrind memcheck: instance and FMU-state cycles, fuzzed calls"
scripts/valgrind.sh

step "the FMUs in a Debian 11 userland (glibc 2.31, fmpy 0.3.21) against this machine"
scripts/check-old-glibc.sh

step "the FMI cross-check tree of the release's FMUs, validated"
scripts/cross-check.sh target/dist

step "mutation testing is set up (scripts/mutants.sh --list; the full run is its own script)"
scripts/mutants.sh --list

step "pytest (two workers, pytest-xdist)"
venv
"$PY" -m pytest -q -n 2 tests/python 2>&1 | tee -a "$log"

step "done"
# `set -o pipefail` has already stopped the script if a suite failed.
awk '/^test result:/ { p += $4; f += $6 }
     /^[0-9]+ passed/ { p += $1 }
     /^(instruction budgets|platform .*|source FMUs): [0-9]+ passed, [0-9]+ failed$/ {
       n = split($0, w, " "); p += w[n - 3]; f += w[n - 1] }
     END { printf "\ntests: %d passed, %d failed\n", p, f }' "$log"
