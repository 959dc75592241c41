#!/usr/bin/env bash
# Builds both FMUs (profile `ship`: release with fat LTO) as portable Linux libraries and
# packs them: target/fmu/fmu_plant.fmu and target/fmu/fmu_controller.fmu (FMI 2.0), and
# target/fmu/fmi3/fmu_plant.fmu and target/fmu/fmi3/fmu_controller.fmu (FMI 3.0; the same
# library, which exports both standards' functions; the plant's FMUs of both standards
# carry Model Exchange beside Co-Simulation)
# (modelDescription.xml, model.png, binaries/linux64/<id>.so, documentation/index.html with
# the model's equations, the closed loop, the variables and the reproduction, generated
# from the same tables; modelDescription/src/page/), and the
# closed loop target/fmu/crane.ssp (with the variant Deployable.ssd). Packing twice gives byte-identical files. Also packs
# the test-only target/fmu-test/fmu_panic.fmu (panics on demand; never shipped).
#
# Portable: cargo-zigbuild links against glibc 2.17 (target x86_64-unknown-linux-gnu.2.17;
# ziglang and cargo-zigbuild come pinned from PyPI into .venv), so the libraries load on
# every x86-64 Linux since CentOS 7 (docs/portability.md). The packer reads each
# library's ELF and refuses one that needs a newer glibc or anything beyond the C runtime.
# Nothing here needs the fmi importer, bindgen or libclang.
#
# --native links with this machine's own toolchain into target/fmu-native/ instead (needs
# this host's glibc; scripts/bench.sh compares its speed with the portable build).
# Usage: scripts/package.sh [--native]
set -euo pipefail
cd "$(dirname "$0")/.."

flavour=${1:-portable}
ids=(fmu_plant fmu_controller fmu_panic)
packages=(-p fmu-plant -p fmu-controller -p fmu-panic)
case "$flavour" in
  portable)
    PY=$(scripts/python-env.sh main)
    PATH="$(dirname "$PY"):$PATH" cargo zigbuild --profile ship \
      --target x86_64-unknown-linux-gnu.2.17 "${packages[@]}"
    built=${CARGO_TARGET_DIR:-target}/x86_64-unknown-linux-gnu/ship fmu=target/fmu test=target/fmu-test floor=()
    ;;
  --native)
    cargo build --profile ship "${packages[@]}"
    built=${CARGO_TARGET_DIR:-target}/ship fmu=target/fmu-native test=target/fmu-native floor=(--any-glibc)
    ;;
  *) echo "usage: scripts/package.sh [--native]" >&2; exit 2 ;;
esac

mkdir -p "$fmu" "$test"
for id in "${ids[@]}"; do
  dir=$fmu
  [ "$id" = fmu_panic ] && dir=$test
  # The packing binary of each model crate (feature `pack`): its table, quick-xml, zip.
  cargo run --quiet --release -p "${id//_/-}" --features pack --bin "pack_${id#fmu_}" -- \
    "${floor[@]}" "$built/lib${id}.so" "$dir/${id}.fmu"
  echo "packed $dir/${id}.fmu"
  if [ "$id" != fmu_panic ]; then
    mkdir -p "$dir/fmi3"
    cargo run --quiet --release -p "${id//_/-}" --features pack --bin "pack_${id#fmu_}" -- \
      --fmi3 "${floor[@]}" "$built/lib${id}.so" "$dir/fmi3/${id}.fmu"
    echo "packed $dir/fmi3/${id}.fmu"
  fi
done
if [ "$flavour" = portable ]; then
  # The closed loop as an SSP (fmpy's simulate_ssp runs it, a Jacobi master): the paper's
  # loop SystemStructure.ssd and the variant Deployable.ssd, which binds the deployable
  # controller and the deployment study's rig (the .ssv parameter sets, under resources/).
  cargo run --quiet --release -p model-description --bin pack_ssp -- target/fmu/crane.ssp \
    modelDescription/SystemStructure.ssd modelDescription/Deployable.ssd \
    target/fmu/fmu_plant.fmu target/fmu/fmu_controller.fmu \
    modelDescription/deployable.ssv modelDescription/rig.ssv
  echo "packed target/fmu/crane.ssp"
fi
