#!/usr/bin/env bash
# Creates (or completes) the project's Python venv at .venv and prints its python path.
#   main:  scripts/requirements.txt, what the main job needs (fmpy, numpy, matplotlib,
#          and ziglang + cargo-zigbuild, which link the shipped libraries);
#   sweep: scripts/sweep-requirements.txt, the above plus Dask and pyarrow (scripts/sweep.sh);
#   tests: tests/requirements.txt, the above plus the test-only packages (the default).
# Every package is pinned. A level is installed once; a changed requirements file is
# installed again. The venv's bin/ holds cargo-zigbuild (scripts/package.sh).
# Usage: PY=$(scripts/python-env.sh [main|tests])
set -euo pipefail
cd "$(dirname "$0")/.."

level=${1:-tests}
# The requirements files of a level, each level including the ones before it.
levels=(main sweep tests)
files_of() {
  case "$1" in
    main) echo scripts/requirements.txt ;;
    sweep) echo scripts/requirements.txt scripts/sweep-requirements.txt ;;
    tests) echo scripts/requirements.txt scripts/sweep-requirements.txt tests/requirements.txt ;;
    *) echo "usage: scripts/python-env.sh [main|sweep|tests]" >&2; exit 2 ;;
  esac
}
digest() { cat $(files_of "$1") | sha256sum | cut -d' ' -f1; }
read -r -a files <<< "$(files_of "$level")"
venv=.venv
stamp="$venv/.requirements-$level.sha256"
want=$(digest "$level")
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "installing ${files[-1]} into $venv" >&2
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv" >&2
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "${files[-1]}" >&2
  # This level and every one it includes are installed now.
  for l in "${levels[@]}"; do
    digest "$l" > "$venv/.requirements-$l.sha256"
    [ "$l" = "$level" ] && break
  done
fi
echo "$PWD/$venv/bin/python"
