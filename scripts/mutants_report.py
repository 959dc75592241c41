"""The mutation reports of scripts/mutants.sh: for one crate, when and on what tree it
ran, the counts, the score, and every missed mutant with its one-line argument from
docs/testing/equivalent.txt, or NOT ARGUED. The score counts a missed mutant argued there
as equivalent out of the total; any other missed mutant counts against it.

docs/testing/equivalent.txt holds one line per argued mutant: its name, with or without
the line and column ("crane/src/plant.rs: replace + with - in State::advanced": every
mutant of that description; with them: that one only), a tab, the
argument: why it is equivalent, or "killed by <test>" for a mutant that a test outside
the judge kills (a black-box test of the packed FMU, run by scripts/hand-mutants.sh),
which counts as caught. Exits 1 if a missed mutant is not argued.

A crate's report (docs/testing/<crate>.md) comes with the outcome of each of its mutants
(docs/testing/<crate>.mutants.tsv: the tree's commit, then "outcome<TAB>mutant"), so that
it can be kept current without a full run: `merge` takes those outcomes, the outcomes of
an --in-diff run of everything the crate's src changed since that commit (the patch), and
the list of the crate's mutants now (cargo mutants --list), and gives every mutant now an
outcome: from the --in-diff run if it lies on a changed line, else the one it had at that
commit, found through the patch's unchanged lines. A mutant it cannot place is an error:
the report covers every mutant or is not written. (A merge assumes the tests of the
judge did not lose strength since the base run: only more caught. A change that removes
or weakens a test needs a full run.)

Usage:
  python3 scripts/mutants_report.py run CRATE OUT_DIR SCOPE REPORT [OUTCOMES]
    (OUT_DIR: cargo-mutants' -o directory; SCOPE: "all mutants" or the filter used;
    OUTCOMES: where the outcome list goes, for a run of all mutants)
  python3 scripts/mutants_report.py merge CRATE BASE_OUTCOMES PATCH OUT_DIR LIST REPORT OUTCOMES
    (LIST: the file of `cargo mutants --list -p CRATE` now)
  python3 scripts/mutants_report.py missed OUTCOMES
    (prints a regex of the missed mutants of an outcome list, for cargo mutants --re)
  python3 scripts/mutants_report.py rejudge CRATE OUTCOMES OUT_DIR REPORT BASE_COMMIT
    (the outcomes of a --re run of the missed ones replace theirs; the report is rewritten)

  python3 scripts/mutants_report.py part OUT_DIR PART_FILE
    (the outcomes of one part of a run of all mutants, on a committed tree)
  python3 scripts/mutants_report.py parts CRATE PARTS_DIR LIST REPORT OUTCOMES
    (a run of all mutants in parts, scripts/mutants.sh --part K/N: PARTS_DIR holds one
    outcome list per part, K-of-N.tsv; when all N are there and each was run on a commit
    whose CRATE/src is HEAD's, they become the crate's report and outcome list; else it
    says which parts are left and exits 3)

A merge keeps a missed mutant's old outcome on an unchanged line, though a new test may
kill it now: scripts/mutants.sh --since-report therefore judges the merged list's missed
mutants again (`missed`, then `rejudge`).

A run in parts is a run of all mutants that several sittings share (crane's takes three
hours): each part is one slice of cargo-mutants' --shard, run on a committed tree, and
may be run on a later commit than another as long as the crate's src is the same tree.
The judge's tests may have grown between parts (as in a merge: only more caught).
"""

import datetime
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUTCOMES = ("caught", "timeout", "missed", "unviable")


def lines(path):
    return [l for l in path.read_text().splitlines() if l.strip()] if path.exists() else []


def without_position(name):
    return re.sub(r"^([^:]+):\d+:\d+:", r"\1:", name)


def head_commit():
    """HEAD's commit (full)."""
    return subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True,
                          text=True, check=True).stdout.strip()


def run_outcomes(out):
    """name -> outcome of one cargo-mutants run (its -o directory)."""
    out = Path(out) / "mutants.out"
    outcomes = {}
    for outcome in OUTCOMES:
        for name in lines(out / f"{outcome}.txt"):
            outcomes[name] = outcome
    return outcomes


