#!/usr/bin/env bash
# Builds the modules of the source-code FMUs (docs/portability.md, "Source-code FMUs"):
# each FMU library (fmu_plant, fmu_controller and the test-only fmu_panic), the same
# crates as the shipped binaries, built for wasm32-unknown-unknown (profile `wasm`:
# `ship` with panic = "abort", so that a panic traps) and translated to C by wasm2c
# (Debian's wabt 1.0.32), into target/sources/module/<id>.c and <id>.h. The packer
# (`--sources DIR`) adds them to the FMU's sources/ with the runtime and the FMI shim
# (modelDescription/src/source_fmu/). Then the armv7 hard-float libraries from those
# sources, one per standard (each FMU's sources serve one standard), by zig cc against
# glibc 2.17's symbols (the pinned ziglang of .venv): target/sources/aarch32-linux/
# {fmi2,fmi3}/<id>.so, for the packer's `--binary aarch32-linux=…`.
#
# As for the other platforms (scripts/build-cross.sh), Rust's toolchain here has no std
# for wasm32 and rustup cannot fetch one: Debian's rustc-web builds it with cargo's
# -Zbuild-std (RUSTC_BOOTSTRAP=1), linked by LLVM's wasm-ld (Debian lld-14). The target
# directory is the cross builds' ($CROSS_TARGET_DIR, one per machine). Installs what is
# missing (rustc-web, rust-web-src, lld-14, wabt); a tool that cannot be had stops the
# script with its name.
# Usage: scripts/build-sources.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

CROSS=${CROSS_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/crane-fmu/cross}
OUT=target/sources/module
need rustc-web:/usr/bin/rustc rust-web-src:/usr/lib/rustlib/src/rust/library \
  lld-14:/usr/bin/wasm-ld-14 wabt:/usr/bin/wasm2c
echo "toolchain: $(/usr/bin/rustc --version) (Debian rustc-web), wasm2c $(wasm2c --version)" >&2

start=$SECONDS
target=wasm32-unknown-unknown
export RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=$CROSS
# The module's panic locations name the files they are in: the registry's crates under
# the builder's CARGO_HOME (std's dlmalloc) would put that path into the shipped C.
cargo_home=$(cd "${CARGO_HOME:-$HOME/.cargo}" && pwd -P)
export RUSTFLAGS="--remap-path-prefix=$cargo_home=/cargo --remap-path-prefix=$PWD=/crane-fmu"
# The workspace's crates always from this checkout (scripts/build-cross.sh says why).
cargo clean --quiet --target "$target" --profile wasm \
  -p crane -p fmi-export -p fmu-plant -p fmu-controller -p fmu-panic
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld-14 \
  cargo build --quiet -Zbuild-std=std,panic_abort --target "$target" --profile wasm \
  -p fmu-plant -p fmu-controller -p fmu-panic
mkdir -p "$OUT"
for id in fmu_plant fmu_controller fmu_panic; do
  wasm=$CROSS/$target/wasm/$id.wasm
  [ -f "$wasm" ] || { echo "build-sources: $wasm was not built" >&2; exit 1; }
  # The module's names, not the Rust symbols: smaller C, and no path in it.
  # Nothing of this machine's paths in what ships (checked: the remaps above).
  for path in "$cargo_home" "$PWD" "$HOME"; do
    if [ "${#path}" -gt 1 ] && grep -qaF "$path" "$wasm"; then
      echo "build-sources: $wasm names $path: the sources would depend on this machine" >&2
      exit 1
    fi
  done
  wasm2c --no-debug-names --module-name="$id" -o "$OUT/$id.c" "$wasm"
done
echo "built the source modules in $((SECONDS - start)) s: $OUT/<id>.c" >&2

start=$SECONDS
unset RUSTC RUSTC_BOOTSTRAP CARGO_TARGET_DIR RUSTFLAGS
PY=$(scripts/python-env.sh main)
arm=target/sources/aarch32-linux
rm -rf "$arm"
for id in fmu_plant fmu_controller fmu_panic; do
  for standard in fmi2 fmi3; do
    [ "$id" = fmu_panic ] && [ "$standard" = fmi3 ] && continue
    flag=()
    [ "$standard" = fmi3 ] && flag=(--fmi3)
    dir=$arm/$standard/$id
    cargo run --quiet --release -p "${id//_/-}" --features pack --bin "pack_${id#fmu_}" -- \
      "${flag[@]}" --write-sources "$OUT" "$dir/sources"
    # The files the FMU lists (modelDescription/src/source_fmu: compiled_files), the
    # FMI functions alone exported (their headers mark them visible).
    (cd "$dir/sources" && "$PY" -m ziglang cc -target arm-linux-gnueabihf.2.17 -mcpu=cortex_a7 \
      -std=c99 -O2 -g0 -fPIC -shared -fvisibility=hidden -I. -I"$OLDPWD/modelDescription/headers" \
      -o "../../$id.so" "$id.c" crane_rt.c "$standard.c" -lm) &
  done
done
wait
for id in fmu_plant fmu_controller fmu_panic; do
  for standard in fmi2 fmi3; do
    [ "$id" = fmu_panic ] && [ "$standard" = fmi3 ] && continue
    [ -f "$arm/$standard/$id.so" ] || { echo "build-sources: $arm/$standard/$id.so was not built" >&2; exit 1; }
  done
done
echo "built the armv7 libraries in $((SECONDS - start)) s: $arm/<fmi2|fmi3>/<id>.so" >&2
