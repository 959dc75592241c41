//! Packs the plant FMU: `cargo run --release -p fmu-plant --example package -- <libfmu_plant.so> <out.fmu>`.

fn main() {
    model_description::cli::<fmu_plant::PlantFmu>();
}
