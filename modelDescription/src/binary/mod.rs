//! The binaries an FMU carries, one per platform, each read with the `object` crate
//! (ELF, PE and Mach-O alike) and checked before it is packed:
//!
//! - its format and architecture are those of its platform folder;
//! - it exports exactly the functions of the standards' headers
//!   (`modelDescription/headers/fmi2FunctionTypes.h`, `fmi3FunctionTypes.h`: one library
//!   serves both standards) and nothing else;
//! - it needs nothing beyond the platform's system libraries: on Linux the C runtime at
//!   glibc 2.17 at most ([`crate::elf`]), on Windows system DLLs only ([`WINDOWS_DLLS`]),
//!   on macOS `libSystem` only.
//!
//! A wrong binary is refused with its platform and the reason.

pub mod elf;

use fmi_export::instance::Standard;
use object::{Architecture, BinaryFormat, Object};
use std::collections::BTreeSet;

/// A platform an FMU carries a binary for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    /// x86-64 Linux (glibc 2.17 and newer).
    LinuxX64,
    /// 64-bit ARM Linux.
    LinuxArm64,
    /// 32-bit ARM Linux (armv7 hard-float): a library built from the source-code FMU's
    /// sources of one standard (`sources/`), exporting that standard's functions.
    LinuxArm32,
    /// x86-64 Windows.
    WindowsX64,
    /// x86-64 macOS.
    DarwinX64,
    /// 64-bit ARM macOS.
    DarwinArm64,
}

/// Every platform, in the order an FMU lists them.
pub const PLATFORMS: [Platform; 6] = [
    Platform::LinuxX64,
    Platform::LinuxArm64,
    Platform::LinuxArm32,
    Platform::WindowsX64,
    Platform::DarwinX64,
    Platform::DarwinArm64,
];

/// The DLLs a Windows binary may import: Windows' own (what Rust's std and the MinGW
/// C runtime link), no MinGW runtime DLL (`libgcc_s_seh-1.dll`, `libwinpthread-1.dll`)
/// that a host would lack.
pub const WINDOWS_DLLS: [&str; 8] = [
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "advapi32.dll",
];

