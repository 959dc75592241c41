//! What a shared library needs from the system that loads it, read from its ELF
//! headers the way auditwheel reads a wheel's: the libraries of its `DT_NEEDED` entries
//! and the symbol versions of its `SHT_GNU_VERNEED` section (`GLIBC_2.14`, …).
//!
//! A shipped FMU library must load on every x86-64, aarch64 and armv7 Linux since glibc
//! 2.17 (the manylinux2014 floor, CentOS 7; also Rust's own minimum, and the first glibc
//! for aarch64): it may need only the C
//! runtime's libraries ([`SYSTEM_LIBRARIES`]) and no symbol version above
//! [`GLIBC_FLOOR`] (nor `GCC_` above [`GCC_FLOOR`], for `libgcc_s`). The packer
//! checks every library it packs ([`Needs::check`]).

use object::read::elf::{ElfFile, FileHeader};

/// The libraries a shipped FMU may need: the C runtime, as in the manylinux policies.
pub const SYSTEM_LIBRARIES: [&str; 8] = [
    "libc.so.6",
    "libm.so.6",
    "libgcc_s.so.1",
    "libpthread.so.0",
    "libdl.so.2",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
    "ld-linux-armhf.so.3",
];

/// The highest `GLIBC_` symbol version a shipped library may need.
pub const GLIBC_FLOOR: (u32, u32) = (2, 17);

/// The highest `GCC_` symbol version (`libgcc_s`) a shipped library may need: that of
/// manylinux2014.
pub const GCC_FLOOR: (u32, u32) = (4, 8);

/// What a library needs from its host.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Needs {
    /// `DT_NEEDED`: the libraries it is linked against, in order.
    pub libraries: Vec<String>,
    /// `(library, version)` of every symbol version it needs, e.g.
    /// `("libc.so.6", "GLIBC_2.14")`.
    pub versions: Vec<(String, String)>,
}

/// Reads what the 64-bit or 32-bit ELF shared library `data` needs (its machine is
/// checked by [`crate::binary::check`], which reads the same file).
pub fn needs(data: &[u8]) -> Result<Needs, String> {
    match object::FileKind::parse(data) {
        Ok(object::FileKind::Elf64) => {
            needs_of::<object::elf::FileHeader64<object::Endianness>>(data)
        }
        Ok(object::FileKind::Elf32) => {
            needs_of::<object::elf::FileHeader32<object::Endianness>>(data)
        }
        _ => Err("not an ELF file".into()),
    }
}

fn needs_of<H: FileHeader<Endian = object::Endianness>>(data: &[u8]) -> Result<Needs, String> {
    let bad = |e: object::Error| format!("not a readable ELF file: {e}");
    let file = ElfFile::<H>::parse(data).map_err(bad)?;
    let endian = file.endian();
    let sections = file.elf_section_table();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();

    let dynamic = sections.dynamic_table(endian, data).map_err(bad)?;
    let mut libraries = Vec::new();
    for entry in dynamic.iter() {
        if entry.tag == object::elf::DT_NEEDED {
            libraries.push(text(dynamic.string(entry).map_err(bad)?));
        }
    }

    let mut versions = Vec::new();
    if let Some((mut needed, link)) = sections.gnu_verneed(endian, data).map_err(bad)? {
        let strings = sections.strings(endian, data, link).map_err(bad)?;
        while let Some((need, mut aux)) = needed.next().map_err(bad)? {
            let library = text(need.file(endian, strings).map_err(bad)?);
            while let Some(version) = aux.next().map_err(bad)? {
                let name = text(version.name(endian, strings).map_err(bad)?);
                versions.push((library.clone(), name));
            }
        }
    }
    Ok(Needs {
        libraries,
        versions,
    })
}

/// `(2, 17)` of `"GLIBC_2.17"` with `prefix` `"GLIBC_"`; `(2, 2)` of `"GLIBC_2.2.5"`.
fn version_of(name: &str, prefix: &str) -> Option<(u32, u32)> {
    let mut parts = name.strip_prefix(prefix)?.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.parse().ok())?;
    Some((major, minor))
}

