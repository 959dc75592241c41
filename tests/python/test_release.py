"""The release (scripts/release.sh target/dist, run by scripts/test.sh before pytest):
every FMU carries the six platforms' binaries in its standard's folders and its sources
(a source-code FMU: FMI 2.0 <SourceFiles>, FMI 3.0 buildDescription.xml) and passes
fmpy's validation and fmutool's checks, SHA256SUMS covers every file and matches, an SBOM per library names
what is linked into it, and the packer refuses a binary for the wrong platform by name
and reason."""

import hashlib
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import supported_platforms
from fmpy.validation import validate_fmu

from conftest import ROOT

DIST = ROOT / "target" / "dist"
FMUS = ["fmu_plant.fmu", "fmu_controller.fmu", "fmi3/fmu_plant.fmu", "fmi3/fmu_controller.fmu"]


@pytest.fixture(scope="module")
def dist():
    if not (DIST / "SHA256SUMS").exists():
        pytest.fail(f"{DIST} is missing: run scripts/release.sh target/dist")
    return DIST


# (folder, suffix) of each platform's library, in the packer's order.
PLATFORMS = {
    "fmi2": [("linux64", ".so"), ("aarch64-linux", ".so"), ("aarch32-linux", ".so"),
             ("win64", ".dll"), ("darwin64", ".dylib"), ("aarch64-darwin", ".dylib")],
    "fmi3": [("x86_64-linux", ".so"), ("aarch64-linux", ".so"), ("aarch32-linux", ".so"),
             ("x86_64-windows", ".dll"), ("x86_64-darwin", ".dylib"), ("aarch64-darwin", ".dylib")],
}
# The sources each FMU lists (FMI 3.0 in buildDescription.xml).
SOURCES = {
    "fmi2": ["{id}.c", "{id}.h", "crane_rt.c", "crane_rt_config.h", "fmi2.c", "wasm-rt.h"],
    "fmi3": ["buildDescription.xml", "{id}.c", "{id}.h", "crane_rt.c", "crane_rt_config.h",
             "fmi3.c", "wasm-rt.h"],
}


@pytest.mark.parametrize("name", FMUS)
def test_each_fmu_carries_six_platforms_and_its_sources_and_validates(dist, name):
    path = dist / name
    assert validate_fmu(str(path)) == []
    # fmpy 0.3.32 names the platforms it knows (not ARM Linux), and "c-code" for sources.
    assert sorted(supported_platforms(str(path))) == ["c-code", "darwin64", "linux64", "win64"]
    identifier = path.stem
    standard = "fmi3" if name.startswith("fmi3/") else "fmi2"
    with zipfile.ZipFile(path) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
        sources = sorted(n for n in z.namelist() if n.startswith("sources/"))
    assert binaries == sorted(f"binaries/{folder}/{identifier}{suffix}"
                              for folder, suffix in PLATFORMS[standard])
    assert sources == sorted(f"sources/{f.format(id=identifier)}" for f in SOURCES[standard])


@pytest.mark.parametrize("name", FMUS)
def test_fmutool_finds_no_error_in_the_release_fmus(dist, name):
    standard = "3" if name.startswith("fmi3/") else "2"
    fmutool = Path(sys.executable).parent / "fmutool"
    run = subprocess.run([str(fmutool), "-input", str(dist / name), "-check"],
                         capture_output=True, text=True)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert f"This FMU seems to be compliant with FMI-{standard}.0." in out, out
    assert f"No semantic error against the FMI-{standard} standard." in out, out
    flagged = [line for line in out.splitlines() if line.startswith(("ERROR", "WARNING"))]
    assert flagged == [], flagged


def test_the_checksums_cover_every_file_and_match(dist):
    listed = {}
    for line in (dist / "SHA256SUMS").read_text().splitlines():
        digest, name = line.split("  ", 1)
        listed[name] = digest
    files = {p.relative_to(dist).as_posix() for p in dist.rglob("*")
             if p.is_file() and p.name != "SHA256SUMS"}
    assert set(listed) == files
    assert {"crane.ssp", *FMUS, "sbom/fmu-plant.cdx.json", "sbom/fmu-controller.cdx.json"} <= files
    for name, digest in listed.items():
        assert hashlib.sha256((dist / name).read_bytes()).hexdigest() == digest, name


@pytest.mark.parametrize("crate", ["fmu-plant", "fmu-controller"])
def test_each_library_has_an_sbom_of_what_is_linked_into_it(dist, crate):
    bom = json.loads((dist / "sbom" / f"{crate}.cdx.json").read_text())
    assert bom["bomFormat"] == "CycloneDX"
    assert bom["metadata"]["component"]["name"] == crate
    names = {c["name"] for c in bom["components"]}
    # Exactly what cargo links into the library: its normal dependencies, transitively.
    tree = subprocess.run(
        ["cargo", "tree", "-e", "normal", "-p", crate, "--prefix", "none"],
        cwd=ROOT, capture_output=True, text=True, check=True)
    linked = {line.split()[0] for line in tree.stdout.splitlines() if line.strip()} - {crate}
    assert names == linked == {"crane", "fmi-export", "libm"}
    # Neither the studies' nalgebra nor the packing feature's tools.
    assert not names & {"nalgebra", "studies", "model-description", "quick-xml", "zip"}


def test_the_packer_refuses_a_binary_for_another_platform(tmp_path):
    so = ROOT / "target/x86_64-unknown-linux-gnu/ship/libfmu_plant.so"
    run = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "fmu-plant", "--features", "pack",
         "--bin", "pack_plant", "--", "--binary", f"x86_64-windows={so}", str(so),
         str(tmp_path / "wrong.fmu")],
        cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 1
    assert "WindowsX64" in run.stderr and "Elf" in run.stderr and "Pe" in run.stderr, run.stderr
    assert not (tmp_path / "wrong.fmu").exists()
