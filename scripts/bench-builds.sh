#!/usr/bin/env bash
# The FMUs' step cost side by side with an earlier build of ours, in one run
# (docs/performance.md, "Against an earlier build"): a worktree of COMMIT (default
# c9a3e05, before the rig, the estimators and FMI 3.0) under target/bench-builds/, its
# two FMU libraries built in profile ship with this machine's toolchain, and the same for
# the work tree; each assembled as an unpacked FMU with its own golden
# modelDescription/<id>.xml. The C host (master/c-host/host.c, `host time`) records the
# closed loop once (nominal crane, the paper's law at its defaults, 1 ms) and replays
# each FMU's side of it (set inputs, fmi2DoStep, get outputs), the builds alternating in
# every round, median of the rounds; the plant also against the plain C RK4 floor
# (master/c-host/crane_rk4.c). Rows: the earlier build, the work tree at its defaults,
# the shipped (zig-linked, target/fmu) libraries, and the work tree with the deployable
# set on the controller and the rig set on the plant.
# Then the same replay counted under callgrind for each build (instructions per step,
# the deterministic view of the same comparison).
# Usage: scripts/bench-builds.sh [COMMIT] [ROUNDS]    (needs scripts/package.sh first)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

commit=${1:-c9a3e05}
rounds=${2:-9}
root=target/bench-builds
ids=(fmu_plant fmu_controller)
mkdir -p "$root"
master/c-host/build.sh

# assemble DIR LIBDIR XMLDIR: DIR/<id>/{modelDescription.xml,binaries/linux64/<id>.so}
assemble() {
  for id in "${ids[@]}"; do
    mkdir -p "$1/$id/binaries/linux64"
    cp "$3/$id.xml" "$1/$id/modelDescription.xml"
    cp "$2/lib$id.so" "$1/$id/binaries/linux64/$id.so"
  done
}

base=$root/worktree-$commit
if [ ! -d "$base" ]; then
  git worktree add --detach "$base" "$commit" >/dev/null
fi
echo "building $commit in $base" >&2
(cd "$base" && CARGO_TARGET_DIR="$PWD/target" cargo build --quiet --profile ship -p fmu-plant -p fmu-controller)
assemble "$root/old" "$base/target/ship" "$base/modelDescription"
echo "building the work tree natively" >&2
cargo build --quiet --profile ship -p fmu-plant -p fmu-controller
assemble "$root/new" target/ship modelDescription
rm -rf "$root/shipped"
for id in "${ids[@]}"; do
  mkdir -p "$root/shipped/$id"
  (cd "$root/shipped/$id" && unzip -q "../../../fmu/$id.fmu")
done

# The shipped parameter sets as host assignments (tests/python/instructions.py reads them).
sets=$(python3 - "$root/new" <<'EOF'
import sys
from pathlib import Path
sys.path.insert(0, "tests/python")
import instructions as i
sets = i.parameter_sets()
both = {**sets["deployable"], **sets["rig"]}
print(" ".join(i.assignments(Path(sys.argv[1]), both)))
EOF
)

echo
echo "## $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "old = $commit ($(git log -1 --format=%cs "$commit")), new = the work tree on $(git rev-parse --short HEAD)"
echo
# shellcheck disable=SC2086
target/c-host/host time --rounds "$rounds" -- "$commit" "$root/old" -- "work tree" "$root/new" \
  -- "shipped (zig)" "$root/shipped" -- "work tree, deployable + rig" "$root/new" $sets

need valgrind:valgrind
echo
echo "instructions per replayed step (callgrind, set inputs + doStep + get outputs):"
echo
echo "| build | plant | controller |"
echo "|---|---|---|"
for b in old new shipped; do
  row="| $b"
  for fmu in plant controller; do
    out=$(mktemp)
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" \
      target/c-host/host count cycle "$fmu" --steps 2000 "$root/$b" >/dev/null 2>&1
    row="$row | $(( $(awk '/^totals:/ {print $2}' "$out") / 2000 ))"
    rm -f "$out"
  done
  echo "$row |"
done
