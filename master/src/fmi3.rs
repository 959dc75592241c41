//! The FMI 3.0 FMUs (`target/fmu/fmi3/`) through the `fmi` crate's FMI 3 importer: the
//! closed loop by Gauss–Seidel exactly as [`crate::closed_loop`] runs the FMI 2.0 ones,
//! and the plant for Model Exchange (integrated by [`crate::model_exchange`]).

use crate::{COUPLING, Run, Sample, check, law_and_epsilon};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::{InstanceCS, InstanceME};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use studies::paper::{Case, Method};

/// Opens `target/fmu/fmi3/<id>.fmu`; panics with the fix when it is missing or stale.
pub fn import3(id: &str) -> Fmi3Import {
    let path = crate::fmu_dir().join(format!("fmi3/{id}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run scripts/package.sh first",
        path.display()
    );
    crate::assert_current(&path, id);
    fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("cannot import {}: {e}", path.display()))
}

/// Value reference of variable `name` in an FMI 3.0 model description.
pub fn vr3(fmu: &Fmi3Import, name: &str) -> u32 {
    fmu.model_description()
        .model_variables
        .find_by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference()
}

/// Sets the plant parameters of `case` (`m`, `L`, `disturbance`) in `plant`.
pub fn set_case<I: GetSet>(fmu: &Fmi3Import, plant: &mut I, case: Case) -> Result<(), String> {
    let c = case.plant();
    let disturbance = crate::disturbance_code(case);
    check(
        "plant parameters",
        plant.set_float64(
            &[vr3(fmu, "m"), vr3(fmu, "L")],
            &[c.params.payload_mass, c.params.cable_length],
        ),
    )?;
    check(
        "disturbance",
        plant.set_int32(&[vr3(fmu, "disturbance")], &[disturbance]),
    )?;
    Ok(())
}

fn co_simulation(fmu: &Fmi3Import, name: &str) -> Result<InstanceCS, String> {
    check(
        &format!("instantiate {name}"),
        fmu.instantiate_cs(name, false, true, false, false, &[]),
    )
}

/// Runs `case` with `method` for `steps` steps of `h` through the two FMI 3.0 FMUs by
/// Gauss–Seidel (controller first), as [`crate::closed_loop`] does with FMI 2.0.
pub fn closed_loop3(case: Case, method: Method, h: f64, steps: usize) -> Result<Run, String> {
    let (plant_fmu, controller_fmu) = (import3("fmu_plant"), import3("fmu_controller"));
    let mut plant = co_simulation(&plant_fmu, "plant")?;
    let mut controller = co_simulation(&controller_fmu, "controller")?;
    set_case(&plant_fmu, &mut plant, case)?;
    let (law, epsilon) = law_and_epsilon(method);
    check(
        "law",
        controller.set_int32(&[vr3(&controller_fmu, "law")], &[law]),
    )?;
    check(
        "epsilon",
        controller.set_float64(&[vr3(&controller_fmu, "epsilon")], &[epsilon]),
    )?;
    let t_end = Some(steps as f64 * h);
    for instance in [&mut plant, &mut controller] {
        check(
            "enter init",
            instance.enter_initialization_mode(None, 0.0, t_end),
        )?;
        check("exit init", instance.exit_initialization_mode())?;
    }
    let y_out = COUPLING.map(|(out, _)| vr3(&plant_fmu, out));
    let u_in = COUPLING.map(|(_, input)| vr3(&controller_fmu, input));
    let (force_out, force_in) = ([vr3(&controller_fmu, "F")], [vr3(&plant_fmu, "F")]);
    let (mut y, mut force) = ([0.0; 5], [0.0]);
    let mut samples = Vec::with_capacity(steps);
    let step = |instance: &mut InstanceCS, t: f64, what: &str| {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        check(
            what,
            instance.do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            ),
        )?;
        if event || terminate || early || last != t + h {
            return Err(format!(
                "{what}: eventHandlingNeeded {event}, terminateSimulation {terminate}, \
                 earlyReturn {early}, lastSuccessfulTime {last} after a step to {}",
                t + h
            ));
        }
        Ok(())
    };
    for k in 0..steps {
        let t = k as f64 * h;
        check("plant outputs", plant.get_float64(&y_out, &mut y))?;
        check("controller inputs", controller.set_float64(&u_in, &y))?;
        step(&mut controller, t, "controller step")?;
        check(
            "controller output",
            controller.get_float64(&force_out, &mut force),
        )?;
        check("plant input", plant.set_float64(&force_in, &force))?;
        step(&mut plant, t, "plant step")?;
        samples.push(Sample {
            t,
            plant: y,
            force: force[0],
        });
    }
    check("plant outputs", plant.get_float64(&y_out, &mut y))?;
    Ok(Run { samples, end: y })
}

/// The FMI 3.0 plant for Model Exchange, load case `case` set, initialised and in
/// Continuous-Time Mode, with the value reference of `F`.
pub fn plant_me3(case: Case) -> Result<(InstanceME, u32), String> {
    let fmu = import3("fmu_plant");
    let mut me: InstanceME = check(
        "instantiate ME",
        fmu.instantiate_me("plant-me", false, true),
    )?;
    set_case(&fmu, &mut me, case)?;
    check("enter init", me.enter_initialization_mode(None, 0.0, None))?;
    check("exit init", me.exit_initialization_mode())?;
    check("enter continuous time", me.enter_continuous_time_mode())?;
    Ok((me, vr3(&fmu, "F")))
}

impl crate::model_exchange::Integrand for InstanceME {
    fn states(&mut self, x: &mut [f64; 4]) -> Result<(), String> {
        check("states", self.get_continuous_states(x)).map(drop)
    }
    fn force(&mut self, vr: u32, f: f64) -> Result<(), String> {
        check("F", self.set_float64(&[vr], &[f])).map(drop)
    }
    fn derivative(&mut self, t: f64, x: &[f64; 4]) -> Result<[f64; 4], String> {
        check("time", self.set_time(t))?;
        check("states", self.set_continuous_states(x))?;
        let mut d = [0.0; 4];
        check("derivatives", self.get_continuous_state_derivatives(&mut d))?;
        Ok(d)
    }
    fn completed(&mut self) -> Result<bool, String> {
        let (mut event, mut terminate) = (false, false);
        check(
            "completed integrator step",
            self.completed_integrator_step(true, &mut event, &mut terminate),
        )?;
        Ok(event || terminate)
    }
}
