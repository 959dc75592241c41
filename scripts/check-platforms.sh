#!/usr/bin/env bash
# The FMUs of other platforms run here under their own loaders, against this machine's
# (docs/portability.md, "Platforms"):
#
#   x86_64-windows  under wine 8, a C host built for Windows by MinGW-w64's gcc
#   aarch64-linux   under qemu-aarch64 (user mode) with Debian's arm64 C runtime
#                   (libc6-arm64-cross), a C host built for aarch64 by zig cc
#
# For each: builds both FMU libraries and the test-only panic FMU for the platform
# (scripts/build-cross.sh), the C host master/c-host/host.c for it, and compares with the
# same host on this machine's shipped libraries (tests/python/platform_runs.py): the 16
# closed loops bit for bit, FMU states serialized on one platform continued on the other
# both ways, and the panic FMU's error with the host alive.
#
# Wine 8 lacks bcryptprimitives.dll (ProcessPrng, Windows 10+, which Rust's std imports):
# master/c-host/wine/bcryptprimitives.c is a test-only stand-in put beside the host's .exe,
# never packed or shipped.
#
# Installs what is missing (Debian: wine64, qemu-user-static, libc6-arm64-cross, and what
# scripts/build-cross.sh needs); a tool that cannot be had stops the script with its
# name, never a skip. Needs target/fmu and target/fmu-test (scripts/package.sh). Writes
# target/platforms/<platform>/.
# Usage: scripts/check-platforms.sh [x86_64-windows] [aarch64-linux]   (none: both)
set -euo pipefail
cd "$(dirname "$0")/.."

wanted=("$@")
[ $# -eq 0 ] && wanted=(x86_64-windows aarch64-linux)
source scripts/lib.sh
tools=()
for platform in "${wanted[@]}"; do
  case "$platform" in
    x86_64-windows) tools+=(wine64:/usr/lib/wine/wine64) ;;
    aarch64-linux)
      tools+=(qemu-user-static:qemu-aarch64-static
        libc6-arm64-cross:/usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1) ;;
    *) echo "check-platforms: cannot run $platform here (x86_64-windows, aarch64-linux)" >&2; exit 2 ;;
  esac
done
need "${tools[@]}"
scripts/build-cross.sh "${wanted[@]}"
master/c-host/build.sh
PY=$(scripts/python-env.sh main)

for platform in "${wanted[@]}"; do
  out=target/platforms/$platform
  rm -rf "$out"
  mkdir -p "$out/other" "$out/linux" "$out/states"
  folder=$platform suffix=.so
  [ "$platform" = x86_64-windows ] && folder=win64 suffix=.dll
  for id in fmu_plant fmu_controller fmu_panic; do
    fmu=target/fmu/$id.fmu
    [ "$id" = fmu_panic ] && fmu=target/fmu-test/$id.fmu
    [ -f "$fmu" ] || { echo "check-platforms: $fmu is missing: run scripts/package.sh" >&2; exit 1; }
    mkdir -p "$out/linux/$id" "$out/other/$id/binaries/$folder"
    unzip -q "$fmu" -d "$out/linux/$id"
    cp "$out/linux/$id/modelDescription.xml" "$out/other/$id/"
    cp "$(scripts/build-cross.sh --path "$platform" "$id")" "$out/other/$id/binaries/$folder/$id$suffix"
  done
  case "$platform" in
    x86_64-windows)
      x86_64-w64-mingw32-gcc -O2 -Wall -Wextra -Werror -ImodelDescription/headers -static \
        -o "$out/host.exe" master/c-host/host.c
      x86_64-w64-mingw32-gcc -O2 -shared -o "$out/bcryptprimitives.dll" \
        master/c-host/wine/bcryptprimitives.c -ladvapi32
      name="Windows x64 (wine)"
      host="env WINEPREFIX=$PWD/$out/wineprefix WINEDEBUG=-all /usr/lib/wine/wine64 $out/host.exe"
      ;;
    aarch64-linux)
      # No fused multiply-adds where the C compiler may contract (clang's default).
      "$PY" -m ziglang cc -target aarch64-linux-gnu.2.17 -O2 -ffp-contract=off -Wall -Wextra \
        -Werror -ImodelDescription/headers -o "$out/host" master/c-host/host.c -ldl -lm
      name="aarch64 Linux (qemu-aarch64)"
      host="qemu-aarch64-static -L /usr/aarch64-linux-gnu $out/host"
      ;;
  esac
  "$PY" tests/python/platform_runs.py "$name" target/c-host/host "$out/linux" \
    "$host" "$out/other" "$out/states"
done
