#!/usr/bin/env bash
# Builds the two FMU libraries and the test-only panic FMU for Windows x64
# (x86_64-pc-windows-gnu) into target/cross/x86_64-pc-windows-gnu/ship/<id>.dll, linked
# by MinGW-w64's gcc. Rust's toolchain here has no std for that target and rustup cannot
# fetch one, so Debian's rustc-web (1.96; its std source is rust-web-src) builds std for
# it with cargo's -Zbuild-std (RUSTC_BOOTSTRAP=1, as Rust's own build does); the target's
# std crates come from the crate registry. Installs what is missing (Debian: rustc-web,
# rust-web-src, gcc-mingw-w64-x86-64, and with --wine wine64); a tool that cannot be had
# stops the script with its name.
# Usage: scripts/build-windows.sh [--wine]
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
dpkg -s rustc-web >/dev/null 2>&1 || need+=(rustc-web)
dpkg -s rust-web-src >/dev/null 2>&1 || need+=(rust-web-src)
command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || need+=(gcc-mingw-w64-x86-64)
if [ "${1:-}" = --wine ] && [ ! -x /usr/lib/wine/wine64 ]; then need+=(wine64); fi
if [ ${#need[@]} -gt 0 ]; then
  echo "installing ${need[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
for tool in /usr/bin/rustc x86_64-w64-mingw32-gcc; do
  command -v "$tool" >/dev/null 2>&1 || { echo "build-windows: $tool is missing" >&2; exit 1; }
done
[ -d /usr/lib/rustlib/src/rust/library ] ||
  { echo "build-windows: std's source (rust-web-src, /usr/lib/rustlib/src/rust) is missing" >&2; exit 1; }
echo "toolchain: $(/usr/bin/rustc --version) (Debian rustc-web), $(x86_64-w64-mingw32-gcc --version | head -1)" >&2

RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=target/cross \
  CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
  cargo build --quiet -Zbuild-std=std,panic_unwind --target x86_64-pc-windows-gnu \
  --profile ship -p fmu-plant -p fmu-controller -p fmu-panic
