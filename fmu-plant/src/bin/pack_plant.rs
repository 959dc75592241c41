//! Packs the plant FMU: `cargo run --release -p fmu-plant --features pack --bin pack_plant -- <libfmu_plant.so> <out.fmu>`.

use fmu_plant::PlantFmu;

fn main() {
    model_description::cli::<PlantFmu>(env!("CARGO_MANIFEST_DIR"));
}
