# Shared by the scripts (source it): what a fresh machine lacks is installed, or the
# script stops with its name; never skipped.

# need_packages PACKAGE:PATH...: installs (Debian) each PACKAGE whose PATH is missing,
# then fails naming any PATH still missing.
need_packages() {
  local spec missing=()
  for spec in "$@"; do
    [ -e "${spec#*:}" ] || missing+=("${spec%%:*}")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]}" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
  for spec in "$@"; do
    [ -e "${spec#*:}" ] || { echo "${0##*/}: ${spec#*:} (Debian package ${spec%%:*}) is missing" >&2; return 1; }
  done
}
