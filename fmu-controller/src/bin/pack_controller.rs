//! Packs the controller FMU: `cargo run --release -p fmu-controller --features pack --bin pack_controller -- <libfmu_controller.so> <out.fmu>`.

use fmu_controller::ControllerFmu;

fn main() {
    model_description::cli::<ControllerFmu>(env!("CARGO_MANIFEST_DIR"));
}
