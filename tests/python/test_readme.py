"""The README's reproduction table is what the code computes (the Rust runner's
Gauss–Seidel metrics, which the fmpy master equals exactly), not typed in; its variable
tables name exactly the FMUs' variables."""

import os
import re
from pathlib import Path

import pytest
from fmpy import read_model_description

import reference
from conftest import packaged
from crane_master import CASES, METHODS
from run_cases import format_table, table_cells

README = Path(__file__).resolve().parents[2] / "README.md"
BEGIN, END = "<!-- table: begin -->", "<!-- table: end -->"


def test_readme_table_is_current():
    text = README.read_text()
    block = text[text.index(BEGIN) + len(BEGIN): text.index(END)].strip()
    expected = format_table(table_cells({(c, m): reference.metrics(c, m, "gs") for c in CASES for m in METHODS}))
    assert block == expected, "README.md table is stale: paste out/table.md's table between the markers"


def readme_variables(title):
    """The backticked names in the README's variable table under **`title`**."""
    text = README.read_text()
    start = text.index(f"**`{title}`**")
    table = text[start: text.index("\n\n", text.index("| kind |", start))]
    names = set()
    for row in table.splitlines()[2:]:
        names |= set(re.findall(r"`([A-Za-z_][A-Za-z0-9_]*(?:\([A-Za-z_]+\))?)`", row.split("|")[2]))
    return names


@pytest.mark.parametrize("fmu", ["fmu_plant", "fmu_controller"])
def test_readme_variable_tables_name_every_variable(fmu):
    md = read_model_description(packaged(fmu))
    assert readme_variables(fmu) == {v.name for v in md.modelVariables}


def readme_spans():
    """Every backticked span of the README, a span broken over lines joined by a space."""
    text = re.sub(r"^```.*?^```", "", README.read_text(), flags=re.S | re.M)
    return [" ".join(s.split()) for s in re.findall(r"`([^`]+)`", text)]


def test_every_path_the_readme_names_exists():
    root = README.parent
    tops = ("scripts/", "tests/", "docs/", "crane/", "studies/", "master/", "charts/",
            "fmi-export/", "fmu-plant/", "fmu-controller/", "modelDescription/", ".ci/")
    missing = []
    for span in readme_spans():
        for word in span.split():
            # A path as written: no placeholder (<…>, [...], SPEC, DIR), no glob.
            if word.startswith(tops) and not re.search(r"[<>\[\]*{}]|[A-Z]{3,}", word):
                if not (root / word.rstrip(".,;:)")).exists():
                    missing.append(word)
    assert missing == [], f"the README names paths that do not exist: {missing}"


def test_every_script_the_readme_runs_is_executable():
    """Each `scripts/*.sh` a span starts with, as a user would run it."""
    root = README.parent
    scripts = {w for s in readme_spans() for w in s.split()[:1] if re.fullmatch(r"scripts/[\w-]+\.sh", w)}
    assert len(scripts) >= 15, scripts
    for script in scripts:
        # One that is sourced (scripts/lib.sh) has no interpreter line and is not run.
        if (root / script).read_text().startswith("#!"):
            assert os.access(root / script, os.X_OK), f"{script} is not executable"


def test_every_cargo_command_the_readme_shows_names_a_real_package_target_and_feature():
    import json
    import subprocess
    meta = json.loads(subprocess.run(
        ["cargo", "metadata", "--no-deps", "--format-version", "1"], cwd=README.parent,
        capture_output=True, text=True, check=True).stdout)
    packages = {p["name"]: p for p in meta["packages"]}
    wrong = []
    commands = [s for s in readme_spans() if s.startswith("cargo ")]
    assert len(commands) >= 5, commands
    for command in commands:
        words = command.split()
        def after(flag):
            return [words[i + 1] for i, w in enumerate(words[:-1]) if w == flag]
        for name in after("-p"):
            if name not in packages:
                wrong.append(f"{command}: no package {name}")
                continue
            targets = {(k, t["name"]) for t in packages[name]["targets"] for k in t["kind"]}
            for kind, flag in (("bin", "--bin"), ("bench", "--bench")):
                for target in after(flag):
                    if (kind, target) not in targets:
                        wrong.append(f"{command}: {name} has no {kind} {target}")
            for feature in after("--features"):
                if feature not in packages[name]["features"]:
                    wrong.append(f"{command}: {name} has no feature {feature}")
    assert wrong == [], "\n".join(wrong)