impl Platform {
    /// The platform folder under `binaries/` of `standard` (FMI 2.0.5 §2.3 and the
    /// cross-check rules for FMI 2.0; FMI 3.0.2 §2.5.1.1, `<architecture>-<os>`).
    pub fn folder(self, standard: Standard) -> &'static str {
        match (standard, self) {
            (Standard::Fmi2, Platform::LinuxX64) => "linux64",
            (Standard::Fmi2, Platform::LinuxArm64) => "aarch64-linux",
            // FMI 2.0.5 §2.3 names no 32-bit ARM folder and takes FMI 3.0's platform
            // tuples for other platforms.
            (_, Platform::LinuxArm32) => "aarch32-linux",
            (Standard::Fmi2, Platform::WindowsX64) => "win64",
            (Standard::Fmi2, Platform::DarwinX64) => "darwin64",
            (Standard::Fmi2, Platform::DarwinArm64) => "aarch64-darwin",
            (Standard::Fmi3, Platform::LinuxX64) => "x86_64-linux",
            (Standard::Fmi3, Platform::LinuxArm64) => "aarch64-linux",
            (Standard::Fmi3, Platform::WindowsX64) => "x86_64-windows",
            (Standard::Fmi3, Platform::DarwinX64) => "x86_64-darwin",
            (Standard::Fmi3, Platform::DarwinArm64) => "aarch64-darwin",
        }
    }

    /// The shared library's file name suffix.
    pub fn suffix(self) -> &'static str {
        match self {
            Platform::LinuxX64 | Platform::LinuxArm64 | Platform::LinuxArm32 => ".so",
            Platform::WindowsX64 => ".dll",
            Platform::DarwinX64 | Platform::DarwinArm64 => ".dylib",
        }
    }

    /// The platform of a name: its FMI 3.0 folder (`x86_64-windows`, …) or its FMI 2.0
    /// one (`win64`, …).
    pub fn named(name: &str) -> Result<Self, String> {
        PLATFORMS
            .into_iter()
            .find(|p| p.folder(Standard::Fmi3) == name || p.folder(Standard::Fmi2) == name)
            .ok_or_else(|| {
                let known: Vec<&str> = PLATFORMS.iter().map(|p| p.folder(Standard::Fmi3)).collect();
                format!("unknown platform {name:?}: the platforms are {known:?}")
            })
    }

    fn format(self) -> BinaryFormat {
        match self {
            Platform::LinuxX64 | Platform::LinuxArm64 | Platform::LinuxArm32 => BinaryFormat::Elf,
            Platform::WindowsX64 => BinaryFormat::Pe,
            Platform::DarwinX64 | Platform::DarwinArm64 => BinaryFormat::MachO,
        }
    }

    fn architecture(self) -> Architecture {
        match self {
            Platform::LinuxX64 | Platform::WindowsX64 | Platform::DarwinX64 => Architecture::X86_64,
            Platform::LinuxArm64 | Platform::DarwinArm64 => Architecture::Aarch64,
            Platform::LinuxArm32 => Architecture::Arm,
        }
    }

    /// The functions a library of this platform exports in an FMU of `standard`: both
    /// standards' (one Rust library serves both), or, built from a source-code FMU's
    /// sources (armv7), the standard's own.
    fn exports(self, standard: Standard) -> BTreeSet<String> {
        let prefix = match standard {
            Standard::Fmi2 => "fmi2",
            Standard::Fmi3 => "fmi3",
        };
        standard_functions()
            .into_iter()
            .filter(|f| self != Platform::LinuxArm32 || f.starts_with(prefix))
            .collect()
    }
}

/// The functions of the standards' C headers: every `fmi2…TYPE` of
/// `fmi2FunctionTypes.h` and `fmi3…TYPE` of `fmi3FunctionTypes.h`, without `TYPE`.
pub fn standard_functions() -> BTreeSet<String> {
    let headers = [
        include_str!("../../headers/fmi2FunctionTypes.h"),
        include_str!("../../headers/fmi3FunctionTypes.h"),
    ];
    headers
        .iter()
        .flat_map(|text| text.lines())
        .filter(|line| line.trim_start().starts_with("typedef"))
        .filter_map(|line| {
            line.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .find(|word| word.starts_with("fmi") && word.ends_with("TYPE"))
                .map(|word| word.trim_end_matches("TYPE").to_string())
        })
        .filter(|name| name.starts_with("fmi2") || name.starts_with("fmi3"))
        .collect()
}

