//! The plant's Model Exchange interface in-process, through the FMI layer's instance
//! (`fmi_export::instance::Instance`, what `fmi2GetContinuousStates` and its kin call):
//! the states read back what was set, the nominals are the table's, Event Mode is
//! entered, and a derivative or an output that overflows is refused by name. (The packed
//! FMU's interface is tested through the `fmi` importer in `tests/tests/fmi3.rs`.)

use fmi_export::Model;
use fmi_export::instance::{Call, Instance, Interface, Standard};
use fmi_export::table::Value;
use fmu_plant::PlantFmu;

fn vr(name: &str) -> u32 {
    PlantFmu::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
        .vr
}

/// A Model Exchange instance of the plant with the paper's friction and drag, past
/// initialisation (in Event Mode).
fn model_exchange() -> Instance<PlantFmu> {
    let mut i = Instance::<PlantFmu>::new(Standard::Fmi2, Interface::ModelExchange);
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode();
    i.set(&[vr("disturbance")], |_| Value::Integer(2)).unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

#[test]
fn states_and_nominals_read_back_and_event_mode_is_entered() {
    let mut i = model_exchange();
    i.enter_continuous_time_mode();
    assert!(!i.allows(Call::NewDiscreteStates));
    i.enter_event_mode();
    assert!(i.allows(Call::NewDiscreteStates), "Event Mode");
    i.enter_continuous_time_mode();
    let x = [0.5, -0.25, 0.125, 0.75];
    i.set_continuous_states(&x).unwrap();
    let mut read = [0.0; 4];
    i.get_continuous_states(&mut read).unwrap();
    assert_eq!(read, x);
    let mut nominals = [0.0; 4];
    i.get_nominals(&mut nominals).unwrap();
    let table: Vec<f64> = PlantFmu::CONTINUOUS_STATES
        .iter()
        .map(|s| s.nominal)
        .collect();
    assert_eq!(nominals.to_vec(), table);
    assert!(table.iter().all(|&n| n > 0.0));
}

#[test]
fn an_overflowing_derivative_or_output_is_refused_by_name() {
    let mut i = model_exchange();
    i.enter_continuous_time_mode();
    // v = 1e300: the drag 2 v |v| overflows in der(v) and in the output d1; der(x) = v
    // stays finite, so the first derivative that is not is der(v).
    i.set_continuous_states(&[0.0, 1e300, 0.0, 0.0]).unwrap();
    let mut dx = [0.0; 4];
    let e = i.get_derivatives(&mut dx).unwrap_err();
    assert!(
        e.starts_with("der(v) = -inf is not finite at time 0"),
        "{e}"
    );
    let e = i.get(vr("d1"), Value::Real(0.0)).unwrap_err();
    assert_eq!(
        e,
        "d1 = -inf is not finite: the model's state is out of its range"
    );
}
