"""scripts/mutants_report.py: a report kept current from an earlier run of all mutants
and an --in-diff run of what changed since (merge: each mutant now takes the --in-diff
outcome on a changed line, else its earlier one through the patch's unchanged lines; a
mutant it cannot place stops it), and a run of all mutants in parts (assemble: one run
when every part ran on the same src and together they cover the mutants exactly)."""

import subprocess
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import mutants_report  # noqa: E402

OLD = "".join(f"fn f{i}() {{}}\n" for i in range(1, 21))


def patch(tmp_path, new):
    repo = tmp_path / "repo"
    (repo / "c" / "src").mkdir(parents=True)
    src = repo / "c" / "src" / "lib.rs"
    src.write_text(OLD)
    git = lambda *a: subprocess.run(["git", *a], cwd=repo, check=True,  # noqa: E731
                                    capture_output=True, text=True).stdout
    git("init", "-q")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "old")
    src.write_text(new)
    path = tmp_path / "changes.diff"
    path.write_text(git("diff", "-U0", "HEAD", "--", "c/src"))
    return path


def test_a_merge_takes_new_outcomes_on_changed_lines_and_old_ones_elsewhere(tmp_path):
    # Line 3 deleted, a line added after line 10, line 15 changed.
    lines = OLD.splitlines(keepends=True)
    new = lines[:2] + lines[3:10] + ["fn added() {}\n"] + lines[10:14] + ["fn g15() {}\n"] + lines[15:]
    diff = patch(tmp_path, "".join(new))
    base = {f"c/src/lib.rs:{i}:1: replace f{i} with ()": "caught" for i in range(1, 21)}
    base["c/src/lib.rs:12:1: replace f12 with ()"] = "missed"
    run = {"c/src/lib.rs:10:1: replace added with ()": "caught",
           "c/src/lib.rs:15:1: replace g15 with ()": "missed"}
    now = ([f"c/src/lib.rs:{i}:1: replace f{i} with ()" for i in (1, 2)]
           + [f"c/src/lib.rs:{i - 1}:1: replace f{i} with ()" for i in range(4, 11)]
           + ["c/src/lib.rs:10:1: replace added with ()"]
           + [f"c/src/lib.rs:{i}:1: replace f{i} with ()" for i in range(11, 15)]
           + ["c/src/lib.rs:15:1: replace g15 with ()"]
           + [f"c/src/lib.rs:{i}:1: replace f{i} with ()" for i in range(16, 21)])
    placed, unplaced = mutants_report.merge(base, "abc", diff, run, now)
    assert unplaced == []
    assert len(placed) == len(now) == 20
    assert placed["c/src/lib.rs:10:1: replace added with ()"] == "caught"
    assert placed["c/src/lib.rs:15:1: replace g15 with ()"] == "missed"
    # f12 sits at line 12 again (one line gone before it, one added): its old outcome.
    assert placed["c/src/lib.rs:12:1: replace f12 with ()"] == "missed"
    assert placed["c/src/lib.rs:9:1: replace f10 with ()"] == "caught"


def test_a_mutant_neither_changed_nor_found_before_is_not_placed(tmp_path):
    diff = patch(tmp_path, OLD.replace("fn f5() {}", "fn f5b() {}"))
    base = {f"c/src/lib.rs:{i}:1: replace f{i} with ()": "caught" for i in range(1, 21)}
    # Line 5 changed but the --in-diff run did not judge it; line 7's mutant is new
    # (another description), so the earlier run never had it.
    now = ["c/src/lib.rs:5:1: replace f5b with ()", "c/src/lib.rs:7:1: replace f7 with 1",
           "c/src/lib.rs:8:1: replace f8 with ()"]
    placed, unplaced = mutants_report.merge(base, "abc", diff, {}, now)
    assert placed == {"c/src/lib.rs:8:1: replace f8 with ()": "caught"}
    assert unplaced == now[:2]


