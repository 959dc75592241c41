# Shared by the scripts (source it): what a fresh machine lacks is installed, or the
# script stops with its name; never skipped.

# need SPEC...: installs (Debian) what is missing, then fails naming anything still
# missing. A SPEC is PACKAGE (the package is installed), PACKAGE:/PATH (that file or
# directory exists) or PACKAGE:COMMAND (a command of that name is on PATH).
need() {
  local spec missing=()
  for spec in "$@"; do
    need_has "$spec" || missing+=("${spec%%:*}")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]} (Debian)" >&2
    apt-get update -qq >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
  for spec in "$@"; do
    need_has "$spec" || { echo "${0##*/}: $(need_what "$spec") is missing and could not be installed" >&2; return 1; }
  done
}

# need_has SPEC: whether SPEC (as for need) is there.
need_has() {
  local spec=$1
  case "$spec" in
    *:/*) [ -e "${spec#*:}" ] ;;
    *:*) command -v "${spec#*:}" >/dev/null 2>&1 ;;
    *) dpkg -s "$spec" >/dev/null 2>&1 ;;
  esac
}

# need_what SPEC: what SPEC names, for a failure.
need_what() {
  local spec=$1
  case "$spec" in
    *:*) echo "${spec#*:} (Debian package ${spec%%:*})" ;;
    *) echo "the Debian package $spec" ;;
  esac
}

# The main job's Python (scripts/python: the fmpy master crane_master, the reference
# runner's results, the report), importable by the tests' scripts that a script runs
# (tests/python/platform_runs.py, cross_check.py, glibc_runs.py, the benchmarks).
export PYTHONPATH="$PWD/scripts/python${PYTHONPATH:+:$PYTHONPATH}"
