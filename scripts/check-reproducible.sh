#!/usr/bin/env bash
# The packages do not depend on where the checkout is: clones HEAD into a second path
# (target/reproducible/checkout, its own target directory, the same venv), packs there
# with scripts/package.sh, and compares every .fmu and the .ssp with this checkout's
# target/fmu, byte for byte (docs/portability.md, "Reproducible from any path"). In
# scripts/test.sh. Needs scripts/package.sh run here first.
# Usage: scripts/check-reproducible.sh
set -euo pipefail
cd "$(dirname "$0")/.."

other=target/reproducible/checkout
rm -rf "$other"
mkdir -p target/reproducible
git clone --quiet --no-local . "$other"
git -C "$other" checkout --quiet --detach "$(git rev-parse HEAD)"
if ! git diff --quiet HEAD; then
  echo "check-reproducible: uncommitted changes here are not in the clone; commit first" >&2
  exit 1
fi
# The same pinned venv (scripts/python-env.sh checks its requirements' digest).
ln -s "$PWD/.venv" "$other/.venv"
# Its own target directory, one per machine outside both checkouts, so that the
# registry's crates are built once (the workspace's are rebuilt from this path).
# The workspace's crates cleaned first: built from this path, never taken from another
# checkout's build that cargo's mtime check would let pass.
export CARGO_TARGET_DIR=${XDG_CACHE_HOME:-$HOME/.cache}/crane-fmu/reproducible-target
(cd "$other" &&
  cargo clean --quiet --target x86_64-unknown-linux-gnu --profile ship -p crane -p fmi-export \
    -p fmu-plant -p fmu-controller -p fmu-panic &&
  cargo clean --quiet --release -p model-description -p fmu-plant -p fmu-controller -p fmu-panic -p crane -p studies \
    -p fmi-export &&
  scripts/package.sh >/dev/null)
unset CARGO_TARGET_DIR
failed=0
for f in fmu_plant.fmu fmu_controller.fmu fmi3/fmu_plant.fmu fmi3/fmu_controller.fmu crane.ssp; do
  if cmp -s "target/fmu/$f" "$other/target/fmu/$f"; then
    echo "ok   $f: the same $(stat -c %s "target/fmu/$f") bytes from $PWD and from $other"
  else
    echo "FAIL $f differs between $PWD and $other: $(cmp "target/fmu/$f" "$other/target/fmu/$f" | head -1)"
    failed=$((failed + 1))
  fi
done
echo "reproducible packages: $((5 - failed)) passed, $failed failed"
[ "$failed" -eq 0 ]