/// Checks the binary `data` for `platform` in an FMU of `standard` (module docs);
/// `any_glibc` lifts the glibc floor of a Linux binary (a benchmark's host-linked build).
pub fn check(
    platform: Platform,
    standard: Standard,
    data: &[u8],
    any_glibc: bool,
) -> Result<(), String> {
    let refuse = |why: String| Err(format!("binary for {platform:?}: {why}"));
    let file = match object::File::parse(data) {
        Ok(file) => file,
        Err(e) => return refuse(format!("not a readable object file: {e}")),
    };
    if file.format() != platform.format() || file.architecture() != platform.architecture() {
        return refuse(format!(
            "a {:?} file for {:?}, not {:?} for {:?}",
            file.format(),
            file.architecture(),
            platform.format(),
            platform.architecture()
        ));
    }
    let mut exports = BTreeSet::new();
    match file.exports() {
        Ok(found) => {
            for export in found {
                let export = match export {
                    Ok(export) => export,
                    Err(e) => return refuse(format!("unreadable exports: {e}")),
                };
                let object::NameOrOrdinal::Name(name) = export.name() else {
                    return refuse("exports a function by ordinal alone".into());
                };
                // Mach-O names carry a leading underscore.
                let name = String::from_utf8_lossy(name);
                let name = match platform.format() {
                    BinaryFormat::MachO => name.strip_prefix('_').unwrap_or(&name).to_string(),
                    _ => name.into_owned(),
                };
                exports.insert(name);
            }
        }
        Err(e) => return refuse(format!("unreadable exports: {e}")),
    }
    let expected = platform.exports(standard);
    let extra: Vec<&String> = exports.difference(&expected).collect();
    let missing: Vec<&String> = expected.difference(&exports).collect();
    if !extra.is_empty() || !missing.is_empty() {
        return refuse(format!(
            "exports {} functions, the standards have {}: {} not in the standards, {} missing \
             (first of each: {:?}, {:?})",
            exports.len(),
            expected.len(),
            extra.len(),
            missing.len(),
            extra.first(),
            missing.first()
        ));
    }
    match platform.format() {
        BinaryFormat::Elf => elf::needs(data)
            .and_then(|needs| needs.check(any_glibc))
            .or_else(refuse),
        BinaryFormat::Pe => {
            let foreign = imported_libraries(&file)?
                .into_iter()
                .filter(|dll| !WINDOWS_DLLS.contains(&dll.to_ascii_lowercase().as_str()))
                .collect::<Vec<_>>();
            if foreign.is_empty() {
                Ok(())
            } else {
                refuse(format!("imports {foreign:?}, not Windows' own DLLs"))
            }
        }
        _ => {
            let foreign = imported_libraries(&file)?
                .into_iter()
                .filter(|l| l != "/usr/lib/libSystem.B.dylib")
                .collect::<Vec<_>>();
            if !foreign.is_empty() {
                return refuse(format!("links {foreign:?}, not libSystem alone"));
            }
            // Apple silicon loads no unsigned code: an arm64 library needs at least the
            // ad-hoc signature the linker writes.
            if platform == Platform::DarwinArm64 && !has_code_signature(data)? {
                return refuse("has no code signature (LC_CODE_SIGNATURE)".into());
            }
            Ok(())
        }
    }
}

/// Whether the 64-bit Mach-O `data` carries an `LC_CODE_SIGNATURE` load command.
fn has_code_signature(data: &[u8]) -> Result<bool, String> {
    use object::macho::MachHeader64;
    use object::read::macho::MachHeader;
    let bad = |e: object::Error| format!("unreadable Mach-O load commands: {e}");
    let header = MachHeader64::<object::Endianness>::parse(data, 0).map_err(bad)?;
    let endian = header.endian().map_err(bad)?;
    let mut commands = header.load_commands(endian, data, 0).map_err(bad)?;
    while let Some(command) = commands.next().map_err(bad)? {
        if command.cmd() == object::macho::LC_CODE_SIGNATURE {
            return Ok(true);
        }
    }
    Ok(false)
}

