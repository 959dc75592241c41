"""The README's reproduction table is what the code computes (the Rust runner's
Gauss–Seidel metrics, which the fmpy master equals exactly), not typed in; its variable
tables name exactly the FMUs' variables."""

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
