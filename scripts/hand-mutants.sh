#!/usr/bin/env bash
# The hand-made mutants of the mutation audit (docs/testing.md), which cargo-mutants does
# not make by itself: each is applied alone to a scratch copy of HEAD (a git worktree
# under target/hand-mutants/) and judged by the tests named with it, never by the
# snapshots of docs/reproduction.md and docs/deployment/map.csv (they only say that
# something changed). Prints CAUGHT with the failing tests, or MISSED; exits 1 if any
# mutant is missed. The stop-time mutant is also packed (scripts/package.sh, in the
# copy) and run through the fuzzer, whose oracle must refuse it, and the silenced panic hook
# through the black-box panic test. About 20 minutes.
# Usage: scripts/hand-mutants.sh [PATTERN]  (only the mutants whose file or text matches)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$root/target/hand-mutants
tree=$work/tree
mkdir -p "$work/target"
git worktree remove --force "$tree" 2>/dev/null || rm -rf "$tree"
git worktree prune
git worktree add --quiet --detach "$tree" HEAD
trap 'git -C "$root" worktree remove --force "$tree"' EXIT
ln -s "$work/target" "$tree/target"
ln -s "$root/.venv" "$tree/.venv"
cd "$tree"

no_snapshots=(--skip committed_reproduction_is_current
  --skip the_committed_map_holds_what_the_study_measures_now)
missed=0 only=${1:-}
# mutant FILE OLD NEW -- COMMAND...: replaces the one occurrence of OLD in FILE by NEW,
# runs COMMAND (a shell line) and restores FILE.
mutant() {
  local file=$1 old=$2 new=$3
  shift 4
  if [ -n "$only" ] && ! grep -q -- "$only" <<< "$file $old $new"; then
    return
  fi
  cp "$file" "$work/original"
  python3 - "$file" "$old" "$new" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
assert text.count(old) == 1, f"{path}: {old!r} occurs {text.count(old)} times"
open(path, "w").write(text.replace(old, new))
PY
  if bash -c "$*" > "$work/out.txt" 2>&1; then
    echo "MISSED  $file: '$old' -> '$new'"
    missed=1
  else
    echo "CAUGHT  $file: '$old' -> '$new'"
    # Each failing test, with the first line of what it said.
    python3 - "$work/out.txt" <<'PY'
import re, sys
lines = open(sys.argv[1], errors="replace").read().splitlines()
for i, line in enumerate(lines):
    m = re.match(r"thread '([^']+)' \(\d+\) panicked at (\S+):$", line)
    if m:
        said = lines[i + 1].strip() if i + 1 < len(lines) else ""
        print(f"        by {m.group(1)} ({m.group(2)}): {said[:200]}")
PY
  fi
  cp "$work/original" "$file"
}

