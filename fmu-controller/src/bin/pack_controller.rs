//! Packs the controller FMU: `cargo run --release -p fmu-controller --features pack --bin pack_controller -- <libfmu_controller.so> <out.fmu>`.

fn main() {
    model_description::cli::<fmu_controller::ControllerFmu>(env!("CARGO_MANIFEST_DIR"));
}
