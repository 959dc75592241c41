//! The plant's directional derivatives in-process, through the FMI layer's instance
//! (`fmi_export::instance::Instance::directional_derivative`, what
//! `fmi2GetDirectionalDerivative`, `fmi3GetDirectionalDerivative` and
//! `fmi3GetAdjointDerivative` call): under Model Exchange, every (unknown, known) pair
//! equals the central difference of what the FMU itself computes (its derivatives and
//! outputs at moved states and inputs) within that difference's own error estimate, at
//! points near rest where the friction's `tanh(50 v)` is steepest, and with respect to
//! the parameters `M, m, L, g` against instances with them moved; the state derivatives'
//! entries are `crane::jacobian`'s bit for bit; both standards give the same bits; the
//! adjoint is exactly the transpose; the initial states are knowns before initialisation,
//! the integrator's and the drive's parameters no unknown's; what is not differentiable
//! is refused by name.

use fmi_export::Model;
use fmi_export::instance::{Instance, Interface, Standard};
use fmi_export::table::Value;
use fmu_plant::PlantFmu;

fn vr(name: &str) -> u32 {
    PlantFmu::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
        .vr
}

const KNOWNS: [&str; 11] = [
    "x", "v", "theta", "omega", "F", "d1_ext", "d2_ext", "M", "m", "L", "g",
];
const READINGS: [&str; 4] = ["x_meas", "v_meas", "theta_meas", "omega_meas"];
const UNKNOWNS: [&str; 11] = [
    "der(x)",
    "der(v)",
    "der(theta)",
    "der(omega)",
    "x",
    "v",
    "theta",
    "omega",
    "d1",
    "d2",
    "F_applied",
];

/// The nominal crane's `M, m, L, g` with payload `m` and cable `l`.
fn crane(m: f64, l: f64) -> [f64; 4] {
    let p = crane::plant::CraneParams::NOMINAL;
    [p.cart_mass, m, l, p.gravity]
}

/// A Model Exchange instance in Continuous-Time Mode with `disturbance` (1 none, 2 the
/// paper's) and the parameters `M, m, L, g`.
fn model_exchange(standard: Standard, disturbance: i32, params: [f64; 4]) -> Instance<PlantFmu> {
    let mut i = Instance::<PlantFmu>::new(standard, Interface::ModelExchange);
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode();
    i.set(&[vr("disturbance")], |_| Value::Integer(disturbance))
        .unwrap();
    i.set(&[vr("M"), vr("m"), vr("L"), vr("g")], |k| {
        Value::Real(params[k])
    })
    .unwrap();
    i.exit_initialization_mode().unwrap();
    i.enter_continuous_time_mode();
    i
}

/// The point: states and inputs.
fn place(i: &mut Instance<PlantFmu>, p: [f64; 7]) {
    i.set_continuous_states(&p[..4]).unwrap();
    i.set(&[vr("F"), vr("d1_ext"), vr("d2_ext")], |k| {
        Value::Real(p[4 + k])
    })
    .unwrap();
}

/// Every unknown at point `p`, computed by the FMU itself.
fn unknowns(i: &mut Instance<PlantFmu>, p: [f64; 7]) -> [f64; 11] {
    place(i, p);
    let mut dx = [0.0; 4];
    i.get_derivatives(&mut dx).unwrap();
    std::array::from_fn(|k| match k {
        0..4 => dx[k],
        _ => match i.get(vr(UNKNOWNS[k]), Value::Real(0.0)).unwrap() {
            Value::Real(y) => y,
            other => panic!("{other:?}"),
        },
    })
}

/// `∂unknowns[u]/∂knowns[k]` as one directional derivative.
fn derivative(i: &Instance<PlantFmu>, u: &str, k: &str) -> f64 {
    let mut out = [f64::NAN];
    i.directional_derivative(&[vr(u)], &[vr(k)], &[1.0], &mut out, false)
        .unwrap();
    out[0]
}

const POINTS: [[f64; 7]; 4] = [
    [0.5, 0.4, 0.2, -0.3, 12.0, 1.5, -0.25],
    [-1.0, -1.2, -0.6, 0.9, -40.0, 0.0, 0.2],
    // Near rest, where the friction's tanh(50 v) is steepest.
    [3.0, 1e-3, 1e-3, 0.0, 0.5, 0.0, 0.0],
    [3.0, -2e-4, 0.0, 2e-3, 0.0, 0.0, 0.0],
];

