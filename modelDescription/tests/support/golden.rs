//! Shared by the model crates' `tests/model_description.rs` (included with `#[path]`):
//! what packing renders from a model's table, checked against what is committed and
//! shipped. Each check names the command that brings a stale file up to date.

use fmi_export::Model;
use fmi_export::instance::Standard;
use std::path::Path;

/// A model crate: its directory (`CARGO_MANIFEST_DIR`), model identifier (`fmu_plant`),
/// packing binary (`pack_plant`) and component name in the SSPs (`plant`).
pub struct Crate {
    pub dir: &'static str,
    pub id: &'static str,
    pub pack: &'static str,
    pub component: &'static str,
}

impl Crate {
    fn package(&self) -> String {
        self.id.replace('_', "-")
    }

    fn command(&self, args: &str) -> String {
        format!(
            "cargo run -p {} --features pack --bin {} -- {args}",
            self.package(),
            self.pack
        )
    }

    fn root(&self) -> String {
        format!("{}/..", self.dir)
    }

    /// `modelDescription/<file>` is `rendered`; else the packing binary's `ARGS <path>`
    /// renders it anew.
    fn committed_is(&self, file: &str, rendered: &str, args: &str) {
        let path = format!("{}/modelDescription/{file}", self.root());
        let golden = std::fs::read_to_string(&path).unwrap();
        assert!(
            golden == rendered,
            "{path} is stale: run {}",
            self.command(&format!("{args} {path}"))
        );
    }
}

/// `modelDescription/<id>.xml` (FMI 2.0) is what the code renders, and carries the GUID
/// the library computes.
pub fn fmi2_golden_is_current<M: Model>(c: &Crate) {
    let rendered = model_description::render::<M>().unwrap();
    c.committed_is(&format!("{}.xml", c.id), &rendered, "--xml");
    let guid = fmi_export::guid::<M>();
    assert!(rendered.contains(&format!("guid=\"{guid}\"")));
}

/// `modelDescription/fmi3/<id>.xml` is what the code renders, carries the instantiation
/// token, and both standards' renderings are valid against their schemas (a broken one
/// is refused).
pub fn fmi3_golden_is_current_and_valid<M: Model>(c: &Crate) {
    let rendered = model_description::render_for::<M>(Standard::Fmi3).unwrap();
    c.committed_is(&format!("fmi3/{}.xml", c.id), &rendered, "--fmi3 --xml");
    let token = fmi_export::guid::<M>();
    assert!(rendered.contains(&format!("instantiationToken=\"{token}\"")));
    model_description::validate_schema(&rendered, Standard::Fmi3).unwrap();
    let fmi2 = model_description::render::<M>().unwrap();
    model_description::validate_schema(&fmi2, Standard::Fmi2).unwrap();
    let broken = rendered.replace("causality=\"output\"", "causality=\"outflow\"");
    let e = model_description::validate_schema(&broken, Standard::Fmi3).unwrap_err();
    assert!(e.contains("outflow"), "{e}");
}

/// Packing the shipped library twice gives the same bytes, those of `target/fmu/<id>.fmu`.
pub fn packing_twice_gives_the_shipped_bytes<M: Model>(c: &Crate) {
    let library = format!(
        "{}/target/x86_64-unknown-linux-gnu/ship/lib{}.so",
        c.root(),
        c.id
    );
    let so = std::fs::read(&library)
        .unwrap_or_else(|e| panic!("{library}: {e}: run scripts/package.sh"));
    let dir = Path::new(c.dir);
    let once = model_description::fmu_bytes::<M>(&so, dir, false).unwrap();
    let twice = model_description::fmu_bytes::<M>(&so, dir, false).unwrap();
    assert!(once == twice, "two packings differ");
    let shipped = std::fs::read(format!("{}/target/fmu/{}.fmu", c.root(), c.id)).unwrap();
    assert!(
        once == shipped,
        "target/fmu/{}.fmu is not what packing its library gives: run scripts/package.sh",
        c.id
    );
}

/// Every parameter set the model ships is the committed `modelDescription/<set>.ssv`, and
/// sets on a fresh instance what it says.
pub fn parameter_sets_are_current<M: Model>(c: &Crate) {
    for set in M::PARAMETER_SETS {
        let path = format!("{}/modelDescription/{}.ssv", c.root(), set.name);
        let committed = std::fs::read_to_string(&path).unwrap();
        if let Err(e) =
            model_description::ssv::verify(&committed, set, &format!("{}.", c.component))
        {
            panic!(
                "{e}: run {}",
                c.command(&format!("--ssv {} {path}", set.name))
            );
        }
    }
}
