#!/usr/bin/env bash
# The FMUs on Windows x64, run here under wine (docs/portability.md, "Windows"): builds
# both FMU libraries and the test-only panic FMU for x86_64-pc-windows-gnu, linked by
# MinGW-w64's gcc, with Debian's rustc-web (its std source, rust-web-src, lets cargo's
# -Zbuild-std build std for the target: RUSTC_BOOTSTRAP=1, as Rust's own build does; the
# target's std crates come from the crate registry), then runs a C host built for Windows
# (tests/c-host/host.c, x86_64-w64-mingw32-gcc) under wine against the same host on this
# machine's shipped libraries (tests/python/platform_runs.py): the 16 closed loops bit for
# bit, FMU states serialized on one platform continued on the other both ways, and the
# panic FMU's error with the host alive.
#
# Wine 8 lacks bcryptprimitives.dll (ProcessPrng, Windows 10+, which Rust's std imports):
# tests/c-host/wine/bcryptprimitives.c is a test-only stand-in put beside the host's .exe,
# never packed or shipped.
#
# The libraries come from scripts/build-windows.sh, which installs what is missing
# (Debian: rustc-web, rust-web-src, gcc-mingw-w64-x86-64, wine64); a tool that cannot be
# had stops the script with its name, never a skip.
# Needs target/fmu and target/fmu-test (scripts/package.sh). Writes target/windows/.
# Usage: scripts/check-windows.sh
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/build-windows.sh --wine
[ -x /usr/lib/wine/wine64 ] || { echo "check-windows: wine64 is missing" >&2; exit 1; }
out=target/windows
built=target/cross/x86_64-pc-windows-gnu/ship

rm -rf "$out"
mkdir -p "$out/win" "$out/linux" "$out/states"
for id in fmu_plant fmu_controller fmu_panic; do
  fmu=target/fmu/$id.fmu
  [ "$id" = fmu_panic ] && fmu=target/fmu-test/$id.fmu
  [ -f "$fmu" ] || { echo "check-windows: $fmu is missing: run scripts/package.sh" >&2; exit 1; }
  (mkdir -p "$out/linux/$id" && cd "$out/linux/$id" && unzip -q "../../../../$fmu")
  mkdir -p "$out/win/$id/binaries/win64"
  cp "$out/linux/$id/modelDescription.xml" "$out/win/$id/"
  cp "$built/$id.dll" "$out/win/$id/binaries/win64/"
done

tests/c-host/build.sh
x86_64-w64-mingw32-gcc -O2 -Wall -Wextra -Werror -ImodelDescription/headers -static \
  -o "$out/host.exe" tests/c-host/host.c
x86_64-w64-mingw32-gcc -O2 -shared -o "$out/bcryptprimitives.dll" \
  tests/c-host/wine/bcryptprimitives.c -ladvapi32

export WINEPREFIX="$PWD/$out/wineprefix" WINEDEBUG=-all
PY=$(scripts/python-env.sh main)
"$PY" tests/python/platform_runs.py "Windows x64 (wine)" target/c-host/host "$out/linux" \
  "/usr/lib/wine/wine64 $out/host.exe" "$out/win" "$out/states"
