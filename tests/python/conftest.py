"""Shared paths: the packaged FMUs that scripts/package.sh writes, refused when they were
packed from other sources than those of this checkout (the packing binary's --check)."""

import functools
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
# The tools (master/'s crane-batch): release, or the test profile's with
# CRANE_TOOLS_PROFILE=dev (scripts/tools-profile.sh; scripts/test.sh sets it).
TOOLS_PROFILE = os.environ.get("CRANE_TOOLS_PROFILE", "release")
TOOLS_DIR = ROOT / "target" / {"release": "release", "dev": "debug"}[TOOLS_PROFILE]


@functools.cache
def packaged(model_identifier: str) -> str:
    path = FMU_DIR / f"{model_identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/package.sh first")
    crate = model_identifier.replace("_", "-")
    check = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", crate, "--features", "pack",
         "--bin", f"pack_{model_identifier.removeprefix('fmu_')}", "--", "--check", str(path)],
        cwd=ROOT, capture_output=True, text=True,
    )
    if check.returncode != 0:
        pytest.fail(check.stderr.strip() or f"{path}: the staleness check failed")
    return str(path)


@pytest.fixture(scope="session", autouse=True)
def packaged_fmus_are_current():
    """Every Python test runs the FMUs of these sources, or none runs."""
    packaged("fmu_plant")
    packaged("fmu_controller")


@pytest.fixture
def plant_fmu() -> str:
    return packaged("fmu_plant")


@pytest.fixture
def controller_fmu() -> str:
    return packaged("fmu_controller")
