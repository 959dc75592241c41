"""Builds a source-code FMU's library from what its own description lists, as an
importer that compiles FMUs does: FMI 2.0's <SourceFiles> in modelDescription.xml, or
FMI 3.0's sources/buildDescription.xml (its source files, include directories,
preprocessor definitions and language). Nothing else of the FMU is used: only
modelDescription.xml and sources/ are unpacked. A thin driver of the C compiler.

Usage: python source_build.py FMU OUT --cc CC [--flag F]... [--platform P] [--static]
                               [--compiler-defaults]
  writes OUT/<id>/modelDescription.xml, OUT/<id>/sources/ and the library
  OUT/<id>/binaries/P/<id>.so (P: linux64 unless given), compiled with
  CC -std=c99 -pedantic -Wall -Werror F... (--compiler-defaults: CC F... alone, the
  compiler's own language mode, e.g. GCC's GNU C, which contracts a*b+c where it may);
  with --static, the objects compiled with FMI2_FUNCTION_PREFIX / FMI3_FUNCTION_PREFIX =
  <id>_ into OUT/<id>/lib<id>.a instead; with --into-fmu FILE, also a copy of FMU whose
  binaries/P/<id>.so is the library built here (for the black-box suites).
"""

import argparse
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HEADERS = Path(__file__).resolve().parents[2] / "modelDescription" / "headers"


def description(fmu, out):
    """Unpacks modelDescription.xml and sources/ of FMU into OUT/<id>/; returns the
    directory, the model identifier, the FMI version, and what to compile."""
    with zipfile.ZipFile(fmu) as z:
        md = ET.fromstring(z.read("modelDescription.xml"))
        version = md.get("fmiVersion")
        interface = md.find("CoSimulation")
        if interface is None:
            sys.exit(f"{fmu}: no <CoSimulation>")
        model = interface.get("modelIdentifier")
        root = Path(out) / model
        if root.exists():
            shutil.rmtree(root)
        for name in z.namelist():
            if name == "modelDescription.xml" or name.startswith("sources/"):
                z.extract(name, root)
    sources = root / "sources"
    build = {"files": [], "includes": [sources], "defines": [], "options": []}
    bd = sources / "buildDescription.xml"
    if version.startswith("3"):
        if not bd.exists():
            sys.exit(f"{fmu}: FMI 3.0 without sources/buildDescription.xml")
        config = ET.parse(bd).getroot().find("BuildConfiguration")
        if config is None or config.get("modelIdentifier") != model:
            sys.exit(f"{fmu}: no BuildConfiguration for {model}")
        for fileset in config.findall("SourceFileSet"):
            if fileset.get("language", "C99") != "C99":
                sys.exit(f"{fmu}: language {fileset.get('language')}, not C99")
            build["files"] += [sources / f.get("name") for f in fileset.findall("SourceFile")]
            build["includes"] += [sources / d.get("name") for d in fileset.findall("IncludeDirectory")]
            for d in fileset.findall("PreprocessorDefinition"):
                build["defines"].append(d.get("name") + ("=" + d.get("value") if d.get("value") else ""))
            build["options"] += (fileset.get("compilerOptions") or "").split()
    else:
        listed = interface.find("SourceFiles")
        if listed is None:
            sys.exit(f"{fmu}: no <SourceFiles> in <CoSimulation>")
        build["files"] = [sources / f.get("name") for f in listed.findall("File")]
    if not build["files"]:
        sys.exit(f"{fmu}: no source file listed")
    return root, model, version, build


STRICT = ["-std=c99", "-pedantic", "-Wall", "-Werror"]


def compile_one(cc, flags, build, source, obj):
    cmd = [*cc, *flags, *build["options"],
           *[f"-D{d}" for d in build["defines"]], *[f"-I{i}" for i in build["includes"]],
           f"-I{HEADERS}", "-c", str(source), "-o", str(obj)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{done.stderr}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fmu")
    ap.add_argument("out")
    ap.add_argument("--cc", required=True)
    ap.add_argument("--flag", action="append", default=[])
    ap.add_argument("--platform", default="linux64")
    ap.add_argument("--static", action="store_true")
    ap.add_argument("--compiler-defaults", action="store_true")
    ap.add_argument("--into-fmu")
    args = ap.parse_args()
    root, model, version, build = description(args.fmu, args.out)
    cc = args.cc.split()
    flags = ([] if args.compiler_defaults else STRICT) + list(args.flag)
    if args.static:
        prefix = "FMI3_FUNCTION_PREFIX" if version.startswith("3") else "FMI2_FUNCTION_PREFIX"
        flags.append(f"-D{prefix}={model}_")
    else:
        flags.append("-fPIC")
    objects = root / "objects"
    objects.mkdir()
    objs = [objects / (s.stem + ".o") for s in build["files"]]
    with ThreadPoolExecutor(2) as pool:
        list(pool.map(lambda so: compile_one(cc, flags, build, *so), zip(build["files"], objs)))
    if args.static:
        subprocess.run(["ar", "rcs", str(root / f"lib{model}.a"), *map(str, objs)], check=True)
        print(f"built {root}/lib{model}.a from {len(objs)} files ({' '.join(cc + flags)})")
    else:
        lib = root / "binaries" / args.platform / f"{model}.so"
        lib.parent.mkdir(parents=True)
        subprocess.run([*cc, *flags, "-shared", "-o", str(lib), *map(str, objs), "-lm"], check=True)
        print(f"built {lib} from {len(objs)} files ({' '.join(cc + flags)})")
        if args.into_fmu:
            replace_binary(args.fmu, args.into_fmu, f"binaries/{args.platform}/{model}.so", lib)


def replace_binary(fmu, out, entry, lib):
    """A copy of FMU at OUT with ENTRY's bytes those of LIB (the entry must exist)."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        if entry not in src.namelist():
            sys.exit(f"{fmu} has no {entry}")
        for info in src.infolist():
            data = lib.read_bytes() if info.filename == entry else src.read(info)
            dst.writestr(info, data)
    print(f"wrote {out} with {entry} built from its sources")


if __name__ == "__main__":
    main()