/// The libraries whose symbols `file` imports, each once, in order.
fn imported_libraries(file: &object::File<'_>) -> Result<Vec<String>, String> {
    let mut libraries: Vec<String> = Vec::new();
    for import in file
        .imports()
        .map_err(|e| format!("unreadable imports: {e}"))?
    {
        let import = import.map_err(|e| format!("unreadable imports: {e}"))?;
        let library = String::from_utf8_lossy(import.library()).into_owned();
        if !libraries.contains(&library) {
            libraries.push(library);
        }
    }
    Ok(libraries)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_headers_define_the_119_functions_of_both_standards() {
        let functions = standard_functions();
        let fmi2 = functions.iter().filter(|f| f.starts_with("fmi2")).count();
        let fmi3 = functions.iter().filter(|f| f.starts_with("fmi3")).count();
        assert_eq!((fmi2, fmi3), (44, 75), "{functions:?}");
        for name in [
            "fmi2GetTypesPlatform",
            "fmi2DoStep",
            "fmi3GetVersion",
            "fmi3DoStep",
        ] {
            assert!(functions.contains(name), "{name}");
        }
    }

    #[test]
    fn platforms_have_the_standards_folders_and_are_found_by_either() {
        assert_eq!(Platform::WindowsX64.folder(Standard::Fmi2), "win64");
        assert_eq!(
            Platform::WindowsX64.folder(Standard::Fmi3),
            "x86_64-windows"
        );
        assert_eq!(Platform::named("win64"), Ok(Platform::WindowsX64));
        assert_eq!(Platform::named("x86_64-linux"), Ok(Platform::LinuxX64));
        assert_eq!(Platform::named("aarch64-darwin"), Ok(Platform::DarwinArm64));
        assert!(Platform::named("win32").unwrap_err().contains("win32"));
        let folders: BTreeSet<&str> = PLATFORMS.iter().map(|p| p.folder(Standard::Fmi3)).collect();
        assert_eq!(folders.len(), 6);
        assert_eq!(Platform::LinuxArm32.folder(Standard::Fmi2), "aarch32-linux");
        assert_eq!(Platform::named("aarch32-linux"), Ok(Platform::LinuxArm32));
        assert_eq!(Platform::LinuxArm32.exports(Standard::Fmi2).len(), 44);
        assert_eq!(Platform::LinuxArm32.exports(Standard::Fmi3).len(), 75);
        assert_eq!(Platform::LinuxArm64.exports(Standard::Fmi2).len(), 119);
    }

    /// A 64-bit little-endian arm64 Mach-O header with the load commands `commands`
    /// (each `(cmd, body)`), nothing else.
    fn macho(commands: &[(u32, &[u8])]) -> Vec<u8> {
        let sizes: u32 = commands.iter().map(|(_, b)| 8 + b.len() as u32).sum();
        let mut out = Vec::new();
        for word in [
            0xfeed_facf_u32,
            0x0100_000c,
            0,
            6,
            commands.len() as u32,
            sizes,
            0,
            0,
        ] {
            out.extend(word.to_le_bytes());
        }
        for (cmd, body) in commands {
            out.extend(cmd.to_le_bytes());
            out.extend((8 + body.len() as u32).to_le_bytes());
            out.extend(*body);
        }
        out
    }

    #[test]
    fn an_arm64_mac_library_is_signed_or_refused() {
        assert_eq!(has_code_signature(&macho(&[])), Ok(false));
        let uuid = (object::macho::LC_UUID.0, &[7u8; 16][..]);
        assert_eq!(has_code_signature(&macho(&[uuid])), Ok(false));
        let signature = (object::macho::LC_CODE_SIGNATURE.0, &[0u8; 8][..]);
        assert_eq!(has_code_signature(&macho(&[uuid, signature])), Ok(true));
        assert!(has_code_signature(b"not a Mach-O file").is_err());
    }

    #[test]
    fn a_binary_of_another_platform_or_none_is_refused_by_name_and_reason() {
        // This test's own executable: an x86-64 ELF, exporting none of the functions.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let e = check(Platform::WindowsX64, Standard::Fmi2, &exe, true).unwrap_err();
        assert!(
            e.contains("WindowsX64") && e.contains("Elf") && e.contains("Pe"),
            "{e}"
        );
        let e = check(Platform::LinuxArm64, Standard::Fmi2, &exe, true).unwrap_err();
        assert!(e.contains("X86_64") && e.contains("Aarch64"), "{e}");
        let e = check(Platform::LinuxX64, Standard::Fmi2, &exe, true).unwrap_err();
        assert!(e.contains("missing"), "{e}");
        let e = check(Platform::LinuxX64, Standard::Fmi2, b"not a library", true).unwrap_err();
        assert!(
            e.contains("LinuxX64") && e.contains("not a readable object file"),
            "{e}"
        );
    }
}
