#!/usr/bin/env bash
# Mutation testing with cargo-mutants (pinned below; installed from the crate registry
# if missing): every mutant cargo-mutants makes in crane/, studies/ (the paper's
# experiments), fmi-export/, fmu-plant/ and fmu-controller/ (.cargo/mutants.toml says
# which files), each judged by the tests that run in-process on the mutated code:
#   crane          crane's own tests, the studies' (studies/tests/closed_loop.rs,
#                  no_alloc.rs) and the model crates' (FMU states of every law, through
#                  crane's Persist), without the snapshots of docs/reproduction.md and
#                  docs/deployment/map.csv, which only say that something changed;
#   studies        its own tests, without those snapshots;
#   fmi-export    fmi-export's tests and the model crates' (FMU states through the C
#                  entry points in-process, golden XML, allocations);
#   fmu-plant,     their own tests and fmi-export's.
#   fmu-controller
# The black-box suites of tests/ load target/fmu/*.fmu, which a mutant never reaches
# (they refuse stale FMUs), so they are not the judge here. Writes
# target/mutants/<crate>/mutants.out, and the report (scripts/mutants_report.py: the
# score, every missed mutant with its argument from docs/testing/equivalent.txt or NOT
# ARGUED): for a run of all mutants docs/testing/<crate>.md with the outcome of each,
# docs/testing/<crate>.mutants.tsv (a committed tree only); for a filtered run
# target/mutants/<crate>/report.md unless --report names a file. Exits 1 if a missed
# mutant is not argued. All four crates take about three hours on 2 cores.
# --since-report keeps a crate's report current without that: it runs --in-diff on
# everything the crate's src changed since the commit of docs/testing/<crate>.mutants.tsv
# (git diff -U0), and merges: each mutant on a changed line takes its new outcome, every
# other its outcome there (scripts/mutants_report.py merge); a mutant it cannot place is
# an error.
# --part K/N runs a run of all mutants in N sittings (crane's three hours do not fit in
# one): the K-th (0-based) of N consecutive slices, on a committed tree, its outcomes in
# docs/testing/<crate>.parts/K-of-N.tsv (commit them); when all N are there, run on
# commits with the crate's src of HEAD, they become the crate's report and outcome list
# as a run of all mutants would (scripts/mutants_report.py parts) and the parts go;
# until then it says which are left.
# Before the mutants of a crate, its judge runs once on the unmutated tree and must pass:
# cargo-mutants' own baseline tests only the mutated package, so a model crate's test that
# failed or did not build would make every mutant caught or unviable. The judges need
# libclang-dev (the fmi importer's bindgen) and libxml2-utils' xmllint (the golden XML's
# schema check), installed from Debian if missing.
# Usage: scripts/mutants.sh [--list] [--re REGEX] [--in-diff FILE] [--shard K/N]
#                           [--report FILE] [--since-report] [--part K/N] [crate ...]
#   (default: all four crates; --re: only the mutants whose name matches, e.g. to re-judge
#   a run's missed ones; --in-diff: only those on the lines a diff changes, e.g. new code;
#   --shard K/N: the K-th of N interleaved parts, a sample)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

version=27.1.0
if ! cargo mutants --version 2>/dev/null | grep -qx "cargo-mutants $version"; then
  cargo install --locked cargo-mutants --version "$version"
fi
list=() filter=() report= since=false part=
while [ $# -gt 0 ]; do
  case "$1" in
    --list) list=(--list); shift ;;
    --since-report) since=true; shift ;;
    --re|--in-diff|--shard) filter+=("$1" "$2"); shift 2 ;;
    --report) report=$2; shift 2 ;;
    --part) part=$2; shift 2 ;;
    *) break ;;
  esac
