#!/usr/bin/env bash
# Runs a command as on a machine without libclang: in a private mount namespace where
# every /usr/lib/llvm-* directory is mounted empty and every libclang shared library
# (/usr/lib/*/libclang*) reads as empty, so bindgen (the fmi importer's build) fails
# with "Unable to find libclang". scripts/test.sh runs the main job this way to prove
# that it needs neither. Needs root (unshare, mount).
# Usage: scripts/without-libclang.sh <command> [args...]
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: scripts/without-libclang.sh <command> [args...]" >&2; exit 2; }
empty=$(mktemp -d)
trap 'rmdir "$empty"' EXIT
unshare --mount --propagation private bash -c '
  set -euo pipefail
  empty=$1; shift
  for d in /usr/lib/llvm-*; do
    [ -d "$d" ] && mount --bind "$empty" "$d"
  done
  for f in $(readlink -f /usr/lib/*/libclang* 2>/dev/null | sort -u); do
    [ -f "$f" ] && mount --bind /dev/null "$f"
  done
  exec "$@"' bash "$empty" "$@"
