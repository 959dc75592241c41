"""The source-code FMUs (target/fmu-source/, packed by scripts/check-sources.sh) as the
importers that compile FMUs build them, from their descriptions alone (the FMU with its
binaries removed):

- fmpy's own source build (`fmpy.build.build_platform_binary`, fmpy 0.3.32: CMake over
  FMI 2.0's <SourceFiles> or FMI 3.0's buildDescription.xml), then `fmpy.validation`
  (no problem), and the 16 closed loops equal to the native libraries' (target/fmu/)
  bit for bit, both standards: every exchanged value's digest through the C host
  (master/c-host, `run` and `run3`), and the nominal loop through fmpy's Gauss–Seidel
  master too, every sample;
- a second, independent consumer of buildDescription.xml, fmi-bd2cmake (PyPI) with
  CMake, for the FMI 3.0 FMUs: the same.

A thin client: fmpy, CMake, the C host and the FMUs do the work; this only builds, runs
and compares.
"""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.build import build_platform_binary
from fmpy.validation import validate_fmu

from crane_master import CASES, METHODS, ROOT, recorded, run_gauss_seidel
from platform_runs import run, values_of

SOURCE_DIR = ROOT / "target" / "fmu-source"
HEADERS = ROOT / "modelDescription" / "headers"
IDS = ["fmu_plant", "fmu_controller"]
HOST = [str(ROOT / "target" / "c-host" / "host")]
# fmpy runs `cmake`; the venv's (PyPI's cmake) is beside this interpreter.
os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"


def source_only(standard, model, into):
    """The source-code FMU of `model` unpacked into `into` without binaries/."""
    fmu = SOURCE_DIR / ("fmi3" if standard == 3 else "") / f"{model}.fmu"
    if not fmu.exists():
        pytest.fail(f"{fmu} is missing: run scripts/check-sources.sh")
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            if not name.startswith("binaries/"):
                z.extract(name, into)
    return into


def zip_dir(directory, out):
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(Path(directory).rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(directory).as_posix())


def built_by_fmpy(standard, tmp):
    """Both FMUs of `standard`, built by fmpy from their sources: as .fmu files in the
    layout of target/fmu/ (FMI 3.0 under fmi3/), and the directory they are unpacked in
    (<id>/ with its binaries, for the C host)."""
    out, unpacked = tmp / "fmpy", tmp / f"src{standard}"
    for model in IDS:
        unzipdir = source_only(standard, model, unpacked / model)
        build = tmp / f"build{standard}" / model
        build.mkdir(parents=True)
        build_platform_binary(unzipdir, build_dir=build)
        zip_dir(unzipdir, out / ("fmi3" if standard == 3 else "") / f"{model}.fmu")
    return out, unpacked


def built_by_bd2cmake(tmp):
    """Both FMI 3.0 FMUs built by fmi-bd2cmake's CMakeLists.txt and CMake: as .fmu files
    and unpacked, as built_by_fmpy."""
    out = tmp / "bd2cmake"
    for model in IDS:
        unzipdir = source_only(3, model, tmp / "bd" / model)
        subprocess.run([sys.executable, "-m", "fmi_bd2cmake.cli"], cwd=unzipdir, check=True,
                       capture_output=True)
        subprocess.run(["cmake", "-S", ".", "-B", "build", f"-DFMI_HEADERS_DIR={HEADERS}",
                        "-DCMAKE_BUILD_TYPE=Release"], cwd=unzipdir, check=True, capture_output=True)
        subprocess.run(["cmake", "--build", "build"], cwd=unzipdir, check=True, capture_output=True)
        subprocess.run(["cmake", "--install", "build"], cwd=unzipdir, check=True, capture_output=True)
        shutil.rmtree(unzipdir / "build")
        libraries = list((unzipdir / "binaries").rglob(f"{model}.so"))
        assert [p.parent.name for p in libraries] == ["x86_64-linux"], libraries
        (unzipdir / "CMakeLists.txt").unlink()
        zip_dir(unzipdir, out / "fmi3" / f"{model}.fmu")
    return out, tmp / "bd"


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def fmpy_build(request, tmp_path_factory):
    return request.param, built_by_fmpy(request.param, tmp_path_factory.mktemp("fmpy"))


def same(a, b):
    return all(np.array_equal(a[n], b[n], equal_nan=True) for n in a.dtype.names)


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    """The native FMI 2.0 FMUs (target/fmu/) unpacked for the C host, which
    master/c-host/build.sh builds if it is not there yet."""
    if not Path(HOST[0]).exists():
        subprocess.run([str(ROOT / "master" / "c-host" / "build.sh")], check=True)
    into = tmp_path_factory.mktemp("native")
    for model in IDS:
        with zipfile.ZipFile(ROOT / "target" / "fmu" / f"{model}.fmu") as z:
            z.extractall(into / model)
    return into


def loops_differing(native, built, standard):
    """The (case, method) whose digest through the C host differs between the native
    FMI 2.0 libraries and the ones built here (FMI 3.0: through `run3`)."""
    command = "run3" if standard == 3 else "run"
    return [
        (case, method)
        for case in CASES
        for method in METHODS
        if run(HOST, native, [], values_of(case, method))
        != run(HOST, built, [], values_of(case, method), command)
    ]


def test_fmpy_builds_the_sources_and_validates_them(fmpy_build):
    standard, (directory, _) = fmpy_build
    for model in IDS:
        fmu = directory / ("fmi3" if standard == 3 else "") / f"{model}.fmu"
        with zipfile.ZipFile(fmu) as z:
            built = [n for n in z.namelist() if n.startswith("binaries/")]
        assert built == [f"binaries/{'x86_64-linux' if standard == 3 else 'linux64'}/{model}.so"], built
        assert validate_fmu(str(fmu)) == [], f"{fmu}: fmpy's validation"


def test_fmpy_source_builds_run_the_16_loops_bit_for_bit(fmpy_build, native):
    standard, (directory, unpacked) = fmpy_build
    assert loops_differing(native, unpacked, standard) == [], \
        f"FMI {standard}.0 source builds differ from the native libraries"
    assert same(run_gauss_seidel("nominal", "proposed_eps4", standard=standard, fmu_dir=directory),
                recorded("nominal", "proposed_eps4", standard)), "through fmpy's master"


def test_fmi_bd2cmake_builds_the_fmi3_sources_and_they_run_bit_for_bit(tmp_path, native):
    directory, unpacked = built_by_bd2cmake(tmp_path)
    assert loops_differing(native, unpacked, 3) == []
    assert same(run_gauss_seidel("nominal", "proposed_eps4", standard=3, fmu_dir=directory),
                recorded("nominal", "proposed_eps4", 3)), "through fmpy's master"
