//! Compiles the C compute floor of the plant step (`master/c-host/crane_rk4.c`) with -O2,
//! linked into this crate for `master::c_floor` and the benchmarks.

fn main() {
    println!("cargo:rerun-if-changed=c-host/crane_rk4.c");
    cc::Build::new()
        .file("c-host/crane_rk4.c")
        .opt_level(2)
        .warnings(true)
        .extra_warnings(true)
        .compile("crane_rk4");
    println!("cargo:rustc-link-lib=m");
}
