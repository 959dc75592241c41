#!/usr/bin/env bash
# Builds both FMUs (profile `ship`: release with fat LTO) and packs them: target/fmu/fmu_plant.fmu and
# target/fmu/fmu_controller.fmu (modelDescription.xml, binaries/linux64/<id>.so,
# documentation/index.html). Packing twice gives byte-identical files. Also packs the
# test-only target/fmu-test/fmu_panic.fmu (panics on demand; never shipped).
# Usage: scripts/package.sh
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --profile ship -p fmu-plant -p fmu-controller -p fmu-panic
mkdir -p target/fmu target/fmu-test
for triple in fmu_plant:pack_plant:fmu fmu_controller:pack_controller:fmu fmu_panic:pack_panic:fmu-test; do
  IFS=: read -r id example dir <<<"$triple"
  so="target/ship/lib${id}.so"
  # The .so must need nothing beyond the C runtime.
  extra=$(ldd "$so" | awk '{print $1}' | grep -vE '^(linux-vdso\.so\.1|libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|/lib64/ld-linux-x86-64\.so\.2)$' || true)
  if [ -n "$extra" ]; then
    echo "error: $so depends on: $extra" >&2
    exit 1
  fi
  cargo run --quiet --release -p "${id//_/-}" --example "$example" -- "$so" "target/${dir}/${id}.fmu"
  echo "packed target/${dir}/${id}.fmu"
done
# The closed loop as an SSP (fmpy's simulate_ssp runs it, a Jacobi master).
cargo run --quiet --release -p model-description --example pack_ssp -- \
  modelDescription/SystemStructure.ssd target/fmu/crane.ssp target/fmu/fmu_plant.fmu target/fmu/fmu_controller.fmu
echo "packed target/fmu/crane.ssp"
