//! The committed golden copy `modelDescription/fmu_plant.xml` is what the code renders:
//! a change to the variable table must show up in review.

use fmu_plant::PlantFmu;

#[test]
fn golden_model_description_is_current() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmu_plant.xml"
    );
    let golden = std::fs::read_to_string(path).unwrap();
    let rendered = model_description::render::<PlantFmu>().unwrap();
    assert!(
        golden == rendered,
        "{path} is stale: run cargo run -p fmu-plant --features pack --bin pack_plant -- --xml {path}"
    );
}

#[test]
fn the_library_guid_is_the_xml_guid() {
    let rendered = model_description::render::<PlantFmu>().unwrap();
    let guid = fmi2_export::guid::<PlantFmu>();
    assert!(rendered.contains(&format!("guid=\"{guid}\"")));
}
