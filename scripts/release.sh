#!/usr/bin/env bash
# A release in dist/ (or DIR): both FMUs in both standards, each carrying six binaries —
# this machine's x86-64 Linux library (glibc 2.17, scripts/package.sh), those of
# scripts/build-cross.sh: Windows x64, aarch64 Linux (glibc 2.17), macOS x86-64 and
# arm64, and armv7 Linux (binaries/aarch32-linux, glibc 2.17) built from the FMU's own
# sources — and those sources (sources/, scripts/build-sources.sh: a source-code FMU),
# every binary checked by the packer (model_description::binary: format and
# architecture of its folder, exactly the standards' exported functions, system
# libraries only); the closed loop crane.ssp around them; an SBOM per FMU library
# (CycloneDX JSON, by cargo-cyclonedx, pinned, installed once per machine into
# ~/.cache/crane-fmu/tools, like the cross toolchain); and
# SHA256SUMS over everything.
# Usage: scripts/release.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

dist=${1:-dist}
others=(x86_64-windows aarch64-linux x86_64-darwin aarch64-darwin)
scripts/package.sh
scripts/build-cross.sh "${others[@]}"
scripts/build-sources.sh
linux=target/x86_64-unknown-linux-gnu/ship
rm -rf "$dist"
mkdir -p "$dist/fmi3" "$dist/sbom"
for id in fmu_plant fmu_controller; do
  crate=${id//_/-}
  binaries=()
  for platform in "${others[@]}"; do
    binaries+=(--binary "$platform=$(scripts/build-cross.sh --path "$platform" "$id")")
  done
  for standard in fmi2 fmi3; do
    flag=() dir=$dist
    [ "$standard" = fmi3 ] && flag=(--fmi3) dir=$dist/fmi3
    cargo run --quiet --release -p "$crate" --features pack --bin "pack_${id#fmu_}" -- \
      "${flag[@]}" "${binaries[@]}" --sources target/sources/module \
      --binary "aarch32-linux=target/sources/aarch32-linux/$standard/$id.so" \
      "$linux/lib$id.so" "$dir/$id.fmu"
    echo "packed $dir/$id.fmu (x86_64-linux ${others[*]} aarch32-linux, and sources/)"
  done
done
cargo run --quiet --release -p model-description --bin pack_ssp -- "$dist/crane.ssp" \
  modelDescription/SystemStructure.ssd modelDescription/Deployable.ssd \
  "$dist/fmu_plant.fmu" "$dist/fmu_controller.fmu" \
  modelDescription/deployable.ssv modelDescription/rig.ssv
echo "packed $dist/crane.ssp"

# What is linked into each library: the FMU crate's normal dependencies (the same on
# every target: none is target-specific), as CycloneDX.
tools=${XDG_CACHE_HOME:-$HOME/.cache}/crane-fmu/tools
cdx=$tools/bin/cargo-cyclonedx
if [ ! -x "$cdx" ]; then
  echo "installing cargo-cyclonedx 0.5.10 into $tools" >&2
  cargo install --quiet --locked --version 0.5.10 --root "$tools" cargo-cyclonedx
fi
for crate in fmu-plant fmu-controller; do
  # It writes one file per workspace member; the crate's own is its library's.
  "$cdx" cyclonedx --quiet --manifest-path "$crate/Cargo.toml" --format json \
    --override-filename "$crate.cdx"
  mv "$crate/$crate.cdx.json" "$dist/sbom/"
  find . -name "$crate.cdx.json" -not -path "./target/*" -not -path "./$dist/*" -delete
done
(cd "$dist" && find . -type f ! -name SHA256SUMS | sort | sed 's#^\./##' | xargs sha256sum > SHA256SUMS)
echo "wrote $dist/SHA256SUMS:"
cat "$dist/SHA256SUMS"
