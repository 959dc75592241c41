"""The README's reproduction table is what the code computes (the Rust runner's
Gauss–Seidel metrics, which the fmpy master equals exactly), not typed in."""

from pathlib import Path

import reference
from crane_master import CASES, METHODS
from run_cases import format_table

README = Path(__file__).resolve().parents[2] / "README.md"
BEGIN, END = "<!-- table: begin -->", "<!-- table: end -->"


def test_readme_table_is_current():
    text = README.read_text()
    block = text[text.index(BEGIN) + len(BEGIN): text.index(END)].strip()
    expected = format_table({(c, m): reference.metrics(c, m, "gs") for c in CASES for m in METHODS})
    assert block == expected, "README.md table is stale: paste out/table.md's table between the markers"
