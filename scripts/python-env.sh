#!/usr/bin/env bash
# Creates (or refreshes) the project's Python venv at .venv with the pinned
# tests/requirements.txt (fmpy, pytest, numpy, …). Prints the venv's python path.
# Usage: PY=$(scripts/python-env.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

venv=.venv
stamp="$venv/.requirements.sha256"
want=$(sha256sum tests/requirements.txt | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "creating $venv with tests/requirements.txt" >&2
  python3 -m venv "$venv" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/requirements.txt >&2
  echo "$want" > "$stamp"
fi
echo "$PWD/$venv/bin/python"
