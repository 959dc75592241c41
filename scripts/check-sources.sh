#!/usr/bin/env bash
# The source-code FMUs (docs/portability.md, "Source-code FMUs"), built from nothing but
# what each FMU's own description lists (tests/python/source_build.py) and run against
# the native libraries (tests/python/platform_runs.py through the C host: the 16 closed
# loops' every exchanged value bit for bit, FMU states that cross both ways at t = 7 s,
# the panic FMU's error with the host living on):
#   - x86-64 with gcc and clang, each at -O0 and -O2, -std=c99 -pedantic -Wall -Werror;
#   - armv7 hard-float (arm-linux-gnueabihf-gcc -O2) under qemu-arm;
#   - aarch64, a CPU with fused multiply-add, by aarch64-linux-gnu-gcc -O2 with nothing
#     but the compiler's defaults (GNU C, which contracts where it may) under qemu-aarch64:
#     the sources' own pragma keeps the bits;
#   - the three FMUs linked statically into one host executable, each under
#     FMI2_FUNCTION_PREFIX=<id>_, every global symbol of each in its FMU's namespace
#     (<id>_, or wasm2c's Z_<id>Z_ / Z_<id>_ for the module's own);
#   - FMI 3.0's sources: the FMI 2.0 FMU's but for the shim, which both compilers take;
#   - the conformance suite (every function in every state), the fuzzers of both
#     standards (100,000 calls each) and the panic suite of tests/tests against the
#     source-built libraries under AddressSanitizer and UndefinedBehaviorSanitizer (gcc
#     -O1 -fsanitize=address,undefined -fno-sanitize-recover=all, packed into FMUs under
#     target/source-sanitized/, CRANE_FMU_DIR): any finding fails.
# Packs the source-code FMUs first (target/fmu-source/, fmi3/ beside; the module and
# the armv7 libraries from scripts/build-sources.sh, the ship library of
# scripts/package.sh beside them), and runs their own armv7 libraries (binaries/
# aarch32-linux, zig cc against glibc 2.17) under qemu-arm too, of both standards (the
# FMI 3.0 ones through the host's run3: the 16 loops bit for bit with FMI 2.0's).
# Installs what is missing (clang-14, the armhf cross compiler and libc, qemu-user-static;
# build-sources.sh its own). Ends with "source FMUs: N passed, M failed".
# Usage: scripts/check-sources.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib.sh

need clang-14:/usr/bin/clang-14 gcc-arm-linux-gnueabihf:/usr/bin/arm-linux-gnueabihf-gcc \
  libc6-dev-armhf-cross:/usr/arm-linux-gnueabihf/include/stdio.h qemu-user-static:/usr/bin/qemu-arm-static \
  gcc-aarch64-linux-gnu:/usr/bin/aarch64-linux-gnu-gcc libc6-dev-arm64-cross:/usr/aarch64-linux-gnu/include/stdio.h
scripts/build-sources.sh
PY=$(scripts/python-env.sh main)
linux=target/x86_64-unknown-linux-gnu/ship
[ -f "$linux/libfmu_plant.so" ] || { echo "check-sources: $linux/libfmu_plant.so is missing: run scripts/package.sh" >&2; exit 1; }
out=target/fmu-source
rm -rf "$out"
for id in fmu_plant fmu_controller fmu_panic; do
  for standard in fmi2 fmi3; do
    [ "$id" = fmu_panic ] && [ "$standard" = fmi3 ] && continue
    flag=() dir=$out
    [ "$standard" = fmi3 ] && flag=(--fmi3) dir=$out/fmi3
    cargo run --quiet --release -p "${id//_/-}" --features pack --bin "pack_${id#fmu_}" -- \
      "${flag[@]}" --sources target/sources/module \
      --binary "aarch32-linux=target/sources/aarch32-linux/$standard/$id.so" \
      "$linux/lib$id.so" "$dir/$id.fmu"
  done
done
echo "packed the source-code FMUs into $out/ and $out/fmi3/" >&2
master/c-host/build.sh

work=target/source-builds
rm -rf "$work"
mkdir -p "$work/native"
for id in fmu_plant fmu_controller fmu_panic; do
  fmu=target/fmu/$id.fmu
  [ "$id" = fmu_panic ] && fmu=target/fmu-test/$id.fmu
  mkdir -p "$work/native/$id" && unzip -q "$fmu" -d "$work/native/$id"