impl Needs {
    /// The highest `GLIBC_` version needed, as `(major, minor)`.
    pub fn max_glibc(&self) -> Option<(u32, u32)> {
        self.versions
            .iter()
            .filter_map(|(_, v)| version_of(v, "GLIBC_"))
            .max()
    }

    /// Checks the portable floor: only [`SYSTEM_LIBRARIES`], no `GLIBC_` version above
    /// [`GLIBC_FLOOR`] (unless `any_glibc`, for a benchmark's host-linked build), no
    /// `GCC_` version above [`GCC_FLOOR`], and no other kind of version. The message
    /// lists every offending entry.
    pub fn check(&self, any_glibc: bool) -> Result<(), String> {
        let mut problems: Vec<String> = self
            .libraries
            .iter()
            .filter(|l| !SYSTEM_LIBRARIES.contains(&l.as_str()))
            .map(|l| format!("needs {l}, not a C runtime library"))
            .collect();
        for (library, version) in &self.versions {
            let fits = match (version_of(version, "GLIBC_"), version_of(version, "GCC_")) {
                (Some(v), _) => any_glibc || v <= GLIBC_FLOOR,
                (None, Some(v)) => v <= GCC_FLOOR,
                (None, None) => false,
            };
            if !fits {
                problems.push(format!("needs {version} of {library}"));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            let (major, minor) = GLIBC_FLOOR;
            Err(format!(
                "not loadable on glibc {major}.{minor}: {}",
                problems.join(", ")
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions_compare_by_number() {
        assert_eq!(version_of("GLIBC_2.2.5", "GLIBC_"), Some((2, 2)));
        assert_eq!(version_of("GLIBC_2.17", "GLIBC_"), Some((2, 17)));
        assert_eq!(version_of("GLIBC_2.34", "GLIBC_"), Some((2, 34)));
        assert_eq!(version_of("GCC_3.0", "GCC_"), Some((3, 0)));
        assert_eq!(version_of("GLIBC_PRIVATE", "GLIBC_"), None);
        assert!((2, 9) < GLIBC_FLOOR && (2, 18) > GLIBC_FLOOR);
    }

    #[test]
    fn this_test_binary_is_read_and_refused() {
        // Linked by the host's toolchain (glibc 2.36 here): the floor check must see
        // what it needs and refuse it; a binary built on glibc >= 2.34 needs at least
        // `__libc_start_main@GLIBC_2.34`.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let needs = needs(&exe).unwrap();
        assert!(
            needs.libraries.iter().any(|l| l == "libc.so.6"),
            "{needs:?}"
        );
        let max = needs.max_glibc().unwrap();
        assert!(max >= (2, 2), "{needs:?}");
        if max > GLIBC_FLOOR {
            let e = needs.check(false).unwrap_err();
            assert!(e.contains(&format!("GLIBC_{}.{}", max.0, max.1)), "{e}");
            needs.check(true).unwrap();
        } else {
            eprintln!("this host's glibc needs only {max:?}: refusal not exercised here");
        }
    }

    #[test]
    fn foreign_libraries_and_versions_are_refused() {
        let needs = Needs {
            libraries: vec!["libc.so.6".into(), "libstdc++.so.6".into()],
            versions: vec![
                ("libc.so.6".into(), "GLIBC_2.17".into()),
                ("libgcc_s.so.1".into(), "GCC_7.0.0".into()),
                ("libc.so.6".into(), "GLIBC_PRIVATE".into()),
            ],
        };
        let e = needs.check(true).unwrap_err();
        assert!(e.contains("libstdc++.so.6"), "{e}");
        assert!(e.contains("GCC_7.0.0"), "{e}");
        assert!(e.contains("GLIBC_PRIVATE"), "{e}");
        assert!(!e.contains("GLIBC_2.17"), "{e}");
        let fine = Needs {
            libraries: vec!["libm.so.6".into(), "libpthread.so.0".into()],
            versions: vec![("libc.so.6".into(), "GLIBC_2.14".into())],
        };
        fine.check(false).unwrap();
        assert_eq!(fine.max_glibc(), Some((2, 14)));
    }
}
