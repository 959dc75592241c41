#!/usr/bin/env bash
# Every benchmark and measurement of docs/performance.md in one go, for re-measuring on
# a quiet machine: the machine, the core closed loop (criterion), fmi2DoStep through
# the C ABI vs direct Rust and the get/set calls (criterion), the plant step vs the C
# floor (criterion), one 20 s closed loop through every master (Python, one run), the
# fmpy master vs its stubbed loop, the HIL latency percentiles over 10^6 steps and the
# cost growth with sub-steps and instances, and the instruction counts of the core
# and the native closed loop (callgrind), and the portable libraries against a
# host-linked build of the same code. Takes about seven minutes.
# Usage: scripts/bench.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

step() { printf '\n==> %s\n' "$*"; }
# Criterion's progress lines out, its results in.
results() { grep -vE '^(Benchmarking|Found [0-9]+ outliers|  [0-9]+ \([0-9.]+%\) (low|high) (mild|severe)|Gnuplot not found)'; }
# The medians of a criterion group (criterion prints its mean estimates) as a table.
medians() { "$PY" tests/python/criterion_medians.py "$@"; echo; }

PY=$(scripts/python-env.sh)
scripts/package.sh
scripts/package.sh --native
cargo build --quiet --release -p master --bins

step "machine"
echo "nproc: $(nproc)"
lscpu | grep 'Model name'
uptime

step "core closed loop: cargo bench -p studies --bench closed_loop"
cargo bench --quiet -p studies --bench closed_loop 2>&1 | results
medians closed_loop_20s
medians floor_800k_sincos
medians plant_step_1ms_10_substeps

step "fmi2DoStep via FMI vs direct, get/set: cargo bench -p master --bench fmi_overhead"
cargo bench --quiet -p master --bench fmi_overhead 2>&1 | results
medians doStep
medians exchange

step "FMI 3.0 vs FMI 2.0 doStep, Model Exchange derivatives vs direct: cargo bench -p master --bench fmi3_overhead"
cargo bench --quiet -p master --bench fmi3_overhead 2>&1 | results
medians doStep_plant_fmi3 "FMI 2.0"
medians doStep_controller_fmi3 "FMI 2.0"
medians derivatives direct

step "plant step vs the C floor: cargo bench -p master --bench c_floor"
cargo bench --quiet -p master --bench c_floor 2>&1 | results
medians plant_step_1ms "C rk4 step (10 substeps)"

step "portable (glibc 2.17, zig) against host-linked libraries: cargo bench -p master --bench link_flavour"
cargo bench --quiet -p master --bench link_flavour

step "one 20 s closed loop through every master: tests/python/bench_closed_loop.py"
"$PY" tests/python/bench_closed_loop.py

step "fmpy master vs the same loop stubbed: tests/python/bench_master.py"
"$PY" tests/python/bench_master.py

step "HIL latency over 10^6 steps: target/release/hil-latency"
target/release/hil-latency

step "cost growth with sub-steps and instances: target/release/fmi-scaling"
target/release/fmi-scaling

step "instructions per closed loop (callgrind, deterministic; a warm-up run and one timed run each)"
need valgrind:valgrind
cg=$(mktemp -d)
for mode in core native; do
  valgrind --tool=callgrind --callgrind-out-file="$cg/$mode.out" \
    target/release/bench-closed-loop "$mode" --reps 1 >/dev/null 2>&1
  echo "-- $mode"
  callgrind_annotate --inclusive=yes "$cg/$mode.out" 2>/dev/null |
    grep -E '(crane::runner::run|closed_loop_with|Plant::step|fmi2SetReal|fmi2GetReal|fmi2DoStep|Model>::do_step) \[' |
    grep -vE 'fmi_sys' | cut -c1-120
done
rm -rf "$cg"
