#!/usr/bin/env bash
# Mutation testing with cargo-mutants (pinned below; installed from the crate registry
# if missing): every mutant cargo-mutants makes in crane/, fmi-export/, fmu-plant/ and
# fmu-controller/ (.cargo/mutants.toml says which files), each judged by the tests that
# run in-process on the mutated code:
#   crane          crane's own tests (unit tests, tests/closed_loop.rs, tests/no_alloc.rs)
#                  and the model crates' (FMU states of every law, through crane's
#                  Persist), without the snapshots of docs/reproduction.md and
#                  docs/deployment/map.csv, which only say that something changed;
#   fmi-export    fmi-export's tests and the model crates' (FMU states through the C
#                  entry points in-process, golden XML, allocations);
#   fmu-plant,     their own tests and fmi-export's.
#   fmu-controller
# The black-box suites of tests/ load target/fmu/*.fmu, which a mutant never reaches
# (they refuse stale FMUs), so they are not the judge here. Writes
# target/mutants/<crate>/mutants.out, and the report (scripts/mutants_report.py: the
# score, every missed mutant with its argument from docs/testing/equivalent.txt or NOT
# ARGUED) to docs/testing/<crate>.md, or for a filtered run to
# target/mutants/<crate>/report.md unless --report names a file. Exits 1 if a missed
# mutant is not argued. All four crates take about three hours on 2 cores.
# Usage: scripts/mutants.sh [--list] [--re REGEX] [--in-diff FILE] [--shard K/N]
#                           [--report FILE] [crate ...]
#   (default: all four crates; --re: only the mutants whose name matches, e.g. to re-judge
#   a run's missed ones; --in-diff: only those on the lines a diff changes, e.g. new code;
#   --shard K/N: the K-th of N interleaved parts, a sample)
set -euo pipefail
cd "$(dirname "$0")/.."

version=27.1.0
if ! cargo mutants --version 2>/dev/null | grep -qx "cargo-mutants $version"; then
  cargo install --locked cargo-mutants --version "$version"
fi
list=() filter=() report=
while [ $# -gt 0 ]; do
  case "$1" in
    --list) list=(--list); shift ;;
    --re|--in-diff|--shard) filter+=("$1" "$2"); shift 2 ;;
    --report) report=$2; shift 2 ;;
    *) break ;;
  esac
done
crates=("$@")
# The commit the mutants are made from (the working tree's changes, if any, come along).
MUTANTS_COMMIT="$(git log -1 --format=%h)$(git diff --quiet HEAD || echo ' + uncommitted changes')"
export MUTANTS_COMMIT
[ ${#crates[@]} -gt 0 ] || crates=(crane fmi-export fmu-plant fmu-controller)

# Compares the shipped target/fmu with a fresh packing: a mutant's scratch tree has no build.
shipped=(-- -- --skip packing_twice_gives_the_bytes_of_the_shipped_fmu)
for crate in "${crates[@]}"; do
  case "$crate" in
    crane) tests=crane,fmu-plant,fmu-controller
      skip=(-- -- --skip committed_reproduction_is_current --skip the_committed_map_holds_what_the_study_measures_now
        --skip packing_twice_gives_the_bytes_of_the_shipped_fmu) ;;
    fmi-export) tests=fmi-export,fmu-plant,fmu-controller skip=("${shipped[@]}") ;;
    fmu-plant|fmu-controller) tests=$crate,fmi-export skip=("${shipped[@]}") ;;
    *) echo "unknown crate $crate: crane, fmi-export, fmu-plant, fmu-controller" >&2; exit 2 ;;
  esac
  if [ ${#list[@]} -gt 0 ]; then
    echo "$crate: $(cargo mutants --list -p "$crate" "${filter[@]}" | wc -l) mutants"
    continue
  fi
  out=target/mutants/$crate
  mkdir -p "$out"
  status=0
  cargo mutants --no-shuffle -j 2 -p "$crate" --test-package "$tests" -o "$out" "${filter[@]}" "${skip[@]}" || status=$?
  # Exit 2: some mutants were missed; 3: some timed out (caught); anything else is a failure.
  if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
    echo "cargo mutants failed on $crate (exit $status)" >&2
    exit "$status"
  fi
  if [ ${#filter[@]} -eq 0 ]; then
    scope="all mutants" file=docs/testing/$crate.md
  else
    scope="${filter[*]}" file=${report:-$out/report.md}
  fi
  python3 scripts/mutants_report.py "$crate" "$out" "$scope" "$file" || unargued=1
done
exit "${unargued:-0}"
