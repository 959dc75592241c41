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
    let guid = fmi_export::guid::<PlantFmu>();
    assert!(rendered.contains(&format!("guid=\"{guid}\"")));
}

#[test]
fn packing_twice_gives_the_bytes_of_the_shipped_fmu() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let library = format!("{root}/target/x86_64-unknown-linux-gnu/ship/libfmu_plant.so");
    let so = std::fs::read(&library)
        .unwrap_or_else(|e| panic!("{library}: {e}: run scripts/package.sh"));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let once = model_description::fmu_bytes::<PlantFmu>(&so, dir, false).unwrap();
    let twice = model_description::fmu_bytes::<PlantFmu>(&so, dir, false).unwrap();
    assert!(once == twice, "two packings differ");
    let shipped = std::fs::read(format!("{root}/target/fmu/fmu_plant.fmu")).unwrap();
    assert!(
        once == shipped,
        "target/fmu/fmu_plant.fmu is not what packing its library gives: run scripts/package.sh"
    );
}

#[test]
fn the_shipped_parameter_sets_are_current_and_set_what_they_say() {
    for set in <fmu_plant::PlantFmu as fmi_export::Model>::PARAMETER_SETS {
        let path = format!(
            "{}/../modelDescription/{}.ssv",
            env!("CARGO_MANIFEST_DIR"),
            set.name
        );
        let committed = std::fs::read_to_string(&path).unwrap();
        if let Err(e) = model_description::ssv::verify(&committed, set, "plant.") {
            panic!(
                "{e}: run cargo run -p fmu-plant --features pack --bin pack_plant -- --ssv {} {path}",
                set.name
            );
        }
    }
}

#[test]
fn the_documentation_page_explains_the_model_and_is_checked_before_packing() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let docs = model_description::page::documentation::<PlantFmu>(dir).unwrap();
    for number in ["(1)", "(2)", "§6.4"] {
        assert!(
            docs.html
                .contains(&format!("<span class=\"eqno\">{number}</span>")),
            "{number}"
        );
    }
    assert!(docs.html.contains("plant.F_applied → controller.F_applied"));
    assert!(docs.html.contains("rig.ssv"), "the shipped parameter set");
    // The packer refuses a page that lost a variable or reaches outside itself.
    let lost = model_description::page::Documentation {
        html: docs.html.replace("<tr id=\"var-h_max\">", "<tr>"),
        icon: docs.icon.clone(),
    };
    let e = model_description::page::audit::<PlantFmu>(&lost).unwrap_err();
    assert!(e.contains("no row for the variable h_max"), "{e}");
    let external = model_description::page::Documentation {
        html: docs
            .html
            .replace("</body>", "<img src=\"https://example.org/a.png\"></body>"),
        icon: docs.icon,
    };
    let e = model_description::page::audit::<PlantFmu>(&external).unwrap_err();
    assert!(e.contains("external reference"), "{e}");
}

#[test]
fn golden_fmi3_model_description_is_current_and_valid_against_the_schema() {
    use fmi_export::instance::Standard;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmi3/fmu_plant.xml"
    );
    let golden = std::fs::read_to_string(path).unwrap();
    let rendered = model_description::render_for::<PlantFmu>(Standard::Fmi3).unwrap();
    assert!(
        golden == rendered,
        "{path} is stale: run cargo run -p fmu-plant --features pack --bin pack_plant -- --fmi3 --xml {path}"
    );
    let token = fmi_export::guid::<PlantFmu>();
    assert!(rendered.contains(&format!("instantiationToken=\"{token}\"")));
    model_description::validate_schema(&rendered, Standard::Fmi3).unwrap();
    // The FMI 2.0 XML against its schema too, and a broken one refused.
    let fmi2 = model_description::render::<PlantFmu>().unwrap();
    model_description::validate_schema(&fmi2, Standard::Fmi2).unwrap();
    let broken = rendered.replace("causality=\"output\"", "causality=\"outflow\"");
    let e = model_description::validate_schema(&broken, Standard::Fmi3).unwrap_err();
    assert!(e.contains("outflow"), "{e}");
}

#[test]
fn the_source_code_fmus_fmi2_xml_lists_its_sources_in_both_interfaces_and_is_valid() {
    use fmi_export::instance::Standard;
    let files = model_description::source_fmu::compiled_files(Standard::Fmi2, "fmu_plant");
    let xml =
        model_description::description::render_with_sources::<PlantFmu>(Standard::Fmi2, &files)
            .unwrap();
    model_description::validate_schema(&xml, Standard::Fmi2).unwrap();
    let listed = "<SourceFiles>\n      <File name=\"fmu_plant.c\"/>\n      <File name=\"crane_rt.c\"/>\n      <File name=\"fmi2.c\"/>\n    </SourceFiles>";
    assert_eq!(xml.matches(listed).count(), 2, "{xml}");
    // Without sources, and under FMI 3.0 (buildDescription.xml lists them), the XML
    // is the binary FMU's.
    let plain = model_description::render::<PlantFmu>().unwrap();
    assert!(!plain.contains("SourceFiles"));
    assert_eq!(
        model_description::description::render_with_sources::<PlantFmu>(Standard::Fmi3, &files)
            .unwrap(),
        model_description::render_for::<PlantFmu>(Standard::Fmi3).unwrap()
    );
}