done
log=$work/log
: > "$log"
build() { # NAME CC PLATFORM [--compiler-defaults] FLAGS... : the three FMI 2.0 libraries into $work/NAME
  local name=$1 cc=$2 platform=$3 id mode=()
  shift 3
  [ "${1:-}" = --compiler-defaults ] && { mode=(--compiler-defaults); shift; }
  # The three at once: each FMU's time is its module's one file.
  for id in fmu_plant fmu_controller fmu_panic; do
    "$PY" tests/python/source_build.py "$out/$id.fmu" "$work/$name" --cc "$cc" \
      --platform "$platform" "${mode[@]}" "${@/#/--flag=}" &
  done
  wait_all
}
wait_all() { # waits for every background job; fails if one did
  local pid failed=0
  for pid in $(jobs -p); do wait "$pid" || failed=1; done
  [ "$failed" = 0 ] || { echo "check-sources: a build failed (above)" >&2; exit 1; }
}
phase() { echo "== [$((SECONDS - started)) s] $*" >&2; }
started=$SECONDS
runs() { # NAME HOST DIR : the platform checks against the native libraries
  (cd tests/python && "$PY" platform_runs.py "$1" ../../target/c-host/host "../../$work/native" \
    "$2" "../../$3" "../../$work/states") | tee -a "$log"
}
phase "x86-64: gcc and clang at -O0 and -O2"
for cc in gcc clang-14; do
  for opt in -O0 -O2; do
    build "$cc$opt" "$cc" linux64 "$opt"
    runs "x86-64 from sources ($cc $opt)" ../../target/c-host/host "$work/$cc$opt"
  done
done

phase "armv7 (gcc) and aarch64 (gcc's defaults) under qemu, and the FMUs' own armv7 binaries"
build armv7 arm-linux-gnueabihf-gcc aarch32-linux -O2
arm-linux-gnueabihf-gcc -O2 -Wall -Wextra -Werror -ImodelDescription/headers \
  -o "$work/armv7/host" master/c-host/host.c -ldl -lm
runs "armv7 from sources (arm-linux-gnueabihf-gcc -O2, qemu-arm)" \
  "qemu-arm-static -L /usr/arm-linux-gnueabihf ../../$work/armv7/host" "$work/armv7"

build aarch64 aarch64-linux-gnu-gcc aarch64-linux --compiler-defaults -O2
aarch64-linux-gnu-gcc -O2 -Wall -Wextra -Werror -ImodelDescription/headers \
  -o "$work/aarch64/host" master/c-host/host.c -ldl -lm
fused=$(aarch64-linux-gnu-objdump -d "$work/aarch64/fmu_controller/binaries/aarch64-linux/fmu_controller.so" |
  grep -cE '\sf(n)?m(add|sub)\s' || true)
echo "aarch64 gcc -O2, GNU C: $fused fused multiply-adds in the controller's library" | tee -a "$log"
echo "no fused multiply-add: $((fused == 0)) passed, $((fused != 0)) failed" >> "$log"
runs "aarch64 from sources (aarch64-linux-gnu-gcc -O2, the compiler's defaults, qemu-aarch64)" \
  "qemu-aarch64-static -L /usr/aarch64-linux-gnu ../../$work/aarch64/host" "$work/aarch64"

mkdir -p "$work/shipped-armv7"
for id in fmu_plant fmu_controller fmu_panic; do
  unzip -q "$out/$id.fmu" -d "$work/shipped-armv7/$id"
done
runs "armv7, the FMUs' own binaries/aarch32-linux (zig cc, glibc 2.17), under qemu-arm" \
  "qemu-arm-static -L /usr/arm-linux-gnueabihf ../../$work/armv7/host" "$work/shipped-armv7"
# The FMI 3.0 FMUs' own armv7 libraries (FMI 3.0's functions alone): their 16 loops
# through `host run3` against this machine's FMI 2.0 libraries.
mkdir -p "$work/shipped-armv7-fmi3"
for id in fmu_plant fmu_controller; do
  unzip -q "$out/fmi3/$id.fmu" -d "$work/shipped-armv7-fmi3/$id"
done
(cd tests/python && "$PY" platform_runs.py --fmi3 \
  "armv7 FMI 3.0, the FMUs' own binaries/aarch32-linux (zig cc, glibc 2.17), under qemu-arm" \
  ../../target/c-host/host "../../$work/native" \
  "qemu-arm-static -L /usr/arm-linux-gnueabihf ../../$work/armv7/host" "../../$work/shipped-armv7-fmi3") |
  tee -a "$log"

phase "one static executable"
# One executable: every FMU's archive, each under its prefix.
for id in fmu_plant fmu_controller fmu_panic; do
  "$PY" tests/python/source_build.py "$out/$id.fmu" "$work/static" --cc gcc --flag=-O2 --static &
done
wait_all
for id in fmu_plant fmu_controller fmu_panic; do
  foreign=$(nm -g --defined-only "$work/static/$id/lib$id.a" | awk 'NF == 3 { print $3 }' | grep -v -e "^${id}_" -e "^Z_${id}Z_" -e "^Z_${id}_" || true)
  if [ -n "$foreign" ]; then
    echo "check-sources: lib$id.a defines names outside its namespace (${id}_, Z_${id}Z_, Z_${id}_):" $foreign | tee -a "$log" >&2
    echo "static symbols: 0 passed, 1 failed" >> "$log"
  else
    echo "lib$id.a: every global symbol is in the FMU's namespace (${id}_, Z_${id}Z_, Z_${id}_)" | tee -a "$log"
    echo "static symbols: 1 passed, 0 failed" >> "$log"
  fi
