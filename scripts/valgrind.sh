#!/usr/bin/env bash
# Leak and memory-error check of both packaged FMUs under valgrind's memcheck, through
# the C functions as a host calls them:
#   - tests/src/bin/leak-cycles.rs: 1000 instantiate → run → free cycles and 1000
#     FMU-state get/free cycles per FMU;
#   - tests/src/bin/fuzz-calls.rs: 20,000 random calls of the fuzzer on FMI 2.0
#     Co-Simulation (hostile arguments, freed and foreign FMU states, double frees), then
#     2,000 on each of FMI 3.0 Co-Simulation (each FMU), FMI 3.0 and FMI 2.0 Model
#     Exchange (the plant), instances made and freed among them.
# Each must end with 0 bytes definitely or indirectly lost and 0 errors (invalid reads
# and writes included). Installs valgrind (Debian) if missing. Needs target/fmu/*.fmu
# (scripts/package.sh).
# Usage: scripts/valgrind.sh [cycles] [fuzz calls] [calls per other interface]
set -euo pipefail
cd "$(dirname "$0")/.."
cycles=${1:-1000}
calls=${2:-20000}

source scripts/lib.sh
need valgrind:valgrind
. scripts/tools-profile.sh
build_tools leak-cycles fuzz-calls

memcheck() {
  local name=$1; shift
  local log=target/valgrind-$name.log status=0
  valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=1 --log-file="$log" \
    "$@" || status=$?
  echo "valgrind $name:"
  grep -E 'definitely lost|indirectly lost|All heap blocks were freed|ERROR SUMMARY' "$log" | sed 's/^==[0-9]*== */  /'
  # Both lost lines must read 0 bytes, and there must be no error at all.
  if [ "$status" -ne 0 ] ||
     ! grep -qE 'definitely lost: 0 bytes|All heap blocks were freed' "$log" ||
     ! grep -qE 'ERROR SUMMARY: 0 errors' "$log"; then
    echo "valgrind $name: leaks or memory errors, see $log" >&2
    exit 1
  fi
}

memcheck leak-cycles "$tools_dir"/leak-cycles "$cycles"
CRANE_FUZZ3_CALLS=${3:-2000} memcheck fuzz "$tools_dir"/fuzz-calls "$calls"
echo "valgrind: clean"
