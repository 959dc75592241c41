//! The committed golden copy `modelDescription/fmu_controller.xml` is what the code renders:
//! a change to the variable table must show up in review.

use fmu_controller::ControllerFmu;

#[test]
fn golden_model_description_is_current() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmu_controller.xml"
    );
    let golden = std::fs::read_to_string(path).unwrap();
    let rendered = model_description::render::<ControllerFmu>().unwrap();
    assert!(
        golden == rendered,
        "{path} is stale: run cargo run -p fmu-controller --features pack --bin pack_controller -- --xml {path}"
    );
}

#[test]
fn the_library_guid_is_the_xml_guid() {
    let rendered = model_description::render::<ControllerFmu>().unwrap();
    let guid = fmi2_export::guid::<ControllerFmu>();
    assert!(rendered.contains(&format!("guid=\"{guid}\"")));
}
