//! Which sources an FMU was built from: a digest of every file that goes into its
//! library — the workspace's `Cargo.toml` and `Cargo.lock`, and the `Cargo.toml` and
//! `src/` tree of `crane/`, `fmi-export/` and the model crate. The packer stores it in
//! the `.fmu` ([`ENTRY`]); the black-box tests compute it again from the sources at hand
//! and refuse a `.fmu` packed from other sources ("run scripts/package.sh"), so a test
//! never runs an old build without saying so.

use std::path::{Path, PathBuf};

/// Where the digest is stored in the `.fmu` (FMI 2.0.5 §2.3: `extra/` holds a tool's
/// additional data).
pub const ENTRY: &str = "extra/crane-fmu/sources.txt";

/// The workspace root above `dir`: the first ancestor holding `Cargo.lock`.
pub fn workspace_root(dir: &Path) -> Result<PathBuf, String> {
    dir.ancestors()
        .find(|d| d.join("Cargo.lock").is_file())
        .map(Path::to_path_buf)
        .ok_or(format!("no Cargo.lock above {}", dir.display()))
}

fn canonical(dir: &Path) -> Result<PathBuf, String> {
    dir.canonicalize()
        .map_err(|e| format!("cannot find {}: {e}", dir.display()))
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| e.to_string())?.path();
        if path.is_dir() {
            walk(&path, out)?;
        } else {
            out.push(path);
        }
    }
    Ok(())
}

/// The text stored in [`ENTRY`] for the model crate at `model_dir`: `sources <digest>`
/// (two FNV-1a 64-bit passes over each file's path relative to the workspace and its
/// bytes, in path order) and the number of files.
pub fn digest(model_dir: &Path) -> Result<String, String> {
    let model_dir = &canonical(model_dir)?;
    let root = workspace_root(model_dir)?;
    let mut files = vec![root.join("Cargo.toml"), root.join("Cargo.lock")];
    for krate in [
        root.join("crane"),
        root.join("fmi-export"),
        model_dir.to_path_buf(),
    ] {
        files.push(krate.join("Cargo.toml"));
        walk(&krate.join("src"), &mut files)?;
    }
    let mut named: Vec<(String, PathBuf)> = files
        .into_iter()
        .map(|f| {
            let name = f
                .strip_prefix(&root)
                .unwrap_or(&f)
                .to_string_lossy()
                .replace('\\', "/");
            (name, f)
        })
        .collect();
    named.sort();
    let (mut a, mut b) = (0xcbf2_9ce4_8422_2325_u64, 0x8422_2325_cbf2_9ce4_u64);
    for (name, path) in &named {
        let bytes =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        for byte in name.bytes().chain([0]).chain(bytes).chain([0]) {
            a = (a ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
            b = (b ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    Ok(format!(
        "sources {a:016x}{b:016x} ({} files)\n",
        named.len()
    ))
}

/// Checks that the `.fmu` at `fmu` was packed from the sources now at `model_dir`.
pub fn check_current(fmu: &Path, model_dir: &Path) -> Result<(), String> {
    let model_dir = &canonical(model_dir)?;
    let stored = super::archive::read_entry(fmu, ENTRY)?;
    let now = digest(model_dir)?;
    if stored == now.as_bytes() {
        Ok(())
    } else {
        Err(format!(
            "{} was packed from other sources than those in {} ({} there, {} here): run \
             scripts/package.sh",
            fmu.display(),
            workspace_root(model_dir)?.display(),
            String::from_utf8_lossy(&stored).trim(),
            now.trim()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_changes_with_any_source_and_only_then() {
        // A workspace in miniature: a change to any file of it changes the digest.
        let root = std::env::temp_dir().join(format!("sources-{}", std::process::id()));
        let model = root.join("fmu-x");
        for dir in ["crane/src", "fmi-export/src", "fmu-x/src/bin"] {
            std::fs::create_dir_all(root.join(dir)).unwrap();
        }
        for file in [
            "Cargo.toml",
            "Cargo.lock",
            "crane/Cargo.toml",
            "crane/src/lib.rs",
            "fmi-export/Cargo.toml",
            "fmi-export/src/lib.rs",
            "fmu-x/Cargo.toml",
            "fmu-x/src/lib.rs",
            "fmu-x/src/bin/pack.rs",
        ] {
            std::fs::write(root.join(file), file).unwrap();
        }
        let first = digest(&model).unwrap();
        assert!(first.ends_with("(9 files)\n"), "{first}");
        assert_eq!(digest(&model).unwrap(), first);
        std::fs::write(root.join("crane/src/lib.rs"), "changed").unwrap();
        let second = digest(&model).unwrap();
        assert_ne!(second, first);
        std::fs::write(root.join("README.md"), "not a source").unwrap();
        assert_eq!(digest(&model).unwrap(), second);
        std::fs::write(root.join("fmu-x/src/bin/pack.rs"), "changed").unwrap();
        assert_ne!(digest(&model).unwrap(), second);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
