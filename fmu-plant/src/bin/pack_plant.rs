//! Packs the plant FMU: `cargo run --release -p fmu-plant --features pack --bin pack_plant -- <libfmu_plant.so> <out.fmu>`.

fn main() {
    model_description::cli::<fmu_plant::PlantFmu>(env!("CARGO_MANIFEST_DIR"));
}
