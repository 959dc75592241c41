#!/usr/bin/env bash
# Each new FMU and interface alone for 20 s in fmi-sim, rust-fmi's simulator: FMI 3.0
# Co-Simulation of both FMUs (1 ms steps), FMI 3.0 and FMI 2.0 Model Exchange of the
# plant (its forward Euler, 0.1 ms), from the free swing theta0 = 0.1 rad. Each run must
# exit 0 and write 20,001 rows up to t = 20 s with every value finite.
#
# Installs fmi-sim (pinned, from the crate registry) into target/tools when it is not
# there: a build of about 400 crates (arrow among them) that took 40 min here beside other
# builds, which is why scripts/test.sh does not run this script. Needs the packed FMUs
# (scripts/package.sh).
# Usage: scripts/check-fmi-sim.sh
set -euo pipefail
cd "$(dirname "$0")/.."
version=0.7.0
sim=target/tools/bin/fmi-sim
# (fmi-sim prints its version as an "error" and exits 1.)
if ! { "$sim" --version 2>&1 || true; } | grep -q "fmi-sim $version"; then
  cargo install --quiet --locked fmi-sim --version "$version" --root target/tools
fi
out=target/fmi-sim
mkdir -p "$out"
status=0
run() {
  local name=$1 fmu=$2; shift 2
  local csv=$out/$name.csv
  if ! "$sim" --model "$fmu" -o "$csv" "$@" -s 0 -f 20 >"$out/$name.log" 2>&1; then
    echo "FAIL $name: fmi-sim failed, see $out/$name.log"; status=1; return
  fi
  python3 - "$csv" "$name" <<'PY' || status=1
import csv, math, sys
path, name = sys.argv[1], sys.argv[2]
rows = list(csv.reader(open(path)))
values = [[float(v) for v in r] for r in rows[1:]]
finite = all(math.isfinite(v) for r in values for v in r)
ok = len(values) == 20001 and abs(values[-1][0] - 20.0) < 1e-9 and finite
print(f"{'ok  ' if ok else 'FAIL'} {name}: {len(values)} rows to t = {values[-1][0]} s, "
      f"{len(rows[0]) - 1} outputs, all finite: {finite}; last: "
      + ", ".join(f"{n} = {v:.6g}" for n, v in zip(rows[0][1:4], values[-1][1:4])))
sys.exit(0 if ok else 1)
PY
}
run fmi3-plant-cs target/fmu/fmi3/fmu_plant.fmu co-simulation --step 0.001 --init-values theta0=0.1
run fmi3-controller-cs target/fmu/fmi3/fmu_controller.fmu co-simulation --step 0.001
run fmi3-plant-me target/fmu/fmi3/fmu_plant.fmu model-exchange --step 0.0001 --init-values theta0=0.1
run fmi2-plant-me target/fmu/fmu_plant.fmu model-exchange --step 0.0001 --init-values theta0=0.1
exit $status
