#!/usr/bin/env bash
# Builds the C host for this machine: target/c-host/host (scripts/instructions.sh,
# scripts/bench-builds.sh, scripts/check-platforms.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p target/c-host
cc -O2 -Wall -Wextra -Werror -ImodelDescription/headers -o target/c-host/host master/c-host/host.c -ldl -lm
