#!/usr/bin/env bash
# The shipped FMUs on an older Linux: builds a Debian 11 (bullseye) userland with
# debootstrap (glibc 2.31, Python 3.9; the libraries themselves need only glibc 2.17,
# tests/tests/portable.rs), installs fmpy 0.3.21 there (the last fmpy for Python 3.9,
# pinned with its dependencies), runs the nominal and disturbed closed loops of
# tests/python/glibc_runs.py with the shipped target/fmu/*.fmu inside it and on this
# machine, and compares every signal: they must be equal to 1e-12. If a host-linked
# build exists (target/fmu-native, scripts/package.sh --native), it also shows that
# one failing to load there. Writes target/old-glibc/comparison.md.
#
# The userland is cached in ${XDG_CACHE_HOME:-~/.cache}/crane-fmu/bullseye (about
# 300 MB, a minute to build) and rebuilt when the pins below change. Needs root and
# Debian's package registry; where debootstrap cannot work it fails, saying why.
# Usage: scripts/check-old-glibc.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

fail() { echo "check-old-glibc: $*" >&2; exit 1; }
root=${XDG_CACHE_HOME:-$HOME/.cache}/crane-fmu/bullseye
suite=bullseye
mirror=http://deb.debian.org/debian
packages=python3,python3-venv,python3-pip,ca-certificates
pins=(attrs==26.1.0 FMPy==0.3.21 Jinja2==3.1.6 lark==1.3.1 lxml==6.2.1 MarkupSafe==3.0.4
      msgpack==1.1.2 numpy==2.0.2)
for fmu in fmu_plant fmu_controller; do
  [ -f "target/fmu/$fmu.fmu" ] || { echo "target/fmu/$fmu.fmu is missing: run scripts/package.sh" >&2; exit 1; }
done

[ "$(id -u)" = 0 ] || fail "debootstrap and chroot need root"
need debootstrap:debootstrap
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root LANG=C.UTF-8 "$@"; }

want=$(echo "$suite $mirror $packages ${pins[*]}" | sha256sum | cut -d' ' -f1)
if [ "$(cat "$root/.crane-fmu-stamp" 2>/dev/null)" != "$want" ]; then
  echo "building a $suite userland in $root"
  rm -rf "$root"
  mkdir -p "$(dirname "$root")"
  log=$(mktemp)
  if ! debootstrap --variant=minbase --include="$packages" "$suite" "$root" "$mirror" >"$log" 2>&1; then
    tail -5 "$log"
    rm -rf "$root" "$log"
    fail "debootstrap $suite could not build a userland from $mirror (output above)"
  fi
  rm -f "$log"
  # pip inside the userland trusts what this machine trusts (a proxy's CA included).
  cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/host-ca-certificates.crt"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  in_root python3 -m venv /opt/venv
  in_root /opt/venv/bin/pip install --quiet --disable-pip-version-check \
    --cert /etc/ssl/certs/host-ca-certificates.crt "${pins[@]}"
  echo "$want" > "$root/.crane-fmu-stamp"
fi

PY=$(scripts/python-env.sh main)
work=$root/opt/crane
rm -rf "$work"
mkdir -p "$work/tests/python" "$work/target/fmu" target/old-glibc
cp target/fmu/fmu_plant.fmu target/fmu/fmu_controller.fmu "$work/target/fmu/"
cp scripts/python/crane_master.py tests/python/glibc_runs.py "$work/tests/python/"
echo "in the $suite userland: $(in_root ldd --version | head -1), $(in_root /opt/venv/bin/python --version)"

if [ -f target/fmu-native/fmu_plant.fmu ]; then
  # The host-linked build, for contrast: it needs this machine's glibc.
  mkdir -p "$work/native"
  for id in fmu_plant fmu_controller; do
    "$PY" -c "import sys, zipfile; sys.stdout.buffer.write(zipfile.ZipFile(sys.argv[1]).read(sys.argv[2]))" \
      "target/fmu-native/$id.fmu" "binaries/linux64/$id.so" > "$work/native/$id.so"
    echo -n "host-linked $id.so: "
    in_root /opt/venv/bin/python -c "import ctypes, sys
try:
    ctypes.CDLL(sys.argv[1]); print('loads')
except OSError as e:
    print('fails to load:', e)" "/opt/crane/native/$id.so"
  done
fi

in_root /opt/venv/bin/python /opt/crane/tests/python/glibc_runs.py run /opt/crane/bullseye.npz
"$PY" tests/python/glibc_runs.py run target/old-glibc/host.npz
cp "$work/bullseye.npz" target/old-glibc/bullseye.npz
"$PY" tests/python/glibc_runs.py compare target/old-glibc/host.npz target/old-glibc/bullseye.npz 1e-12 |
  tee target/old-glibc/comparison.md
