//! The `.fmu` and the `.ssp`, packed byte-reproducibly (zip): fixed entry order and
//! timestamps, no wall clock; only portable binaries ([`crate::binary`]).

pub mod archive;
pub mod sources;

use archive::zip_bytes;

use crate::binary::{self, Platform};
use crate::description::render_with_sources;
use crate::page;
use crate::source_fmu::{self, Module};
use fmi_export::Model;
use fmi_export::instance::Standard;
use std::path::Path;

/// Writes `bytes` to `out`, making its directory.
pub fn write_file(out: &Path, bytes: &[u8]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(out, bytes).map_err(|e| format!("cannot write {}: {e}", out.display()))
}

/// Packs the SSP `out` from `files`: the system structures (`*.ssd`: the default
/// `SystemStructure.ssd`, and variants of it) at the root, everything else (the FMUs,
/// the parameter sets `*.ssv`) under `resources/`, each in the order given.
pub fn pack_ssp(out: &Path, files: &[&Path]) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>)> = Vec::new();
    for p in files {
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("bad file name {}", p.display()))?;
        let bytes = std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
        let entry = if name.ends_with(".ssd") {
            name.to_string()
        } else {
            format!("resources/{name}")
        };
        entries.push((entry, bytes));
    }
    if !entries.iter().any(|(n, _)| n == "SystemStructure.ssd") {
        return Err("an SSP needs SystemStructure.ssd".into());
    }
    let entries: Vec<(&str, &[u8])> = entries
        .iter()
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    write_file(out, &zip_bytes(&entries)?)
}

/// Packs `library` (the built shared library of `M` for this machine, x86-64 Linux,
/// whose crate is at `model_dir`) and the libraries `others` built for other platforms
/// into the `.fmu` at `out` ([`fmu_bytes_for`]).
#[allow(clippy::too_many_arguments)]
pub fn pack<M: Model>(
    standard: Standard,
    library: &Path,
    others: &[(Platform, &Path)],
    out: &Path,
    model_dir: &Path,
    any_glibc: bool,
    module: Option<&Module>,
) -> Result<(), String> {
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()));
    let mut binaries = vec![(Platform::LinuxX64, read(library)?)];
    for (platform, path) in others {
        if binaries.iter().any(|(p, _)| p == platform) {
            return Err(format!("two binaries for {platform:?}"));
        }
        let bytes = read(path)?;
        // Refused by its own path (fmu_bytes_for checks every binary again).
        binary::check(*platform, standard, &bytes, any_glibc)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        binaries.push((*platform, bytes));
    }
    let binaries: Vec<(Platform, &[u8])> =
        binaries.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    let bytes = fmu_bytes_with::<M>(standard, &binaries, model_dir, any_glibc, module)
        .map_err(|e| format!("{}: {e}", library.display()))?;
    write_file(out, &bytes)
}

/// The `.fmu` of model `M` (crate at `model_dir`) around the x86-64 Linux library `so`,
/// after checking that the library needs nothing beyond the C runtime and, unless
/// `any_glibc`, no glibc newer than [`elf::GLIBC_FLOOR`]; with the digest of the sources
/// it was built from ([`sources::ENTRY`]). Entries are stored in a fixed order with the
/// zip epoch (1980-01-01) as timestamp, so the same library gives the same bytes.
pub fn fmu_bytes<M: Model>(
    so: &[u8],
    model_dir: &Path,
    any_glibc: bool,
) -> Result<Vec<u8>, String> {
    fmu_bytes_for::<M>(
        Standard::Fmi2,
        &[(Platform::LinuxX64, so)],
        model_dir,
        any_glibc,
    )
}

/// [`fmu_bytes`] for `standard` with a binary per platform, each checked by
/// [`binary::check`] and stored under the standard's platform folder (`linux64`,
/// `x86_64-linux`, `win64`, …; one library exports both standards' functions), in the
/// order of [`binary::PLATFORMS`], with the standard's XML.
pub fn fmu_bytes_for<M: Model>(
    standard: Standard,
    binaries: &[(Platform, &[u8])],
    model_dir: &Path,
    any_glibc: bool,
) -> Result<Vec<u8>, String> {
    fmu_bytes_with::<M>(standard, binaries, model_dir, any_glibc, None)
}

/// [`fmu_bytes_for`], and with `module` a source-code FMU too: its `sources/`
/// ([`source_fmu::files`]) and, under FMI 2.0, `<SourceFiles>`.
pub fn fmu_bytes_with<M: Model>(
    standard: Standard,
    binaries: &[(Platform, &[u8])],
    model_dir: &Path,
    any_glibc: bool,
    module: Option<&Module>,
) -> Result<Vec<u8>, String> {
    for (platform, bytes) in binaries {
        binary::check(*platform, standard, bytes, any_glibc)?;
    }
    let id = M::INFO.model_identifier;
    let source_entries = match module {
        Some(module) => source_fmu::files(standard, id, module)?,
        None => Vec::new(),
    };
    let source_files = match module {
        Some(_) => source_fmu::compiled_files(standard, id),
        None => Vec::new(),
    };
    let xml = render_with_sources::<M>(standard, &source_files)?;
    let docs = page::documentation::<M>(model_dir)?;
    let license = page::license_text();
    let built_from = sources::digest(model_dir)?;
    let mut binaries = binaries.to_vec();
    binaries.sort_by_key(|(platform, _)| *platform);
    let names: Vec<String> = binaries
        .iter()
        .map(|(p, _)| format!("binaries/{}/{id}{}", p.folder(standard), p.suffix()))
        .collect();
    let mut entries: Vec<(&str, &[u8])> = vec![
        ("modelDescription.xml", xml.as_bytes()),
        ("model.png", &docs.icon),
    ];
    entries.extend(
        names
            .iter()
            .map(String::as_str)
            .zip(binaries.iter().map(|(_, b)| *b)),
    );
    entries.extend([
        ("documentation/index.html", docs.html.as_bytes()),
        ("documentation/licenses/license.txt", license.as_bytes()),
        (sources::ENTRY, built_from.as_bytes()),
    ]);
    entries.extend(
        source_entries
            .iter()
            .map(|(name, bytes)| (name.as_str(), bytes.as_slice())),
    );
    zip_bytes(&entries)
}