done
gcc -O2 -Wall -Wextra -Werror -DCRANE_STATIC_FMUS -ImodelDescription/headers -o "$work/static/host" \
  master/c-host/host.c master/c-host/static.c "$work"/static/*/lib*.a -lm
runs "one static executable of the three FMUs (gcc -O2, FMI2_FUNCTION_PREFIX)" \
  "../../$work/static/host" "$work/static"

# FMI 3.0: its sources are the FMI 2.0 FMU's but for the shim (the same module and
# runtime, compiled above); the shim of fmi3.c compiles clean with both compilers (the
# whole build from buildDescription.xml: fmpy and fmi-bd2cmake in
# tests/python/test_source_fmus.py).
for id in fmu_plant fmu_controller; do
  rm -rf "$work/fmi3/$id" && mkdir -p "$work/fmi3/$id"
  unzip -q "$out/fmi3/$id.fmu" 'sources/*' -d "$work/fmi3/$id"
  same=1
  for f in "$id.c" "$id.h" crane_rt.c wasm-rt.h crane_rt_config.h; do
    unzip -p "$out/$id.fmu" "sources/$f" | cmp -s - "$work/fmi3/$id/sources/$f" || same=0
  done
  echo "fmi3 sources of $id: the FMI 2.0 FMU's but for the shim: $same passed, $((1 - same)) failed" | tee -a "$log"
  for cc in gcc clang-14; do
    if "$cc" -std=c99 -pedantic -Wall -Werror -O2 -I"$work/fmi3/$id/sources" -ImodelDescription/headers \
      -c "$work/fmi3/$id/sources/fmi3.c" -o "$work/fmi3/$id/fmi3-$cc.o"; then
      echo "fmi3 shim of $id ($cc): 1 passed, 0 failed" >> "$log"
    else
      echo "fmi3 shim of $id ($cc): 0 passed, 1 failed" >> "$log"
    fi
  done
done

phase "the black-box suites under ASan and UBSan"
# The black-box suites against the sanitized source builds (the FMUs' own packing, the
# library replaced: tests/python/source_build.py --into-fmu).
san=target/source-sanitized
rm -rf "$san"
sanitize=(--flag=-O1 --flag=-g --flag=-fno-omit-frame-pointer
  --flag=-fsanitize=address,undefined --flag=-fno-sanitize-recover=all)
for id in fmu_plant fmu_controller fmu_panic; do
  dest=$san/fmu/$id.fmu
  [ "$id" = fmu_panic ] && dest=$san/fmu-test/$id.fmu
  "$PY" tests/python/source_build.py "$out/$id.fmu" "$san/build" --cc gcc "${sanitize[@]}" --into-fmu "$dest" &
  [ "$id" = fmu_panic ] && continue
  "$PY" tests/python/source_build.py "$out/fmi3/$id.fmu" "$san/build3" --cc gcc --platform x86_64-linux \
    "${sanitize[@]}" --into-fmu "$san/fmu/fmi3/$id.fmu" &
done
wait_all
suites=(conformance fuzz panic)
# --workspace: the features cargo test built with (a -p selection rebuilds the tree).
built=$(cargo test --workspace "${suites[@]/#/--test=}" --no-run 2>&1)
echo "$built" >&2
preload="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)"
sanitized() { # SUITE: one suite against the sanitized builds, its result into $work/SUITE.result
  local suite=$1 bin
  bin=$(grep -o "(target/debug/deps/$suite-[0-9a-f]*)" <<<"$built" | tr -d '()')
  [ -x "$bin" ] || { echo "sanitized $suite (not built): 0 passed, 1 failed" > "$work/$suite.result"; return; }
  # Its own result line counts; a sanitizer finding aborts the process (exit non-zero).
  if CRANE_FMU_DIR=$PWD/$san/fmu CRANE_FMU_FROM_SOURCES=1 LD_PRELOAD=$preload \
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin" > "$work/$suite.log" 2>&1; then
    awk -v s="$suite" '/^test result:/ { printf "sanitized %s: %d passed, %d failed\n", s, $4, $6 }' \
      "$work/$suite.log" | tail -n 1 > "$work/$suite.result"
  else
    echo "sanitized $suite (its log: $work/$suite.log): 0 passed, 1 failed" > "$work/$suite.result"
  fi
}
for suite in "${suites[@]}"; do sanitized "$suite" & done
wait
for suite in "${suites[@]}"; do
  cat "$work/$suite.result" | tee -a "$log"
  grep -a -m 5 -e "Sanitizer" -e "runtime error" -e "panicked" "$work/$suite.log" >&2 || true
done

phase "done"
awk '/: [0-9]+ passed, [0-9]+ failed$/ { n = split($0, w, " "); p += w[n - 3]; f += w[n - 1] }
     END { printf "source FMUs: %d passed, %d failed\n", p, f; exit f > 0 }' "$log"