def test_an_outcome_list_reads_back_what_was_written(tmp_path):
    outcomes = {"a.rs:2:1: x": "missed", "a.rs:10:5: y": "caught", "b.rs:1:1: z": "unviable"}
    path = tmp_path / "c.mutants.tsv"
    mutants_report.write_outcome_list(path, "0123456789abcdef", outcomes)
    assert mutants_report.read_outcome_list(path) == ("0123456789abcdef", outcomes)
    assert path.read_text().splitlines()[2:] == ["missed\ta.rs:2:1: x", "caught\ta.rs:10:5: y",
                                                 "unviable\tb.rs:1:1: z"]


def parts_repo(tmp_path):
    """A repository whose c/src changed once, then only its tests: (the commit before the
    change, two commits with the same c/src)."""
    repo = tmp_path / "repo"
    (repo / "c" / "src").mkdir(parents=True)
    (repo / "c" / "tests").mkdir()
    git = lambda *a: subprocess.run(["git", *a], cwd=repo, check=True,  # noqa: E731
                                    capture_output=True, text=True).stdout.strip()
    git("init", "-q")
    commits = []
    for src, test in (("old", "t"), ("new", "t"), ("new", "t2")):
        (repo / "c" / "src" / "lib.rs").write_text(src)
        (repo / "c" / "tests" / "t.rs").write_text(test)
        git("add", ".")
        git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", src + test)
        commits.append(git("rev-parse", "HEAD"))
    return repo, commits


def write_part(parts, k, n, commit, outcomes):
    mutants_report.write_outcome_list(parts / f"{k}-of-{n}.tsv", commit, outcomes,
                                      ended=f"2026-12-18 0{k}:00 UTC")


def test_a_run_in_parts_becomes_one_when_every_part_ran_on_the_same_src(tmp_path):
    repo, (_, first, second) = parts_repo(tmp_path)
    parts = tmp_path / "parts"
    parts.mkdir()
    names = [f"c/src/lib.rs:{i}:1: replace f{i} with ()" for i in range(1, 7)]
    write_part(parts, 0, 2, first, {n: "caught" for n in names[:3]})
    commits, message = mutants_report.assemble("c", parts, names, root=repo)
    assert commits is None and message == "c: 1 of 2 parts done; left: --part 1/2"
    # The second part ran after a commit that changed only the tests: still one run.
    write_part(parts, 1, 2, second, {names[3]: "missed", names[4]: "caught",
                                     names[5]: "unviable"})
    commits, outcomes = mutants_report.assemble("c", parts, names, root=repo)
    assert commits == sorted([first, second])
    assert outcomes == {**{n: "caught" for n in names[:3]}, names[3]: "missed",
                        names[4]: "caught", names[5]: "unviable"}
    assert mutants_report.ended_part(parts / "1-of-2.tsv") == "2026-12-18 01:00 UTC"


def test_a_part_on_another_src_or_a_gap_in_the_mutants_stops_the_assembly(tmp_path):
    repo, (before, first, _) = parts_repo(tmp_path)
    parts = tmp_path / "parts"
    parts.mkdir()
    names = [f"c/src/lib.rs:{i}:1: replace f{i} with ()" for i in range(1, 5)]
    write_part(parts, 0, 2, before, {n: "caught" for n in names[:2]})
    write_part(parts, 1, 2, first, {n: "caught" for n in names[2:]})
    with pytest.raises(SystemExit, match=f"parts run on another c/src than HEAD's: 0/2 at {before[:7]}"):
        mutants_report.assemble("c", parts, names, root=repo)
    write_part(parts, 0, 2, first, {names[0]: "caught"})
    with pytest.raises(SystemExit, match=r"1 without an outcome \['c/src/lib.rs:2:1"):
        mutants_report.assemble("c", parts, names, root=repo)
    write_part(parts, 0, 3, first, {names[1]: "caught"})
    with pytest.raises(SystemExit, match=r"parts of different splits \[2, 3\]"):
        mutants_report.assemble("c", parts, names, root=repo)
