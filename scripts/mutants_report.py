"""Writes the report of one scripts/mutants.sh run of one crate to REPORT (markdown):
when and on what it ran, the counts, the score, and every missed mutant with its one-line
argument from docs/testing/equivalent.txt, or NOT ARGUED. The score counts a missed mutant
argued there as equivalent out of the total; any other missed mutant counts against it.

docs/testing/equivalent.txt holds one line per argued mutant: its name, with or without
the line and column ("crane/src/plant.rs: replace + with - in State::advanced": every
mutant of that description; with them: that one only), a tab, the
argument: why it is equivalent, or "killed by <test>" for a mutant that a test outside
the judge kills (a black-box test of the packed FMU, run by scripts/hand-mutants.sh),
which counts as caught. Exits 1 if a missed mutant is not argued.

Usage: python3 scripts/mutants_report.py CRATE OUT_DIR SCOPE REPORT
  (OUT_DIR: cargo-mutants' -o directory; SCOPE: e.g. "all mutants" or the filter used)
"""

import datetime
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def lines(path):
    return [l for l in path.read_text().splitlines() if l.strip()] if path.exists() else []


def without_position(name):
    return re.sub(r"^([^:]+):\d+:\d+:", r"\1:", name)


def main():
    crate, out, scope = sys.argv[1], Path(sys.argv[2]) / "mutants.out", sys.argv[3]
    path = Path(sys.argv[4]).resolve()
    argued = {}
    for line in lines(ROOT / "docs/testing/equivalent.txt"):
        if not line.startswith("#"):
            name, _, why = line.partition("\t")
            argued[name.strip()] = why.strip()
    caught, missed = lines(out / "caught.txt"), lines(out / "missed.txt")
    timeout, unviable = lines(out / "timeout.txt"), lines(out / "unviable.txt")
    # A line naming the position argues that mutant alone; one without, every mutant of
    # that description (in that file and function).
    why = {m: argued.get(m, argued.get(without_position(m))) for m in missed}
    elsewhere = [m for m in missed if (why[m] or "").startswith("killed by")]
    equivalent = [m for m in missed if why[m] and m not in elsewhere]
    open_ = [m for m in missed if not why[m]]
    # A timeout is a mutant the tests stopped (an endless loop): caught.
    judged = len(caught) + len(timeout) + len(missed) - len(equivalent)
    killed = len(caught) + len(timeout) + len(elsewhere)
    score = killed / judged if judged else float("nan")
    # The commit the run started from (scripts/mutants.sh passes it), and when it ended.
    commit = os.environ.get("MUTANTS_COMMIT") or subprocess.run(
        ["git", "log", "-1", "--format=%h"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    try:
        ended = json.loads((out / "outcomes.json").read_text())["end_time"]
        now = ended[:16].replace("T", " ") + " UTC"
    except (OSError, KeyError, ValueError):
        now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    report = [
        f"# Mutation testing: {crate}",
        "",
        f"Written by `scripts/mutants.sh` ({scope}); the run ended {now}, on the tree of "
        f"`{commit}`.",
        "",
        "| mutants | caught | timeouts | missed | of them killed elsewhere | of them equivalent "
        "| unviable | score |",
        "|---|---|---|---|---|---|---|---|",
        f"| {len(caught) + len(timeout) + len(missed) + len(unviable)} | {len(caught)} "
        f"| {len(timeout)} | {len(missed)} | {len(elsewhere)} | {len(equivalent)} "
        f"| {len(unviable)} | {100 * score:.1f} % of {judged} non-equivalent |",
        "",
    ]
    files = sorted({m.split(":")[0] for m in caught + timeout + missed + unviable})
    report += ["| file | caught (and timeouts) | missed | unviable |", "|---|---|---|---|"]
    for f in files:
        n = lambda ms: sum(m.startswith(f + ":") for m in ms)  # noqa: E731
        report.append(f"| `{f}` | {n(caught) + n(timeout)} | {n(missed)} | {n(unviable)} |")
    report.append("")
    if missed:
        report += ["Missed:", ""]
        report += [
            f"- `{m}`: {why[m] or '**NOT ARGUED**'}" for m in missed
        ]
        report.append("")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(report))
    print(f"{crate}: {100 * score:.1f} % of {judged} non-equivalent mutants caught; "
          f"{len(open_)} missed and not argued; wrote {path}")
    return 1 if open_ else 0


if __name__ == "__main__":
    sys.exit(main())
