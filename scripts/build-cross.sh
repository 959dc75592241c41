#!/usr/bin/env bash
# Builds the two FMU libraries and the test-only panic FMU for the platforms besides this
# machine's x86-64 Linux (docs/portability.md, "Platforms"), into
# $CROSS_TARGET_DIR/<Rust target>/ship/ (`scripts/build-cross.sh --path PLATFORM ID`
# prints a library's path). CROSS_TARGET_DIR is ~/.cache/crane-fmu/cross unless set: one
# per machine, shared by every checkout, so that each target's std (which rustup would
# have downloaded prebuilt) and the registry's crates are built once per machine, like
# the toolchain; the workspace's own crates are rebuilt for every checkout (cargo's
# fingerprints), and their bytes do not depend on the checkout (check-reproducible.sh).
#
#   x86_64-windows  x86_64-pc-windows-gnu, linked by MinGW-w64's gcc: <id>.dll
#   aarch64-linux   aarch64-unknown-linux-gnu, linked by cargo-zigbuild against glibc
#                   2.17's symbols: lib<id>.so
#   x86_64-darwin   x86_64-apple-darwin (macOS 10.12 and newer), by cargo-zigbuild:
#                   lib<id>.dylib
#   aarch64-darwin  aarch64-apple-darwin (macOS 11 and newer), by cargo-zigbuild
#
# Rust's toolchain here has no std for these targets and rustup cannot fetch one, so
# Debian's rustc-web (1.96; its std source is rust-web-src) builds std for each with
# cargo's -Zbuild-std (RUSTC_BOOTSTRAP=1, as Rust's own build does); the targets' std
# crates come from the crate registry. cargo-zigbuild and zig come pinned into .venv
# (scripts/python-env.sh). macOS is linked by LLVM's ld64.lld (Debian lld-14), which
# honours the exported-symbols list rustc writes for a cdylib (zig's Mach-O linker
# refuses that list and exports its own `__mh_dylib_header`, `___dso_handle` and
# compiler-rt's `___isOSVersionAtLeast`, which the packer refuses), against the
# libSystem.tbd stub zig carries (no Apple SDK here); the install name is
# @rpath/lib<id>.dylib; nothing is stripped after linking (rustc strips Mach-O with a
# `rust-objcopy` that rustc-web does not ship; the profile has no debug information to
# strip). rustc warns that `xcrun` is missing (no SDK): filtered. Installs what is
# missing (Debian: rustc-web, rust-web-src, gcc-mingw-w64-x86-64, lld-14); a tool that
# cannot be had stops the script with its name.
# Usage: scripts/build-cross.sh PLATFORM... | all      scripts/build-cross.sh --path PLATFORM ID
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

PLATFORMS=(x86_64-windows aarch64-linux x86_64-darwin aarch64-darwin)
CROSS=${CROSS_TARGET_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/crane-fmu/cross}

rust_target() {
  case "$1" in
    x86_64-windows) echo x86_64-pc-windows-gnu ;;
    aarch64-linux) echo aarch64-unknown-linux-gnu ;;
    x86_64-darwin) echo x86_64-apple-darwin ;;
    aarch64-darwin) echo aarch64-apple-darwin ;;
    *) echo "build-cross: unknown platform $1 (the platforms: ${PLATFORMS[*]})" >&2; return 1 ;;
  esac
}

library_path() {
  local dir
  dir=$CROSS/$(rust_target "$1")/ship
  case "$1" in
    x86_64-windows) echo "$dir/$2.dll" ;;
    aarch64-linux) echo "$dir/lib$2.so" ;;
    *) echo "$dir/lib$2.dylib" ;;
  esac
}

