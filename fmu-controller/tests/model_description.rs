//! The committed golden copy `modelDescription/fmu_controller.xml` is what the code renders:
//! a change to the variable table must show up in review (the checks both model crates
//! share: `modelDescription/tests/support/golden.rs`).

use fmu_controller::ControllerFmu;
use model_description::ssv::Value;

#[path = "../../modelDescription/tests/support/golden.rs"]
mod golden;

const CRATE: golden::Crate = golden::Crate {
    dir: env!("CARGO_MANIFEST_DIR"),
    id: "fmu_controller",
    pack: "pack_controller",
    component: "controller",
};

#[test]
fn golden_model_description_is_current() {
    golden::fmi2_golden_is_current::<ControllerFmu>(&CRATE);
}

#[test]
fn golden_fmi3_model_description_is_current_and_valid_against_the_schema() {
    golden::fmi3_golden_is_current_and_valid::<ControllerFmu>(&CRATE);
}

#[test]
fn packing_twice_gives_the_bytes_of_the_shipped_fmu() {
    golden::packing_twice_gives_the_shipped_bytes::<ControllerFmu>(&CRATE);
}

#[test]
fn the_shipped_parameter_sets_are_current_and_set_what_they_say() {
    golden::parameter_sets_are_current::<ControllerFmu>(&CRATE);
}

#[test]
fn the_studys_tuned_sets_are_the_tuners_files() {
    use fmi_export::Model;
    let sets = crane::control::presets::TUNED.iter();
    for (set, spec) in sets.zip(crane::control::presets::TUNED_SPECS) {
        let path = format!(
            "{}/../docs/deployment/tuned/{spec}.ssv",
            env!("CARGO_MANIFEST_DIR")
        );
        let committed = std::fs::read_to_string(&path).unwrap();
        let mut applied = ControllerFmu::default();
        model_description::ssv::apply(&committed, "controller.", &mut applied).unwrap();
        let study = ControllerFmu::tuned(set);
        for v in ControllerFmu::variables() {
            assert_eq!(
                (v.get)(&applied),
                (v.get)(&study),
                "{path} and crane::control::presets::TUNED differ in {}",
                v.name
            );
        }
    }
}

#[test]
fn the_ssv_with_command_sets_what_it_is_given_and_names_what_it_refuses() {
    let given = [
        "Lambda=5",
        "switching=sat",
        "limit_force=true",
        "force_source=3",
    ];
    let fmu: ControllerFmu = model_description::ssv::assigned(&given.map(String::from)).unwrap();
    let text = model_description::ssv::render("t", "d", &fmu).unwrap();
    let mut back = ControllerFmu::default();
    model_description::ssv::apply(&text, "", &mut back).unwrap();
    for (name, value) in model_description::ssv::parameters(&text).unwrap() {
        let want = match name.as_str() {
            "Lambda" => Value::Real(5.0),
            "switching" => Value::Integer(2),
            "limit_force" => Value::Boolean(true),
            "force_source" => Value::Integer(3),
            other => panic!("{other} was not given"),
        };
        assert_eq!(value, want, "{name}");
    }
    let bad = ["k=fast", "phi=-1", "nope=1", "F=2", "tau_N"].map(String::from);
    let e = model_description::ssv::assigned::<ControllerFmu>(&bad).unwrap_err();
    for named in [
        "k = \"fast\": not a value of its type",
        "phi: phi = -1 is out of range",
        "nope: no such variable",
        "F: not a settable parameter",
        "\"tau_N\": not name=value",
    ] {
        assert!(e.contains(named), "{e}\nshould say {named}");
    }
}

#[test]
fn a_parameter_set_is_refused_with_the_name_of_the_bad_parameter() {
    let set = |name: &str, value: &str| {
        format!(
            "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
             version=\"1.0\" name=\"t\"><ssv:Parameters><ssv:Parameter name=\"{name}\">{value}\
             </ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"
        )
    };
    let refused = |name: &str, value: &str| {
        let mut fmu = ControllerFmu::default();
        model_description::ssv::apply(&set(name, value), "controller.", &mut fmu).unwrap_err()
    };
    let e = refused("controller.phi", "<ssv:Real value=\"-1\"/>");
    assert!(e.contains("phi = -1 is out of range"), "{e}");
    let e = refused("switching", "<ssv:Integer value=\"4\"/>");
    assert!(e.contains("switching = 4") && e.contains("3 = tanh"), "{e}");
    let e = refused("switching", "<ssv:Real value=\"2\"/>");
    assert!(e.contains("not of the declared type"), "{e}");
    let e = refused("F", "<ssv:Real value=\"2\"/>");
    assert!(e.contains("F: not a settable parameter"), "{e}");
    let e = refused("plant.m", "<ssv:Real value=\"2\"/>");
    assert!(e.contains("plant.m: no such variable"), "{e}");
    let e = refused("k", "<ssv:Real value=\"fast\"/>");
    assert!(e.starts_with("k: \"fast\""), "{e}");
}

#[test]
fn the_documentation_page_explains_the_law_and_every_code() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let docs = model_description::page::documentation::<ControllerFmu>(dir).unwrap();
    for number in ["(7)", "(8)", "(10–11)", "(18)", "(23)"] {
        assert!(
            docs.html
                .contains(&format!("<span class=\"eqno\">{number}</span>")),
            "{number}"
        );
    }
    assert!(
        docs.html.contains("deployable.ssv"),
        "the shipped parameter set"
    );
    assert!(
        !docs.html.contains("id=\"jacobian\""),
        "no directional derivatives"
    );
    let lost = model_description::page::Documentation {
        html: docs.html.replace("<li><b>3 = levant</b>", "<li>"),
        icon: docs.icon,
    };
    let e = model_description::page::audit::<ControllerFmu>(&lost).unwrap_err();
    assert!(
        e.contains("estimator: no meaning of code 3 (levant)"),
        "{e}"
    );
}
