#!/usr/bin/env bash
# Creates (or completes) the project's Python venv at .venv and prints its python path.
#   main:  scripts/requirements.txt, what the main job needs (fmpy, numpy, matplotlib,
#          and ziglang + cargo-zigbuild, which link the shipped libraries);
#   tests: tests/requirements.txt, the above plus the test-only packages (the default).
# Every package is pinned. A level is installed once; a changed requirements file is
# installed again. The venv's bin/ holds cargo-zigbuild (scripts/package.sh).
# Usage: PY=$(scripts/python-env.sh [main|tests])
set -euo pipefail
cd "$(dirname "$0")/.."

level=${1:-tests}
case "$level" in
  main) files=(scripts/requirements.txt) ;;
  tests) files=(scripts/requirements.txt tests/requirements.txt) ;;
  *) echo "usage: scripts/python-env.sh [main|tests]" >&2; exit 2 ;;
esac
venv=.venv
stamp="$venv/.requirements-$level.sha256"
want=$(cat "${files[@]}" | sha256sum | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "installing ${files[-1]} into $venv" >&2
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "${files[-1]}" >&2
  echo "$want" > "$stamp"
  if [ "$level" = tests ]; then
    cat scripts/requirements.txt | sha256sum | cut -d' ' -f1 > "$venv/.requirements-main.sha256"
  fi
fi
echo "$PWD/$venv/bin/python"