if [ "${1:-}" = --path ]; then
  [ $# -eq 3 ] || { echo "usage: scripts/build-cross.sh --path PLATFORM ID" >&2; exit 2; }
  library_path "$2" "$3"
  exit 0
fi
[ $# -gt 0 ] || { echo "usage: scripts/build-cross.sh PLATFORM... | all (${PLATFORMS[*]})" >&2; exit 2; }
wanted=("$@")
[ "$1" = all ] && wanted=("${PLATFORMS[@]}")
for platform in "${wanted[@]}"; do rust_target "$platform" >/dev/null; done

tools=(rustc-web:/usr/bin/rustc rust-web-src:/usr/lib/rustlib/src/rust/library)
[[ " ${wanted[*]} " == *" x86_64-windows "* ]] && tools+=(gcc-mingw-w64-x86-64:x86_64-w64-mingw32-gcc)
[[ " ${wanted[*]} " == *"-darwin "* ]] && tools+=(lld-14:ld64.lld-14)
need "${tools[@]}"
echo "toolchain: $(/usr/bin/rustc --version) (Debian rustc-web)" >&2

packages=(-p fmu-plant -p fmu-controller -p fmu-panic)
mkdir -p "$CROSS"
export RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=$CROSS
# The workspace's crates always from this checkout: cargo's freshness check compares
# mtimes, and another checkout's newer build would otherwise pass for this one's.
workspace=(-p crane -p fmi-export -p fmu-plant -p fmu-controller -p fmu-panic)
for platform in "${wanted[@]}"; do
  target=$(rust_target "$platform")
  start=$SECONDS
  cargo clean --quiet --target "$target" --profile ship "${workspace[@]}"
  case "$platform" in
    x86_64-windows)
      CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        cargo build --quiet -Zbuild-std=std,panic_unwind --target "$target" \
        --profile ship "${packages[@]}"
      ;;
    aarch64-linux)
      PY=$(scripts/python-env.sh main)
      PATH="$(dirname "$PY"):$PATH" cargo zigbuild --quiet -Zbuild-std=std,panic_unwind \
        --target "$target.2.17" --profile ship "${packages[@]}"
      ;;
    x86_64-darwin | aarch64-darwin)
      # LLVM's ld64.lld (it honours the exported-symbols list rustc writes; zig's Mach-O
      # linker refuses it and exports its own symbols) against zig's libSystem.tbd,
      # under the names rustc asks for (libm, libc, … are libSystem on macOS).
      PY=$(scripts/python-env.sh main)
      zig_darwin=$("$PY" -c 'import ziglang, pathlib; print(pathlib.Path(ziglang.__file__).parent / "lib/libc/darwin")')
      libs=$CROSS/darwin-libs
      mkdir -p "$libs"
      for l in System m c pthread dl iconv resolv; do ln -sf "$zig_darwin/libSystem.tbd" "$libs/lib$l.tbd"; done
      printf '#!/bin/sh\nexec ld64.lld-14 -L %s "$@"\n' "$libs" > "$libs/ld64"
      chmod +x "$libs/ld64"
      deployment=11.0
      [ "$platform" = x86_64-darwin ] && deployment=10.12
      upper=$(tr 'a-z-' 'A-Z_' <<<"$target")
      env MACOSX_DEPLOYMENT_TARGET=$deployment CARGO_PROFILE_SHIP_STRIP=false \
        "CARGO_TARGET_${upper}_LINKER=$libs/ld64" \
        "CARGO_TARGET_${upper}_RUSTFLAGS=-Zunstable-options -Clinker-flavor=darwin -Zosx-rpath-install-name" \
        cargo build --quiet -Zbuild-std=std,panic_unwind --target "$target" \
        --profile ship "${packages[@]}" 2> >(grep -v -e xcrun -e 'the SDK is needed' -e 'DEVELOPER_DIR' -e '^ *|$' -e '^ *=' -e '^$' >&2)
      ;;
  esac
  for id in fmu_plant fmu_controller fmu_panic; do
    [ -f "$(library_path "$platform" "$id")" ] ||
      { echo "build-cross: $(library_path "$platform" "$id") was not built" >&2; exit 1; }
  done
  echo "built $platform ($target) in $((SECONDS - start)) s: $(library_path "$platform" '<id>')" >&2
done
