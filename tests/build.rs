//! Compiles the C compute floor of the plant step (`benches/c/crane_rk4.c`) with -O2,
//! linked into this crate for `crane_fmu_tests::c_floor` and the benchmarks.

fn main() {
    println!("cargo:rerun-if-changed=benches/c/crane_rk4.c");
    cc::Build::new()
        .file("benches/c/crane_rk4.c")
        .opt_level(2)
        .warnings(true)
        .extra_warnings(true)
        .compile("crane_rk4");
    println!("cargo:rustc-link-lib=m");
}
