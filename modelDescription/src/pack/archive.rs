//! Zip archives (`.fmu`, `.ssp`), written byte-reproducibly and read by entry.

use std::io::Write;
use std::path::Path;

/// The zip of `entries` (name, bytes) in the given order, with the zip epoch
/// (1980-01-01) as every timestamp: the same entries give the same bytes.
pub fn zip_bytes(entries: &[(&str, &[u8])]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(*name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}

/// The bytes of entry `name` of the zip archive (`.fmu`, `.ssp`) at `archive`.
pub fn read_entry(archive: &Path, name: &str) -> Result<Vec<u8>, String> {
    let open =
        |e: &dyn std::fmt::Display| format!("cannot read {name} of {}: {e}", archive.display());
    let file = std::fs::File::open(archive).map_err(|e| open(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| open(&e))?;
    let mut entry = zip.by_name(name).map_err(|e| open(&e))?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).map_err(|e| open(&e))?;
    Ok(bytes)
}
