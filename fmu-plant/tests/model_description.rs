//! The committed golden copy `modelDescription/fmu_plant.xml` is what the code renders:
//! a change to the variable table must show up in review (the checks both model crates
//! share: `modelDescription/tests/support/golden.rs`).

use fmu_plant::PlantFmu;

#[path = "../../modelDescription/tests/support/golden.rs"]
mod golden;

const CRATE: golden::Crate = golden::Crate {
    dir: env!("CARGO_MANIFEST_DIR"),
    id: "fmu_plant",
    pack: "pack_plant",
    component: "plant",
};

#[test]
fn golden_model_description_is_current() {
    golden::fmi2_golden_is_current::<PlantFmu>(&CRATE);
}

#[test]
fn golden_fmi3_model_description_is_current_and_valid_against_the_schema() {
    golden::fmi3_golden_is_current_and_valid::<PlantFmu>(&CRATE);
}

#[test]
fn packing_twice_gives_the_bytes_of_the_shipped_fmu() {
    golden::packing_twice_gives_the_shipped_bytes::<PlantFmu>(&CRATE);
}

#[test]
fn the_shipped_parameter_sets_are_current_and_set_what_they_say() {
    golden::parameter_sets_are_current::<PlantFmu>(&CRATE);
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
    // The directional derivatives' section: each unknown with its knowns, after and
    // in Initialization Mode.
    assert!(docs.html.contains("<a href=\"#jacobian\">"));
    assert!(docs.html.contains(
        "<tr><td><code>der(x)</code></td><td><code>v</code></td><td><code>v0</code></td></tr>"
    ));
    assert!(
        docs.html.contains(
            "<tr><td><code>F_applied</code></td><td><code>F</code></td><td>none</td></tr>"
        )
    );
    let lost = model_description::page::Documentation {
        html: docs.html.replace("id=\"jacobian\"", ""),
        icon: docs.icon.clone(),
    };
    let e = model_description::page::audit::<PlantFmu>(&lost).unwrap_err();
    assert!(e.contains("no section #jacobian"), "{e}");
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