def ended(out):
    try:
        end = json.loads((Path(out) / "mutants.out" / "outcomes.json").read_text())["end_time"]
        return end[:16].replace("T", " ") + " UTC"
    except (OSError, KeyError, ValueError):
        return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def read_outcome_list(path):
    """(commit, name -> outcome) of a committed outcome list."""
    text = Path(path).read_text().splitlines()
    if not text or not text[0].startswith("# commit "):
        raise SystemExit(f"{path}: the first line must be '# commit <sha>'")
    outcomes = {}
    for line in text[1:]:
        if line.strip() and not line.startswith("#"):
            outcome, _, name = line.partition("\t")
            if outcome not in OUTCOMES or not name:
                raise SystemExit(f"{path}: not 'outcome<TAB>mutant': {line!r}")
            outcomes[name] = outcome
    return text[0].removeprefix("# commit ").strip(), outcomes


def write_outcome_list(path, commit, outcomes, ended=None):
    body = [f"# commit {commit}",
            "# The outcome of every mutant of the crate on that commit's tree "
            "(scripts/mutants_report.py)." if ended is None else
            "# One part of a run of all the crate's mutants on that commit's tree "
            "(scripts/mutants.sh --part).",
            *([f"# ended {ended}"] if ended else [])]
    body += [f"{outcomes[n]}\t{n}" for n in sorted(outcomes, key=position_key)]
    Path(path).write_text("\n".join(body) + "\n")


def position_key(name):
    m = re.match(r"^([^:]+):(\d+):(\d+):(.*)$", name)
    return (m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)) if m else (name, 0, 0, "")


def new_to_old_lines(patch):
    """For each file the patch changes: (old path, the patch's hunks as (new start, new
    count, old start, old count)); a line of the new file outside every hunk's new lines
    is an unchanged line, moved by the hunks before it."""
    files, current = {}, None
    old_path = None
    for line in Path(patch).read_text().splitlines():
        if line.startswith("--- "):
            old_path = None if line[4:] == "/dev/null" else line[4:].removeprefix("a/")
        elif line.startswith("+++ "):
            new = line[4:].removeprefix("b/")
            current = None if new == "/dev/null" else new
            if current:
                files[current] = (old_path, [])
        elif line.startswith("@@") and current:
            m = re.match(r"@@ -(\d+)(?:,(\d+))? \+(\d+)(?:,(\d+))? @@", line)
            old_start, old_count, new_start, new_count = (
                int(m.group(1)), int(m.group(2) or 1), int(m.group(3)), int(m.group(4) or 1))
            files[current][1].append((new_start, new_count, old_start, old_count))
    return files


def old_line(hunks, line):
    """The old line of new line `line`, or None if the patch changed it (a zero-context
    patch, `git diff -U0`: a hunk holds changed lines only; a count of 0 puts its start
    on the line before)."""
    shift = 0
    for new_start, new_count, old_start, old_count in hunks:
        new_first = new_start if new_count else new_start + 1
        old_first = old_start if old_count else old_start + 1
        if line < new_first:
            break
        if line < new_first + new_count:
            return None
        shift = (old_first + old_count) - (new_first + new_count)
    return line + shift


def merge(base, base_commit, patch, diff_run, now_list):
    """Every mutant of `now_list` with an outcome (see the module docs), and the ones that
    could not be placed."""
    changed = new_to_old_lines(patch)
    placed, unplaced = {}, []
    for name in now_list:
        if name in diff_run:
            placed[name] = diff_run[name]
            continue
        m = re.match(r"^([^:]+):(\d+):(\d+):(.*)$", name)
        if not m:
            unplaced.append(name)
            continue
        path, line, col, rest = m.group(1), int(m.group(2)), m.group(3), m.group(4)
        old_path, old = path, line
        if path in changed:
            old_path, hunks = changed[path]
            old = old_line(hunks, line) if old_path else None
        then = f"{old_path}:{old}:{col}:{rest}" if old else None
        if then in base:
            placed[name] = base[then]
        else:
            unplaced.append(name)
    return placed, unplaced


def ended_part(path):
    """When a part's run ended (its '# ended' line)."""
    for line in Path(path).read_text().splitlines():
        if line.startswith("# ended "):
            return line.removeprefix("# ended ")
    raise SystemExit(f"{path}: no '# ended' line")


def src_tree(commit, crate, root=ROOT):
    """The git tree of CRATE/src at `commit`."""
    return subprocess.run(["git", "rev-parse", f"{commit}:{crate}/src"], cwd=root,
                          capture_output=True, text=True, check=True).stdout.strip()