crane_lib="cargo test -q -p crane --lib -- ${no_snapshots[*]}"
# The disturbance of §6.4, each term of d1 and d2: a flipped sign, a wrong coefficient.
plant=crane/src/plant.rs
mutant $plant "+ 0.5 * l * s.omega * cos);" "- 0.5 * l * s.omega * cos);" -- "$crane_lib"
mutant $plant "+ 0.5 * l * s.omega * cos);" "+ 0.45 * l * s.omega * cos);" -- "$crane_lib"
# (Each anchored at the model's `let d1`: a test of the module writes the same terms.)
mutant $plant "let d1 = -(5.5 * s.v" "let d1 = -(5.0 * s.v" -- "$crane_lib"
mutant $plant "let d1 = -(5.5 * s.v
                    + 5.0 * libm::tanh(50.0 * s.v)" "let d1 = -(5.5 * s.v
                    - 5.0 * libm::tanh(50.0 * s.v)" -- "$crane_lib"
mutant $plant "                    + 5.0 * libm::tanh(50.0 * s.v)
                    + 2.0 * s.v * s.v.abs()" "                    + 5.0 * libm::tanh(50.0 * s.v)
                    + 2.0 * s.v * s.v" -- "$crane_lib"
mutant $plant "-0.5 * l * (s.v * cos + l * s.omega)" "-0.5 * l * (s.v * cos - l * s.omega)" -- "$crane_lib"
mutant $plant "-0.5 * l * (s.v * cos + l * s.omega)" "-0.5 * l * (s.v + l * s.omega)" -- "$crane_lib"
# Lei's swing rate without its cos.
mutant crane/src/control/lei.rs "alpha2 * l * y.omega * cos)" "alpha2 * l * y.omega)" -- "$crane_lib"
# The TDE pairs the acceleration with the force that was applied over the same interval.
mutant crane/src/control/tde_smc.rs "ForceSource::Applied => y.f_applied," \
  "ForceSource::Applied => mem.force," -- "$crane_lib"
# The trapezoid of every law's integrals, made a rectangle.
mutant crane/src/control/sampling.rs "self.value + 0.5 * dt * (self.last + y)" "self.value + dt * y" \
  -- "$crane_lib"
# An entry of the standard's state table.
mutant fmi-export/src/instance.rs "Call::GetStatus => cs && standard == Fmi2 && matches!(state, StepComplete | Terminated)," \
  "Call::GetStatus => cs && standard == Fmi2 && matches!(state, StepComplete)," -- "cargo test -q -p fmi-export"
# The stop time dropped when a state is deserialized: the FMU-state tests in-process, then
# the packed FMUs under the fuzzer.
mutant fmi-export/src/state.rs "stop_time: (stop_defined == 1.0).then_some(stop)," "stop_time: None," \
  -- "cargo test -q -p fmu-plant -p fmu-controller --test fmu_state"
mutant fmi-export/src/state.rs "stop_time: (stop_defined == 1.0).then_some(stop)," "stop_time: None," \
  -- "scripts/package.sh && cargo test -q -p crane-fmu-tests --test fuzz -- --nocapture"
# State saved and restored field by field (a step's rollback mark, FMU states and their
# serialisation): each field forgotten once must fail a test. The dead time's rollback
# forgetting `used` passed every test until a_line_reset_to_its_mark_is_the_line_at_the_mark
# and a_step_refused_behind_a_dead_time_loses_nothing.
rig=crane/src/rig/mod.rs
states="$crane_lib && cargo test -q -p fmu-plant -p fmu-controller -- --skip packing_twice_gives_the_bytes_of_the_shipped_fmu"
mutant $rig "(self.head, self.len, self.used) = (mark.head, mark.len, mark.used);" \
  "(self.head, self.len) = (mark.head, mark.len);" -- "$crane_lib"
mutant $rig "            used: self.used,
        }" "            used: 0.0,
        }" -- "$crane_lib"
mutant $rig "            head: self.head," "            head: 0," -- "$crane_lib"
mutant $rig "out.extend([self.len as f64, self.used]);" "out.extend([self.len as f64, 0.0]);" -- "$states"
mutant $rig "            len,
            used,
        };" "            len,
            used: 0.0,
        };" -- "$states"
mutant $rig "out.push(self.applied);" "out.push(0.0);" -- "$states"
mutant $rig "        self.velocity_noise.save(out);" "        self.noise.save(out);" -- "$states"
mutant $rig "(self.noise, self.velocity_noise) = (noise, velocity_noise);" "self.noise = noise;" -- "$states"
mutant $plant "(self.rhs.d1_ext, self.rhs.d2_ext) = (d1_ext, d2_ext);" "self.rhs.d1_ext = d1_ext;" -- "$states"
mutant $plant "(self.sensors, self.drive, self.delay) = (sensors, drive, delay);" \
  "(self.sensors, self.delay) = (sensors, delay);" -- "$states"
mutant $plant "            v: v_meas,
            omega: omega_meas," "            v: v_meas,
            omega: omega," -- "$states"
mutant crane/src/control/tde_smc.rs "m.n_filtered = finite_input(\"N_hat\", n_filtered)?;" \
  "finite_input(\"N_hat\", n_filtered)?;" -- "$states"
mutant crane/src/control/tde_smc.rs "        m.theta_integral.restore(words)?;
        self.memory = m;" "        self.memory = m;" -- "$states"
# The FMU state's serialised time, written as 0 and read as 0.
mutant fmi-export/src/state.rs "        snapshot.time,
        f64::from" "        0.0,
        f64::from" -- "cargo test -q -p fmu-plant -p fmu-controller --test fmu_state"
mutant fmi-export/src/state.rs "        state,
        time,
        stop_time" "        state,
        time: 0.0,
        stop_time" -- "cargo test -q -p fmu-plant -p fmu-controller --test fmu_state"
# The library's panic hook silenced: a panic must not reach the host's stderr.
mutant fmi-export/src/ffi.rs "ONCE.call_once(|| std::panic::set_hook(Box::new(|_| {})));" "" \
  -- "scripts/package.sh && cargo test -q -p crane-fmu-tests --test panic"
exit "$missed"