#[test]
fn under_model_exchange_every_entry_agrees_with_central_differences_of_the_fmu() {
    let mut checked = 0;
    for disturbance in [1, 2] {
        for (m, l) in [(8.0, 1.2), (2.0, 0.8), (40.0, 3.0)] {
            let params = crane(m, l);
            let mut i = model_exchange(Standard::Fmi2, disturbance, params);
            for p in POINTS {
                for (k, known) in KNOWNS.iter().enumerate() {
                    // Central differences at h and h/2; their difference bounds the error
                    // of the finer one (O(h²): 3/4 of it), rounding added. A parameter is
                    // moved on an instance of its own (it is fixed after initialisation).
                    let at = |h: f64| {
                        let (mut q, mut c) = (p, params);
                        if k < 7 {
                            q[k] += h;
                        } else {
                            c[k - 7] += h;
                        }
                        unknowns(&mut model_exchange(Standard::Fmi2, disturbance, c), q)
                    };
                    let diff = |h: f64| -> [f64; 11] {
                        let (a, b) = (at(h), at(-h));
                        std::array::from_fn(|u| (a[u] - b[u]) / (2.0 * h))
                    };
                    let h = 1e-5;
                    let (coarse, fine) = (diff(h), diff(h / 2.0));
                    let f = at(0.0);
                    for (u, unknown) in UNKNOWNS.iter().enumerate() {
                        let error = (fine[u] - coarse[u]).abs()
                            + 4.0 * f64::EPSILON * (1.0 + f[u].abs()) / h;
                        place(&mut i, p);
                        let exact = derivative(&i, unknown, known);
                        assert!(
                            (exact - fine[u]).abs() <= 10.0 * error + 1e-9 * fine[u].abs(),
                            "disturbance {disturbance} m {m} L {l} at {p:?}: \
                             ∂{unknown}/∂{known} = {exact}, central difference {} ± {error}",
                            fine[u]
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(
        checked,
        2 * 3 * POINTS.len() * KNOWNS.len() * UNKNOWNS.len()
    );
}

#[test]
fn the_declared_dependencies_are_exactly_the_nonzero_entries() {
    let mut i = model_exchange(Standard::Fmi2, 2, crane(8.0, 1.2));
    for unknown in UNKNOWNS {
        let declared = PlantFmu::dependencies(unknown).unwrap();
        for known in KNOWNS {
            let values: Vec<f64> = POINTS
                .iter()
                .map(|&p| {
                    place(&mut i, p);
                    derivative(&i, unknown, known)
                })
                .collect();
            if declared.contains(&known) {
                assert!(
                    values.iter().any(|&d| d != 0.0),
                    "∂{unknown}/∂{known}: declared, always 0"
                );
            } else {
                assert!(
                    values.iter().all(|&d| d == 0.0),
                    "∂{unknown}/∂{known} = {values:?}: not declared"
                );
            }
        }
    }
}

#[test]
fn the_state_derivatives_are_cranes_jacobian_and_both_standards_and_the_adjoint_agree() {
    let mut fmi2 = model_exchange(Standard::Fmi2, 2, crane(8.0, 1.2));
    let mut fmi3 = model_exchange(Standard::Fmi3, 2, crane(8.0, 1.2));
    let config = crane::plant::PlantConfig {
        disturbance: crane::plant::DisturbanceModel::Paper,
        ..Default::default()
    };
    let unknowns: Vec<u32> = UNKNOWNS.iter().map(|n| vr(n)).collect();
    let knowns: Vec<u32> = KNOWNS.iter().map(|n| vr(n)).collect();
    for p in POINTS {
        place(&mut fmi2, p);
        place(&mut fmi3, p);
        let s = crane::plant::State {
            x: p[0],
            v: p[1],
            theta: p[2],
            omega: p[3],
        };
        let j = config.jacobian(&s, p[4], p[5], p[6]);
        // The matrix, column by column, from each standard's instance.
        let mut matrix = [[0.0; 11]; 11];
        for (k, &known) in knowns.iter().enumerate() {
            let (mut a, mut b) = ([0.0; 11], [0.0; 11]);
            fmi2.directional_derivative(&unknowns, &[known], &[1.0], &mut a, false)
                .unwrap();
            fmi3.directional_derivative(&unknowns, &[known], &[1.0], &mut b, false)
                .unwrap();
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{}", KNOWNS[k]);
            for u in 0..11 {
                matrix[u][k] = a[u];
            }
        }
        for r in 0..4 {
            let expected: Vec<f64> = j.states[r]
                .iter()
                .chain(&j.inputs[r])
                .chain(&j.parameters[r])
                .copied()
                .collect();
            assert_eq!(matrix[r].to_vec(), expected, "row {}", UNKNOWNS[r]);
        }
        // The adjoint (FMI 3.0) along each unknown's unit vector: the matrix's row.
        for (u, &unknown) in unknowns.iter().enumerate() {
            let mut row = [0.0; 11];
            fmi3.directional_derivative(&[unknown], &knowns, &[1.0], &mut row, true)
                .unwrap();
            assert_eq!(
                row.map(f64::to_bits),
                matrix[u].map(f64::to_bits),
                "{}",
                UNKNOWNS[u]
            );
        }
        // A seed: the linear combination, the same bits as the sum in the seed's order.
        let seed = [0.5, -1.0, 2.0, 0.25, 1e-3, -0.5, 3.0, 0.1, -0.2, 4.0, 1.5];
        let mut combined = [0.0; 11];
        fmi2.directional_derivative(&unknowns, &knowns, &seed, &mut combined, false)
            .unwrap();
        for u in 0..11 {
            let sum: f64 = matrix[u].iter().zip(&seed).map(|(m, s)| m * s).sum();
            assert_eq!(combined[u].to_bits(), sum.to_bits(), "{}", UNKNOWNS[u]);
        }
    }
}

#[test]
fn co_simulation_outputs_are_held_and_what_has_no_derivative_is_refused_by_name() {
    let mut i = Instance::<PlantFmu>::new(Standard::Fmi2, Interface::CoSimulation);
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode();
    i.set(&[vr("disturbance")], |_| Value::Integer(2)).unwrap();
    // Before initialisation the outputs follow the inputs at once.
    assert_eq!(derivative(&i, "d1", "d1_ext"), 1.0);
    i.exit_initialization_mode().unwrap();
    i.set(&[vr("F")], |_| Value::Real(5.0)).unwrap();
    i.do_step(0.0, 0.01).unwrap();
    // After a step: held until the next (no direct feedthrough), but the state
    // derivatives are the right-hand side's at the current state and inputs.
    for unknown in ["d1", "d2", "F_applied", "x"] {
        for known in ["F", "d1_ext", "d2_ext"] {
            assert_eq!(derivative(&i, unknown, known), 0.0, "∂{unknown}/∂{known}");
        }
    }
    assert_eq!(
        derivative(&i, "x_meas", "x"),
        1.0,
        "exact sensors: the state"
    );
    assert!(derivative(&i, "der(v)", "F") > 0.0);
    let refused = |i: &Instance<PlantFmu>, u: &str, k: &str| {
        let mut out = [0.0];
        i.directional_derivative(&[vr(u)], &[vr(k)], &[1.0], &mut out, false)
            .unwrap_err()
    };
    let e = refused(&i, "m", "F");
    assert!(
        e.contains("(m): derivatives are of the state derivatives"),
        "{e}"
    );
    let e = refused(&i, "x", "F_applied");
    assert!(
        e.contains("(F_applied): derivatives are taken with respect to the states"),
        "{e}"
    );
    // With exact sensors the held readings are the states, but not differentiable with
    // respect to the sensors' resolution and noise; nothing else depends on those.
    let e = refused(&i, "theta_meas", "theta_noise");
    assert!(
        e.starts_with("theta_meas: the rig reads it through the sensor's theta_noise"),
        "{e}"
    );
    assert_eq!(derivative(&i, "der(v)", "x_resolution"), 0.0);
    // With the rig's sensors on, the readings have no derivative; the rest still has.
    let mut rig = Instance::<PlantFmu>::new(Standard::Fmi2, Interface::CoSimulation);
    rig.sim.model = PlantFmu::rig();
    rig.setup_experiment(0.0, None).unwrap();
    rig.enter_initialization_mode();
    rig.exit_initialization_mode().unwrap();
    for reading in ["x_meas", "v_meas", "theta_meas", "omega_meas"] {
        let e = refused(&rig, reading, "x");
        assert!(
            e.starts_with(&format!("{reading}: the rig's sensors")),
            "{e}"
        );
    }
    assert_eq!(derivative(&rig, "theta", "theta"), 1.0);
}

#[test]
fn before_initialisation_the_initial_states_are_the_states_knowns_and_after_it_none() {
    for interface in [Interface::CoSimulation, Interface::ModelExchange] {
        let mut i = Instance::<PlantFmu>::new(Standard::Fmi3, interface);
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode();
        i.set(&[vr("disturbance")], |_| Value::Integer(2)).unwrap();
        i.set(&[vr("v0"), vr("theta0"), vr("omega0")], |k| {
            Value::Real([0.3, 0.2, -0.4][k])
        })
        .unwrap();
        for (state, initial) in [
            ("x", "x0"),
            ("v", "v0"),
            ("theta", "theta0"),
            ("omega", "omega0"),
        ] {
            for unknown in UNKNOWNS.iter().chain(&["x_meas", "omega_meas"]) {
                let (a, b) = (
                    derivative(&i, unknown, state),
                    derivative(&i, unknown, initial),
                );
                assert_eq!(a.to_bits(), b.to_bits(), "∂{unknown}/∂{initial}");
            }
        }
        assert!(derivative(&i, "der(v)", "theta0") != 0.0);
        // Nothing computed at a point uses the integrator's step or the drive; the
        // readings before initialisation are the initial states, whatever the sensors.
        for known in [
            "h_max",
            "tau_drive",
            "F_drive_max",
            "dF_drive_max",
            "dead_time",
            "x_noise",
        ] {
            for unknown in UNKNOWNS.iter().chain(&["x_meas"]) {
                assert_eq!(derivative(&i, unknown, known), 0.0, "∂{unknown}/∂{known}");
            }
        }
        i.exit_initialization_mode().unwrap();
        for unknown in UNKNOWNS {
            for initial in ["x0", "v0", "theta0", "omega0"] {
                assert_eq!(
                    derivative(&i, unknown, initial),
                    0.0,
                    "∂{unknown}/∂{initial}"
                );
            }
        }
    }
}

#[test]
fn in_initialization_mode_the_declared_initial_dependencies_are_exactly_the_nonzero_entries() {
    use fmi_export::table::{Causality, Initial, Type};
    // The knowns of Initialization Mode: the real inputs and the real variables with
    // initial = exact (FMI 2.0.5 §2.2.8).
    let knowns: Vec<&str> = PlantFmu::variables()
        .iter()
        .filter(|v| matches!(v.ty, Type::Real { .. }))
        .filter(|v| v.causality == Causality::Input || v.initial == Some(Initial::Exact))
        .map(|v| v.name)
        .collect();
    assert!(knowns.len() > 20 && knowns.contains(&"theta0") && knowns.contains(&"h_max"));
    let starts = [
        [0.5, 0.3, 0.2, -0.4, 5.0, 1.0, -0.5],
        [-1.0, -0.1, -0.7, 0.9, -20.0, 0.0, 0.3],
    ];
    let mut instances: Vec<Instance<PlantFmu>> = starts
        .iter()
        .map(|s| {
            let mut i = Instance::<PlantFmu>::new(Standard::Fmi2, Interface::ModelExchange);
            i.setup_experiment(0.0, None).unwrap();
            i.enter_initialization_mode();
            i.set(&[vr("disturbance")], |_| Value::Integer(2)).unwrap();
            let names = ["x0", "v0", "theta0", "omega0", "F", "d1_ext", "d2_ext"];
            let refs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
            i.set(&refs, |k| Value::Real(s[k])).unwrap();
            i
        })
        .collect();
    let mut checked = 0;
    for unknown in UNKNOWNS.iter().chain(&READINGS) {
        let declared = PlantFmu::initial_dependencies(unknown).unwrap();
        for known in &knowns {
            let values: Vec<f64> = instances
                .iter_mut()
                .map(|i| derivative(i, unknown, known))
                .collect();
            let nonzero = values.iter().any(|&d| d != 0.0);
            assert_eq!(
                nonzero,
                declared.contains(known),
                "∂{unknown}/∂{known} = {values:?} in Initialization Mode, declared: {declared:?}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, (UNKNOWNS.len() + READINGS.len()) * knowns.len());
}