def assemble(crate, parts_dir, now_list, root=ROOT):
    """(commits, name -> outcome) of a run in parts, or a message saying what is left."""
    parts = {}
    for path in sorted(Path(parts_dir).glob("*-of-*.tsv")):
        m = re.fullmatch(r"(\d+)-of-(\d+)\.tsv", path.name)
        if not m:
            raise SystemExit(f"{path}: a part is named K-of-N.tsv")
        parts[(int(m.group(1)), int(m.group(2)))] = read_outcome_list(path)
    counts = {n for _, n in parts}
    if len(counts) > 1:
        raise SystemExit(f"{parts_dir}: parts of different splits {sorted(counts)}: keep one")
    if not parts:
        return None, f"{crate}: no part has run"
    n = counts.pop()
    left = [k for k in range(n) if (k, n) not in parts]
    if left:
        return None, (f"{crate}: {n - len(left)} of {n} parts done; left: "
                      + ", ".join(f"--part {k}/{n}" for k in left))
    head = src_tree("HEAD", crate, root)
    stale = [f"{k}/{n} at {c[:7]}" for (k, _), (c, _) in sorted(parts.items())
             if src_tree(c, crate, root) != head]
    if stale:
        raise SystemExit(f"{crate}: parts run on another {crate}/src than HEAD's: "
                         + ", ".join(stale) + ": run them again")
    outcomes = {}
    for (k, _), (_, part) in sorted(parts.items()):
        twice = set(part) & set(outcomes)
        if twice:
            raise SystemExit(f"{crate}: part {k}/{n} repeats mutants of another: {sorted(twice)[:3]}")
        outcomes.update(part)
    missing, extra = sorted(set(now_list) - set(outcomes)), sorted(set(outcomes) - set(now_list))
    if missing or extra:
        raise SystemExit(f"{crate}: the parts do not cover the mutants of HEAD exactly: "
                         f"{len(missing)} without an outcome {missing[:3]}, "
                         f"{len(extra)} not listed now {extra[:3]}")
    commits = sorted({c for c, _ in parts.values()})
    return commits, outcomes


def report(crate, outcomes, scope, commit, when, path, listed=False):
    argued = {}
    for line in lines(ROOT / "docs/testing/equivalent.txt"):
        if not line.startswith("#"):
            name, _, why = line.partition("\t")
            argued[name.strip()] = why.strip()
    of = lambda o: sorted((n for n, v in outcomes.items() if v == o), key=position_key)  # noqa: E731
    caught, missed, timeout, unviable = of("caught"), of("missed"), of("timeout"), of("unviable")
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
    shown = commit[:7] + (" + uncommitted changes" if "uncommitted" in commit else "")
    text = [
        f"# Mutation testing: {crate}",
        "",
        f"Written by `scripts/mutants.sh` ({scope}), {when}, on the tree of `{shown}`"
        + (f"; the outcome of each mutant: [`{crate}.mutants.tsv`]({crate}.mutants.tsv)."
           if listed else "."),
        "",
        "| mutants | caught | timeouts | missed | of them killed elsewhere | of them equivalent "
        "| unviable | score |",
        "|---|---|---|---|---|---|---|---|",
        f"| {len(outcomes)} | {len(caught)} | {len(timeout)} | {len(missed)} "
        f"| {len(elsewhere)} | {len(equivalent)} | {len(unviable)} "
        f"| {100 * score:.1f} % of {judged} non-equivalent |",
        "",
    ]
    files = sorted({m.split(":")[0] for m in outcomes})
    text += ["| file | caught (and timeouts) | missed | unviable |", "|---|---|---|---|"]
    for f in files:
        n = lambda ms: sum(m.startswith(f + ":") for m in ms)  # noqa: E731
        text.append(f"| `{f}` | {n(caught) + n(timeout)} | {n(missed)} | {n(unviable)} |")
    text.append("")
    if missed:
        text += ["Missed:", ""]
        text += [f"- `{m}`: {why[m] or '**NOT ARGUED**'}" for m in missed]
        text.append("")
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(text))
    print(f"{crate}: {100 * score:.1f} % of {judged} non-equivalent mutants caught; "
          f"{len(open_)} missed and not argued; wrote {path}")
    return 1 if open_ else 0


