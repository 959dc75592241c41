"""Instruction budgets of the FMUs' hot calls, counted under callgrind.

Runs the C host (master/c-host/host.c) under `valgrind --tool=callgrind
--collect-atstart=no`: the host replays 2,000 steps of the recorded closed loop into one
FMU and lets callgrind count instructions only inside the one call (client requests
around it), so a count is repeatable to the instruction for the same library, whatever
else the machine does. Each count is compared with its line in tests/budgets.txt:
more than 3 % over the budget fails, naming the call and the growth; a count under its
budget prints the one-line change that lowers it.

The parameter sets are the shipped ones, by variable name: `deployable` is
modelDescription/deployable.ssv on the controller, `rig` modelDescription/rig.ssv on the
plant, `disturbed` the paper's friction and drag (disturbance = 2) on the plant.

Usage: python tests/python/instructions.py [--fmus DIR] [--budgets FILE]
(scripts/instructions.sh builds the host and runs this on the packed FMUs.)
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUDGETS = ROOT / "tests/budgets.txt"
HOST = ROOT / "target/c-host/host"
STEPS = 2000
TOLERANCE_PERCENT = 3
FMUS = {"fmu_plant": "plant", "fmu_controller": "controller"}
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


@dataclass(frozen=True)
class Budget:
    fmu: str
    call: str
    set: str
    instructions: int

    def line(self, instructions: int | None = None) -> str:
        n = self.instructions if instructions is None else instructions
        return f"{self.fmu:<15} {self.call:<19} {self.set:<11} {n}"


def read_budgets(path: Path) -> list[Budget]:
    budgets = []
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        text = raw.split("#", 1)[0].strip()
        if not text:
            continue
        fields = text.split()
        if len(fields) != 4 or fields[0] not in FMUS or not fields[3].isdigit():
            raise SystemExit(f"{path}:{number}: expected 'FMU CALL SET INSTRUCTIONS', got {raw!r}")
        budgets.append(Budget(fields[0], fields[1], fields[2], int(fields[3])))
    return budgets


def judge(budget: Budget, measured: int) -> tuple[bool, str]:
    """(within budget, the line to print) for one count."""
    growth = measured / budget.instructions - 1.0
    head = f"{budget.fmu} {budget.call} ({budget.set}): {measured} instructions per call"
    # In integers: exactly 3 % over still passes.
    if 100 * measured > (100 + TOLERANCE_PERCENT) * budget.instructions:
        return False, (
            f"FAIL {head}, budget {budget.instructions}: {growth:+.1%} "
            f"(more than {TOLERANCE_PERCENT} % over its budget)"
        )
    if measured < budget.instructions:
        return True, (
            f"ok   {head}, {growth:+.1%} against its budget {budget.instructions}; "
            f"to lower it, the line in {BUDGETS.relative_to(ROOT)} becomes:\n"
            f"       {budget.line(measured)}"
        )
    return True, f"ok   {head}, budget {budget.instructions} ({growth:+.1%})"


def variables(description: Path) -> dict[str, tuple[str, int]]:
    """name -> (host type letter, value reference) of a modelDescription.xml, FMI 2.0
    (ScalarVariable with its type child) or FMI 3.0 (a Float64, Int32 or Boolean element)."""
    out = {}
    root = ET.parse(description).getroot()
    for v in root.iter("ScalarVariable"):
        for child, letter in (("Real", "r"), ("Integer", "i"), ("Boolean", "b")):
            if v.find(child) is not None:
                out[v.get("name")] = (letter, int(v.get("valueReference")))
    for element, letter in (("Float64", "r"), ("Int32", "i"), ("Boolean", "b")):
        for v in root.iterfind(f"ModelVariables/{element}"):
            out[v.get("name")] = (letter, int(v.get("valueReference")))
    return out


def ssv_values(path: Path) -> dict[str, float]:
    values = {}
    for p in ET.parse(path).getroot().iter(f"{SSV}Parameter"):
        for child in p:
            raw = child.get("value")
            values[p.get("name")] = float(raw == "true") if raw in ("true", "false") else float(raw)
    return values


def parameter_sets() -> dict[str, dict[str, dict[str, float]]]:
    """set name -> FMU -> {variable: value}."""
    return {
        "default": {},
        "deployable": {"fmu_controller": ssv_values(ROOT / "modelDescription/deployable.ssv")},
        "rig": {"fmu_plant": ssv_values(ROOT / "modelDescription/rig.ssv")},
        "disturbed": {"fmu_plant": {"disturbance": 2.0}},
    }


def assignments(build: Path, values: dict[str, dict[str, float]]) -> list[str]:
    out = []
    for fmu, by_name in values.items():
        table = variables(build / fmu / "modelDescription.xml")
        for name, value in by_name.items():
            letter, vr = table[name]
            out.append(f"{FMUS[fmu]}.{letter}.{vr}={value!r}")
    return out


def unpack(fmus: Path, into: Path) -> Path:
    for fmu in FMUS:
        with zipfile.ZipFile(fmus / f"{fmu}.fmu") as z:
            z.extractall(into / fmu)
    return into


def count(build: Path, budget: Budget, sets) -> int:
    if budget.set not in sets:
        raise SystemExit(f"unknown parameter set {budget.set!r} (known: {', '.join(sets)})")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        cmd = [
            "valgrind", "--tool=callgrind", "--collect-atstart=no",
            f"--callgrind-out-file={out}", str(HOST), "count", budget.call,
            FMUS[budget.fmu], "--steps", str(STEPS), str(build),
            *assignments(build, sets[budget.set]),
        ]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed:\n{run.stderr[-2000:]}")
        totals = re.search(r"^totals: (\d+)", out.read_text(), re.M)
        if not totals:
            raise SystemExit(f"no totals in the callgrind output of {budget.line()}")
        return round(int(totals.group(1)) / STEPS)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmus", type=Path, default=ROOT / "target/fmu")
    parser.add_argument("--budgets", type=Path, default=BUDGETS)
    args = parser.parse_args()
    budgets = read_budgets(args.budgets)
    sets = parameter_sets()
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        build = unpack(args.fmus, Path(tmp))
        for budget in budgets:
            ok, line = judge(budget, count(build, budget, sets))
            failed += not ok
            print(line, flush=True)
    print(f"instruction budgets: {len(budgets) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
