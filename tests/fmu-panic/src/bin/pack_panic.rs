//! Packs the test-only FMU: `cargo run --release -p fmu-panic --features pack --bin pack_panic -- <libfmu_panic.so> <out.fmu>`.

fn main() {
    model_description::cli::<fmu_panic::PanicFmu>(env!("CARGO_MANIFEST_DIR"));
}
