//! The command line of the packing binaries.

use crate::binary::Platform;
use crate::description::render_for;
use crate::pack::{pack, sources, write_file};
use crate::{page, ssv};
use fmi_export::Model;
use fmi_export::instance::Standard;
use std::path::Path;

/// The command line of the packing binaries (`src/bin/pack_*.rs` of each model crate,
/// which pass their crate's directory): `<library.so> <out.fmu>`
/// packs a library that meets the portable floor ([`elf`]) as an FMI 2.0 FMU, with `--fmi3`
/// first as an FMI 3.0 one (`--xml` too); `--any-glibc <library.so>
/// <out.fmu>` packs one linked against this host's glibc (the benchmarks' comparison
/// build only); `--sources <module dir>` adds `sources/`, the source-code FMU
/// ([`crate::source_fmu`], from `scripts/build-sources.sh`'s module), and
/// `--write-sources <module dir> <dir>` writes that folder alone; `--xml <out.xml>` writes the XML alone; `--ssv <name> <out.ssv>` the
/// parameter set `name` of [`Model::PARAMETER_SETS`] ([`ssv`]); `--ssv-with <name>
/// <description> <out.ssv> NAME=VALUE...` a set of the values given ([`ssv::assigned`]:
/// each checked against the table, as a master would set it); `--check <file.fmu>` fails unless the `.fmu` was packed from
/// the sources now in the workspace ([`sources`]); `--docs <dir>` writes the FMU's
/// `documentation/index.html` and `model.png` into `dir` ([`page`]).
pub fn cli<M: Model>(model_dir: &str) {
    let sets = M::PARAMETER_SETS;
    let model_dir = Path::new(model_dir);
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let standard = if args.first().is_some_and(|a| a == "--fmi3") {
        args.remove(0);
        Standard::Fmi3
    } else {
        Standard::Fmi2
    };
    let result = match args.as_slice() {
        [flag, xml] if flag == "--xml" => render_for::<M>(standard).and_then(|text| {
            std::fs::write(xml, text).map_err(|e| format!("cannot write {xml}: {e}"))
        }),
        [flag, name, out] if flag == "--ssv" => sets
            .iter()
            .find(|set| set.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = sets.iter().map(|set| set.name).collect();
                format!("no parameter set {name:?}: the sets are {known:?}")
            })
            .and_then(|set| ssv::render(set.name, set.description, &(set.values)()))
            .and_then(|text| {
                std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}"))
            }),
        [flag, name, description, out, assignments @ ..] if flag == "--ssv-with" => {
            ssv::assigned::<M>(assignments)
                .and_then(|model| ssv::render(name, description, &model))
                .and_then(|text| {
                    std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}"))
                })
        }
        [flag, fmu] if flag == "--check" => sources::check_current(Path::new(fmu), model_dir),
        [flag, module, dir] if flag == "--write-sources" => {
            write_sources::<M>(standard, module, dir)
        }
        [flag, dir] if flag == "--docs" => page::documentation::<M>(model_dir).and_then(|docs| {
            let dir = Path::new(dir);
            write_file(&dir.join("documentation/index.html"), docs.html.as_bytes())?;
            write_file(&dir.join("model.png"), &docs.icon)
        }),
        [.., library, out] if !library.starts_with("--") => {
            let flags = &args[..args.len() - 2];
            pack_command::<M>(standard, flags, library, out, model_dir)
        }
        _ => Err(
            "usage: [--fmi3] [--any-glibc] [--sources <module dir>] [--binary <platform>=<library>]... <library.so> \
                  <out.fmu> | [--fmi3] --xml <out.xml> | --ssv <name> <out.ssv> | \
                  --ssv-with <name> <description> <out.ssv> NAME=VALUE... | \
                  --check <file.fmu> | --docs <dir> | [--fmi3] --write-sources <module dir> <dir>"
                .into(),
        ),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

/// `[--fmi3] --write-sources <module dir> <dir>`: the FMU's `sources/` alone, into `dir`.
fn write_sources<M: Model>(standard: Standard, module: &str, dir: &str) -> Result<(), String> {
    let id = M::INFO.model_identifier;
    let module = crate::source_fmu::Module::read(Path::new(module), id)?;
    for (name, bytes) in crate::source_fmu::files(standard, id, &module)? {
        let name = name.strip_prefix("sources/").unwrap_or(&name);
        write_file(&Path::new(dir).join(name), &bytes)?;
    }
    Ok(())
}

/// `[--any-glibc] [--binary <platform>=<library>]... <library.so> <out.fmu>`.
fn pack_command<M: Model>(
    standard: Standard,
    flags: &[String],
    library: &str,
    out: &str,
    model_dir: &Path,
) -> Result<(), String> {
    let mut any_glibc = false;
    let mut module = None;
    let mut others: Vec<(Platform, &Path)> = Vec::new();
    let mut flags = flags.iter();
    while let Some(flag) = flags.next() {
        match flag.as_str() {
            "--any-glibc" => any_glibc = true,
            "--sources" => {
                let dir = flags.next().ok_or("--sources needs <module dir>")?;
                let id = M::INFO.model_identifier;
                module = Some(crate::source_fmu::Module::read(Path::new(dir), id)?);
            }
            "--binary" => {
                let spec = flags.next().ok_or("--binary needs <platform>=<library>")?;
                let (platform, path) = spec
                    .split_once('=')
                    .ok_or_else(|| format!("--binary {spec}: expected <platform>=<library>"))?;
                others.push((Platform::named(platform)?, Path::new(path)));
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    pack::<M>(
        standard,
        Path::new(library),
        &others,
        Path::new(out),
        model_dir,
        any_glibc,
        module.as_ref(),
    )
}