def main(argv):
    if len(argv) in (5, 6) and argv[0] == "run":
        crate, out, scope, path = argv[1:5]
        outcomes = run_outcomes(out)
        commit = os.environ.get("MUTANTS_COMMIT") or head_commit()
        if len(argv) == 6:
            if "uncommitted" in commit:
                raise SystemExit("a full run's outcomes need a committed tree: commit first")
            write_outcome_list(argv[5], commit, outcomes)
        return report(crate, outcomes, scope, commit, f"the run ended {ended(out)}", path,
                      listed=len(argv) == 6)
    if len(argv) == 8 and argv[0] == "merge":
        crate, base_list, patch, out, now_file, path, outcomes_path = argv[1:8]
        base_commit, base = read_outcome_list(base_list)
        now_list = [l for l in lines(Path(now_file))]
        placed, unplaced = merge(base, base_commit, patch, run_outcomes(out), now_list)
        if unplaced:
            print(f"{crate}: {len(unplaced)} mutants have no outcome (neither on a changed line "
                  f"nor found at {base_commit[:7]}):", file=sys.stderr)
            for name in unplaced:
                print(f"  {name}", file=sys.stderr)
            return 2
        commit = os.environ.get("MUTANTS_COMMIT") or head_commit()
        if "uncommitted" in commit:
            raise SystemExit("a merged report needs a committed tree: commit first")
        write_outcome_list(outcomes_path, commit, placed)
        rerun = sum(1 for n in placed if n in run_outcomes(out))
        scope = (f"all mutants: the {len(placed) - rerun} on lines unchanged since "
                 f"`{base_commit[:7]}` as they were there, the {rerun} on changed lines "
                 f"run again with --in-diff")
        ran = (Path(out) / "mutants.out" / "outcomes.json").exists()
        when = f"the --in-diff run ended {ended(out)}" if ran else "with nothing to run again"
        return report(crate, placed, scope, commit, when, path, listed=True)
    if len(argv) == 2 and argv[0] == "missed":
        _, outcomes = read_outcome_list(argv[1])
        names = sorted(n for n, o in outcomes.items() if o == "missed")
        print("|".join("^" + re.escape(n) + "$" for n in names))
        return 0
    if len(argv) == 6 and argv[0] == "rejudge":
        crate, listed, out, path, base_commit = argv[1:6]
        commit, outcomes = read_outcome_list(listed)
        again = run_outcomes(out)
        stray = sorted(set(again) - set(outcomes))
        if stray:
            raise SystemExit(f"{crate}: judged again but not in {listed}: {stray}")
        was_missed = sum(1 for n in again if outcomes[n] == "missed")
        others = (f" (and {len(again) - was_missed} caught ones whose names --re also "
                  f"matched)" if len(again) > was_missed else "")
        outcomes.update(again)
        write_outcome_list(listed, commit, outcomes)
        scope = (f"all mutants: the run at `{base_commit[:7]}` merged with --in-diff of what "
                 f"changed since, then the {was_missed} missed judged again with --re{others}")
        return report(crate, outcomes, scope, commit, f"the --re run ended {ended(out)}", path,
                      listed=True)
    if len(argv) == 3 and argv[0] == "part":
        out, path = argv[1:3]
        commit = os.environ.get("MUTANTS_COMMIT") or head_commit()
        if "uncommitted" in commit:
            raise SystemExit("a part of a full run needs a committed tree: commit first")
        outcomes = run_outcomes(out)
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        write_outcome_list(path, commit, outcomes, ended=ended(out))
        tally = {o: sum(v == o for v in outcomes.values()) for o in OUTCOMES}
        print(f"{path}: " + ", ".join(f"{v} {o}" for o, v in tally.items()))
        return 0
    if len(argv) == 6 and argv[0] == "parts":
        crate, parts_dir, now_file, path, outcomes_path = argv[1:6]
        commits, outcomes = assemble(crate, parts_dir, lines(Path(now_file)))
        if commits is None:
            print(outcomes)
            return 3
        commit = head_commit()
        write_outcome_list(outcomes_path, commit, outcomes)
        at = ", ".join(f"`{c[:7]}`" for c in commits)
        n = len(list(Path(parts_dir).glob("*-of-*.tsv")))
        scope = (f"all mutants, in {n} parts run at {at} (each with the {crate}/src of "
                 f"`{commit[:7]}`)")
        return report(crate, outcomes, scope, commit, f"the last part ended "
                      f"{max(ended_part(p) for p in Path(parts_dir).glob('*-of-*.tsv'))}",
                      path, listed=True)
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