done
crates=("$@")
# The commit the mutants are made from (the working tree's changes, if any, come along).
MUTANTS_COMMIT="$(git rev-parse HEAD)$(git diff --quiet HEAD || echo ' + uncommitted changes')"
export MUTANTS_COMMIT
[ ${#crates[@]} -gt 0 ] || crates=(crane studies fmi-export fmu-plant fmu-controller)
# A merged report states HEAD's commit: the tree must be HEAD's (checked once: the reports
# it writes change the tree).
if { $since || [ -n "$part" ]; } && ! git diff --quiet HEAD; then
  echo "--since-report and --part need a committed tree: commit first" >&2
  exit 2
fi
if [ -n "$part" ] && ! [[ $part =~ ^[0-9]+/[0-9]+$ && ${part%/*} -lt ${part#*/} ]]; then
  echo "--part K/N: K from 0 to N-1, not $part" >&2
  exit 2
fi

# Compares the shipped target/fmu with a fresh packing: a mutant's scratch tree has no build.
shipped=(-- -- --skip packing_twice_gives_the_bytes_of_the_shipped_fmu)
for crate in "${crates[@]}"; do
  case "$crate" in
    crane) tests=crane,studies,fmu-plant,fmu-controller
      skip=(-- -- --skip committed_reproduction_is_current --skip the_committed_map_holds_what_the_study_measures_now
        --skip packing_twice_gives_the_bytes_of_the_shipped_fmu) ;;
    studies) tests=studies
      skip=(-- -- --skip committed_reproduction_is_current --skip the_committed_map_holds_what_the_study_measures_now) ;;
    fmi-export) tests=fmi-export,fmu-plant,fmu-controller skip=("${shipped[@]}") ;;
    fmu-plant|fmu-controller) tests=$crate,fmi-export skip=("${shipped[@]}") ;;
    *) echo "unknown crate $crate: crane, studies, fmi-export, fmu-plant, fmu-controller" >&2; exit 2 ;;
  esac
  if [ ${#list[@]} -gt 0 ]; then
    echo "$crate: $(cargo mutants --list -p "$crate" "${filter[@]}" | wc -l) mutants"
    continue
  fi
  out=target/mutants/$crate
  need libclang-dev libxml2-utils:xmllint
  mkdir -p target/mutants
  IFS=, read -ra judges <<< "$tests"
  if ! cargo test "${judges[@]/#/--package=}" "${skip[@]:1}" > "$out-judge.log" 2>&1; then
    echo "$crate's judge ($tests) fails on the unmutated tree, so no mutant could be judged:" \
      "see $out-judge.log" >&2
    exit 2
  fi
  if $since; then
    base=docs/testing/$crate.mutants.tsv
    [ -f "$base" ] || { echo "$base is missing: run scripts/mutants.sh $crate (all mutants) first" >&2; exit 2; }
    from=$(head -1 "$base" | sed 's/^# commit //')
    out=target/mutants/$crate-since
    rm -rf "$out" && mkdir -p "$out"
    git diff -U0 "$from" HEAD -- "$crate/src" > "$out/changes.diff"
    cargo mutants --list -p "$crate" > "$out/list.txt"
    if [ -s "$out/changes.diff" ]; then
      status=0
      cargo mutants --no-shuffle -j 2 -p "$crate" --test-package "$tests" -o "$out" \
        --in-diff "$out/changes.diff" "${skip[@]}" || status=$?
      if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
        echo "cargo mutants failed on $crate (exit $status)" >&2
        exit "$status"
      fi
    fi
    status=0
    python3 scripts/mutants_report.py merge "$crate" "$base" "$out/changes.diff" "$out" \
      "$out/list.txt" "docs/testing/$crate.md" "$base" || status=$?
    [ "$status" -le 1 ] || exit "$status"
    # A missed mutant on an unchanged line kept its old outcome: a new test may kill it.
    missed=$(python3 scripts/mutants_report.py missed "$base")
    if [ -n "$missed" ]; then
      status=0
      cargo mutants --no-shuffle -j 2 -p "$crate" --test-package "$tests" -o "$out-again" \
        --re "$missed" "${skip[@]}" || status=$?
      if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
        echo "cargo mutants failed on $crate (exit $status)" >&2
        exit "$status"
      fi
      python3 scripts/mutants_report.py rejudge "$crate" "$base" "$out-again" \
        "docs/testing/$crate.md" "$from" || unargued=1
    elif [ "$status" -ne 0 ]; then
      unargued=1
    fi
    continue
  fi
  if [ -n "$part" ]; then
    parts=docs/testing/$crate.parts
    out=target/mutants/$crate-part
    rm -rf "$out" && mkdir -p "$out"
    status=0
    cargo mutants --no-shuffle -j 2 -p "$crate" --test-package "$tests" -o "$out" \
      --shard "$part" --sharding slice "${skip[@]}" || status=$?
    if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
      echo "cargo mutants failed on $crate (exit $status)" >&2
      exit "$status"
    fi
    python3 scripts/mutants_report.py part "$out" "$parts/${part%/*}-of-${part#*/}.tsv"
    cargo mutants --list -p "$crate" > "$out/list.txt"
    status=0
    python3 scripts/mutants_report.py parts "$crate" "$parts" "$out/list.txt" \
      "docs/testing/$crate.md" "docs/testing/$crate.mutants.tsv" || status=$?
    case $status in
      0) rm -r "$parts" ;;
      1) rm -r "$parts"; unargued=1 ;;
      3) ;;
      *) exit "$status" ;;
    esac
    continue
  fi
  mkdir -p "$out"
  status=0
  cargo mutants --no-shuffle -j 2 -p "$crate" --test-package "$tests" -o "$out" "${filter[@]}" "${skip[@]}" || status=$?
  # Exit 2: some mutants were missed; 3: some timed out (caught); anything else is a failure.
  if [ "$status" -ne 0 ] && [ "$status" -ne 2 ] && [ "$status" -ne 3 ]; then
    echo "cargo mutants failed on $crate (exit $status)" >&2
    exit "$status"
  fi
  if [ ${#filter[@]} -eq 0 ]; then
    python3 scripts/mutants_report.py run "$crate" "$out" "all mutants" "docs/testing/$crate.md" \
      "docs/testing/$crate.mutants.tsv" || unargued=1
  else
    python3 scripts/mutants_report.py run "$crate" "$out" "${filter[*]}" \
      "${report:-$out/report.md}" || unargued=1
  fi
done
exit "${unargued:-0}"
