//! A native co-simulation master over the packaged FMUs, built on the `fmi` importer:
//! it loads `target/fmu/fmu_plant.fmu` and `target/fmu/fmu_controller.fmu` exactly as
//! any FMI tool would (never by linking the FMU crates), applies a load case by the
//! plant's parameters, and couples the two by Gauss–Seidel (controller first) or Jacobi,
//! the same two couplings as `crane::runner`.

pub mod batch;
pub mod c_floor;
pub mod fmi3;
pub mod model_exchange;
pub mod standalone;

use crane::plant::DisturbanceModel;
use crane::runner::Coupling;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use std::path::PathBuf;
use studies::paper::{Case, Method};

/// Where `scripts/package.sh` writes the FMUs; `CRANE_FMU_DIR` (absolute) when set, a
/// folder laid out the same way (the test-only FMU in `../fmu-test/` beside it): the
/// source-code FMUs' sanitizer builds of `scripts/check-sources.sh`.
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("CRANE_FMU_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/fmu"),
    }
}

/// Opens a packaged FMU by model identifier; panics with the fix when it is missing or
/// was packed from other sources than those of this checkout.
pub fn import(id: &str) -> Fmi2Import {
    let fmu = import_from(&fmu_dir(), id);
    assert_current(&fmu_dir().join(format!("{id}.fmu")), id);
    fmu
}

/// Panics with "run scripts/package.sh" unless `fmu` (model `id`) was packed from the
/// sources now in this workspace (`model_description::pack::sources`).
pub fn assert_current(fmu: &std::path::Path, id: &str) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let crate_dir = match id {
        "fmu_panic" => root.join("tests/fmu-panic"),
        _ => root.join(id.replace('_', "-")),
    };
    if let Err(e) = model_description::pack::sources::check_current(fmu, &crate_dir) {
        panic!("{e}");
    }
}

/// Opens `<dir>/<id>.fmu`; panics with the fix when it is missing.
pub fn import_from(dir: &std::path::Path, id: &str) -> Fmi2Import {
    let path = dir.join(format!("{id}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run scripts/package.sh first",
        path.display()
    );
    fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("cannot import {}: {e}", path.display()))
}

/// Value reference of variable `name`, read from the FMU's own modelDescription.xml.
pub fn vr(fmu: &Fmi2Import, name: &str) -> u32 {
    fmu.model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// One communication point of a closed loop: the plant's outputs at `t` and the force
/// the controller computed from them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Communication point [s].
    pub t: f64,
    /// `x_meas, v, theta_meas, omega, F_applied` of the plant at `t`: what the
    /// controller read (the state itself with the plant's default, exact sensors).
    pub plant: [f64; 5],
    /// `F` of the controller after its step at `t`.
    pub force: f64,
}

/// The plant's outputs the controller reads, and the controller's inputs they feed: the
/// sensors `x_meas`, `v_meas`, `theta_meas`, `omega_meas` (equal to the state unless the
/// plant's sensor parameters are set, as the reference runner's measurement is).
pub const COUPLING: [(&str, &str); 5] = [
    ("x_meas", "x"),
    ("v_meas", "v"),
    ("theta_meas", "theta"),
    ("omega_meas", "omega"),
    ("F_applied", "F_applied"),
];

/// `r`, or its error as a string that says `what` failed.
pub fn check<T, E: std::fmt::Debug>(what: &str, r: Result<T, E>) -> Result<T, String> {
    r.map_err(|e| format!("{what}: {e:?}"))
}

fn initialise(instance: &mut InstanceCS, t_end: Option<f64>) -> Result<(), String> {
    check("setup", instance.setup_experiment(None, 0.0, t_end))?;
    check("enter init", Common::enter_initialization_mode(instance))?;
    check("exit init", Common::exit_initialization_mode(instance))?;
    Ok(())
}

/// The plant FMU's `disturbance` code of `case`.
pub fn disturbance_code(case: Case) -> i32 {
    match case.plant().disturbance {
        DisturbanceModel::None => 1,
        DisturbanceModel::Paper => 2,
    }
}

/// The controller FMU's `law` code and `epsilon` of `method`.
pub fn law_and_epsilon(method: Method) -> (i32, f64) {
    match method {
        Method::ProposedPrinted => (1, 0.1),
        Method::ProposedReproduced => (1, 4.0),
        Method::Wu => (2, 0.1),
        Method::Lei => (3, 0.1),
    }
}

/// Sets the plant parameters of `case` and the controller parameters of `method` in
/// the freshly instantiated FMUs.
fn configure(
    plant_fmu: &Fmi2Import,
    plant: &mut InstanceCS,
    controller_fmu: &Fmi2Import,
    controller: &mut InstanceCS,
    case: Case,
    method: Method,
) -> Result<(), String> {
    let c = case.plant().params;
    check(
        "plant parameters",
        plant.set_real(
            &[vr(plant_fmu, "m"), vr(plant_fmu, "L")],
            &[c.payload_mass, c.cable_length],
        ),
    )?;
    let disturbance = disturbance_code(case);
    check(
        "disturbance",
        plant.set_integer(&[vr(plant_fmu, "disturbance")], &[disturbance]),
    )?;
    let (law, epsilon) = law_and_epsilon(method);
    check(
        "law",
        controller.set_integer(&[vr(controller_fmu, "law")], &[law]),
    )?;
    check(
        "epsilon",
        controller.set_real(&[vr(controller_fmu, "epsilon")], &[epsilon]),
    )?;
    Ok(())
}

