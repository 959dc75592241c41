//! The shipped libraries load on every x86-64 Linux since glibc 2.17 (the manylinux2014
//! floor, CentOS 7; NI Linux RT has 2.24): read from each packaged `.fmu` as auditwheel
//! reads a wheel — the `DT_NEEDED` libraries and the symbol versions of
//! `SHT_GNU_VERNEED` — they need only the C runtime and no `GLIBC_` version above 2.17.

use model_description::binary::elf::{GLIBC_FLOOR, SYSTEM_LIBRARIES, needs};
use model_description::read_entry;

#[test]
fn shipped_libraries_need_at_most_glibc_2_17_and_only_the_c_runtime() {
    for id in ["fmu_plant", "fmu_controller"] {
        let fmu = master::fmu_dir().join(format!("{id}.fmu"));
        let so = read_entry(&fmu, &format!("binaries/linux64/{id}.so"))
            .unwrap_or_else(|e| panic!("{e}: run scripts/package.sh"));
        let needs = needs(&so).unwrap();
        let (major, minor) = needs.max_glibc().expect("a GLIBC_ version");
        println!(
            "{id}.so: highest GLIBC_{major}.{minor}, NEEDED {}",
            needs.libraries.join(" ")
        );
        assert!(
            (major, minor) <= GLIBC_FLOOR,
            "{id}.so needs GLIBC_{major}.{minor}: {:?}",
            needs.versions
        );
        for library in &needs.libraries {
            assert!(
                SYSTEM_LIBRARIES.contains(&library.as_str()),
                "{id}.so needs {library}"
            );
        }
        needs.check(false).unwrap();
    }
}
