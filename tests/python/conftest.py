"""Shared paths: the packaged FMUs that scripts/package.sh writes."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"


def packaged(model_identifier: str) -> str:
    path = FMU_DIR / f"{model_identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/package.sh first")
    return str(path)


@pytest.fixture
def plant_fmu() -> str:
    return packaged("fmu_plant")


@pytest.fixture
def controller_fmu() -> str:
    return packaged("fmu_controller")