/// A closed loop through the FMUs.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// One sample per communication point `t_0 … t_{N−1}`.
    pub samples: Vec<Sample>,
    /// `x_meas, v, theta_meas, omega, F_applied` of the plant at `t_N`.
    pub end: [f64; 5],
}

/// The two packaged FMUs, imported once (unpacked, `modelDescription.xml` read): a
/// master that runs many closed loops instantiates them again for each.
#[derive(Debug)]
pub struct Fmus {
    /// `fmu_plant.fmu`.
    pub plant: Fmi2Import,
    /// `fmu_controller.fmu`.
    pub controller: Fmi2Import,
}

impl Fmus {
    /// Imports both from [`fmu_dir`] (checked current with the sources).
    pub fn import() -> Self {
        Self {
            plant: import("fmu_plant"),
            controller: import("fmu_controller"),
        }
    }

    /// Imports `fmu_plant.fmu` and `fmu_controller.fmu` from `dir` as they are.
    pub fn import_from(dir: &std::path::Path) -> Self {
        Self {
            plant: import_from(dir, "fmu_plant"),
            controller: import_from(dir, "fmu_controller"),
        }
    }
}

/// Runs `case` with `method` for `steps` steps of `h` through the two FMUs, imported
/// for this run.
pub fn closed_loop(
    case: Case,
    method: Method,
    coupling: Coupling,
    h: f64,
    steps: usize,
) -> Result<Run, String> {
    closed_loop_with(&Fmus::import(), case, method, coupling, h, steps)
}

/// The two FMUs instantiated, configured for a load case and a method, initialised,
/// with the value references of the coupling.
#[derive(Debug)]
pub struct Coupled {
    /// The plant instance.
    pub plant: InstanceCS,
    /// The controller instance.
    pub controller: InstanceCS,
    /// The plant's `x_meas, v, theta_meas, omega, F_applied`.
    pub y_out: [u32; 5],
    /// The controller's inputs of the same names.
    pub u_in: [u32; 5],
    /// The controller's `F`.
    pub force_out: [u32; 1],
    /// The plant's `F`.
    pub force_in: [u32; 1],
}

impl Coupled {
    /// Instantiates both FMUs of `fmus`, sets the parameters of `case` and `method` and
    /// initialises them at `t = 0` with the stop time `t_end` [s] (`None`: open end).
    pub fn new(
        fmus: &Fmus,
        case: Case,
        method: Method,
        t_end: Option<f64>,
    ) -> Result<Self, String> {
        let (plant_fmu, controller_fmu) = (&fmus.plant, &fmus.controller);
        let mut plant = check(
            "instantiate plant",
            plant_fmu.instantiate_cs("plant", false, true),
        )?;
        let mut controller = check(
            "instantiate controller",
            controller_fmu.instantiate_cs("controller", false, true),
        )?;
        configure(
            plant_fmu,
            &mut plant,
            controller_fmu,
            &mut controller,
            case,
            method,
        )?;
        initialise(&mut plant, t_end)?;
        initialise(&mut controller, t_end)?;
        Ok(Self {
            plant,
            controller,
            y_out: COUPLING.map(|(out, _)| vr(plant_fmu, out)),
            u_in: COUPLING.map(|(_, input)| vr(controller_fmu, input)),
            force_out: [vr(controller_fmu, "F")],
            force_in: [vr(plant_fmu, "F")],
        })
    }
}

/// As [`closed_loop`], on FMUs already imported: instantiates both, runs, frees them.
pub fn closed_loop_with(
    fmus: &Fmus,
    case: Case,
    method: Method,
    coupling: Coupling,
    h: f64,
    steps: usize,
) -> Result<Run, String> {
    let Coupled {
        mut plant,
        mut controller,
        y_out,
        u_in,
        force_out,
        force_in,
    } = Coupled::new(fmus, case, method, Some(steps as f64 * h))?;
    let mut samples = Vec::with_capacity(steps);
    let (mut y, mut force) = ([0.0; 5], [0.0]);
    for k in 0..steps {
        let t = k as f64 * h;
        check("plant outputs", plant.get_real(&y_out, &mut y))?;
        check("controller inputs", controller.set_real(&u_in, &y))?;
        match coupling {
            Coupling::GaussSeidel => {
                check("controller step", controller.do_step(t, h, true))?;
                check(
                    "controller output",
                    controller.get_real(&force_out, &mut force),
                )?;
                check("plant input", plant.set_real(&force_in, &force))?;
                check("plant step", plant.do_step(t, h, true))?;
            }
            Coupling::Jacobi => {
                // Both step on the previous exchange; the new force reaches the plant next step.
                check("plant input", plant.set_real(&force_in, &force))?;
                check("controller step", controller.do_step(t, h, true))?;
                check("plant step", plant.do_step(t, h, true))?;
                check(
                    "controller output",
                    controller.get_real(&force_out, &mut force),
                )?;
            }
        }
        samples.push(Sample {
            t,
            plant: y,
            force: force[0],
        });
    }
    check("plant outputs", plant.get_real(&y_out, &mut y))?;
    Ok(Run { samples, end: y })
}
