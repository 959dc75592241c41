//! The crane plant's FMU, FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange: the
//! variable table and the glue to [`crane::plant`], where the equations live.
//!
//! `doStep(t, h)` integrates the exact nonlinear crane over `[t, t + h]` with the
//! input force `F` and the external disturbances held constant (zero-order hold), by
//! RK4 with `ceil(h / h_max)` equal sub-steps, so it lands exactly on `t + h`. The
//! outputs are states (no direct feedthrough): `x, v, theta, omega`, the force
//! integrated over the last step `F_applied` (what the TDE needs under any coupling),
//! and the total disturbances `d1, d2` at the end of the step.
//!
//! A rig, off by default ([`crane::rig`]): `x_meas`, `theta_meas` are the position
//! sensors' readings and `v_meas`, `omega_meas` the velocity sensors' (tachometer, gyro;
//! resolution, seeded Gaussian noise drawn once per communication point; the noise
//! generator is part of the FMU state), and a drive (dead time `dead_time`, lag
//! `tau_drive`, saturation `F_drive_max`, rate limit `dF_drive_max`; the commands in
//! flight are part of the FMU state) stands between `F` and the force applied;
//! `F_applied` is then what the drive applied.
//!
//! Model Exchange: the importer's integrator owns the continuous states
//! `x, v, theta, omega` (derivatives `der(x)` … `der(omega)`, the right-hand side
//! [`crane::plant::PlantConfig::derivative`] with `F`, `d1_ext`, `d2_ext` as they are
//! set); no event indicators. Nothing is held over a step there, so `F_applied = F`
//! (direct feedthrough), `d1, d2` are the disturbances in the current state, and
//! every `*_meas` equals its state. The rig's sensors and drive are sampled per
//! communication step, which Model Exchange has not: a rig parameter other than 0 is
//! refused at `ExitInitializationMode` under Model Exchange, naming it.

use crane::persist::Persist;
use crane::plant::{DisturbanceModel, Plant, PlantConfig, PlantOutputs, State};
use fmi_export::table::ContinuousState;
use fmi_export::table::{
    Causality, Initial, ModelInfo, ParameterSet, Type, Value, Variability, Variable,
};
use fmi_export::{Model, enum_parameter, real_input, real_local, real_output, real_parameter};

/// The plant FMU's data: parameters, inputs and, after initialisation, the plant.
#[derive(Clone, Debug, Default)]
pub struct PlantFmu {
    config: PlantConfig,
    force: f64,
    d1_ext: f64,
    d2_ext: f64,
    plant: Option<Plant>,
    /// Initialised for Model Exchange: nothing is held over a step.
    model_exchange: bool,
}

impl PlantFmu {
    /// The outputs: the plant's after a Co-Simulation step; those of the current state
    /// before initialisation (the initial state) and under Model Exchange.
    #[inline]
    fn outputs(&self) -> PlantOutputs {
        match &self.plant {
            Some(plant) if !self.model_exchange => *plant.outputs(),
            _ => {
                let c = &self.config;
                let state = self.state();
                let (d1, d2) = c.disturbance.evaluate(&c.params, &state);
                PlantOutputs {
                    state,
                    f_applied: if self.model_exchange { self.force } else { 0.0 },
                    d1: d1 + self.d1_ext,
                    d2: d2 + self.d2_ext,
                    // Read at initialisation; exact under Model Exchange.
                    x_meas: state.x,
                    theta_meas: state.theta,
                    v_meas: state.v,
                    omega_meas: state.omega,
                }
            }
        }
    }

    /// The plant's state, or the initial state before initialisation.
    fn state(&self) -> State {
        self.plant
            .as_ref()
            .map_or(self.config.initial, |p| *p.state())
    }

    /// `(ẋ, v̇, θ̇, ω̇)` in the current state with the current inputs.
    #[inline]
    fn derivative(&self) -> State {
        let s = self.state();
        self.config
            .derivative(&s, self.force, self.d1_ext, self.d2_ext)
    }
}

/// The knowns with a column in [`PlantFmu::partials`]: the states, the inputs and the
/// crane's parameters.
const KNOWNS: [&str; 11] = [
    "x", "v", "theta", "omega", "F", "d1_ext", "d2_ext", "M", "m", "L", "g",
];
/// The initial states: the states' knowns before initialisation (Initialization Mode),
/// where the states are theirs.
const INITIAL_STATES: [&str; 4] = ["x0", "v0", "theta0", "omega0"];
/// The state derivatives and the exact readings, in the order of the states.
const DERIVATIVES: [&str; 4] = ["der(x)", "der(v)", "der(theta)", "der(omega)"];
const READINGS: [&str; 4] = ["x_meas", "v_meas", "theta_meas", "omega_meas"];

/// Each unknown with the knowns it depends on after initialisation
/// ([`Model::dependencies`]: the sparsity of [`crane::jacobian`], where nothing depends on
/// `x`, and of the outputs) and in Initialization Mode ([`Model::initial_dependencies`]:
/// the initial states stand for the states, `F_applied` is 0 and the readings are the
/// states whatever the sensors).
const DEPENDENCIES: [(&str, &[&str], &[&str]); 15] = {
    const MOTION: &[&str] = &[
        "v", "theta", "omega", "F", "d1_ext", "d2_ext", "M", "m", "L", "g",
    ];
    const INITIAL_MOTION: &[&str] = &[
        "v0", "theta0", "omega0", "F", "d1_ext", "d2_ext", "M", "m", "L", "g",
    ];
    [
        ("der(x)", &["v"], &["v0"]),
        ("der(v)", MOTION, INITIAL_MOTION),
        ("der(theta)", &["omega"], &["omega0"]),
        ("der(omega)", MOTION, INITIAL_MOTION),
        ("x", &["x"], &["x0"]),
        ("v", &["v"], &["v0"]),
        ("theta", &["theta"], &["theta0"]),
        ("omega", &["omega"], &["omega0"]),
        ("x_meas", &["x"], &["x0"]),
        ("v_meas", &["v"], &["v0"]),
        ("theta_meas", &["theta"], &["theta0"]),
        ("omega_meas", &["omega"], &["omega0"]),
        (
            "d1",
            &["v", "theta", "omega", "d1_ext", "L"],
            &["v0", "theta0", "omega0", "d1_ext", "L"],
        ),
        (
            "d2",
            &["v", "theta", "omega", "d2_ext", "L"],
            &["v0", "theta0", "omega0", "d2_ext", "L"],
        ),
        ("F_applied", &["F"], &[]),
    ]
};

/// The name of the variable of value reference `vr` ("" for none).
fn name_of(vr: u32) -> &'static str {
    VARIABLES.iter().find(|v| v.vr == vr).map_or("", |v| v.name)
}

/// How an unknown depends on a known.
#[derive(Clone, Copy)]
enum Known {
    /// Through column `k` of [`PlantFmu::partials`].
    Column(usize),
    /// Not at all at the current point: `h_max` and the drive act within a step (and
    /// are refused under Model Exchange); the initial states after initialisation.
    Zero,
    /// A sensor's resolution or noise: nothing but the readings depends on it, and
    /// those, once read by the rig, are not differentiable with respect to it.
    Sensor(&'static str),
}

impl PlantFmu {
    /// Whether the outputs are those of the last Co-Simulation step, held until the
    /// next.
    fn held(&self) -> bool {
        self.plant.is_some() && !self.model_exchange
    }

    /// The known of value reference `vr`: a state, an input or a real parameter.
    fn known(&self, vr: u32) -> Result<Known, String> {
        let name = name_of(vr);
        let sensors = crane::rig::SensorParams::IDEAL.channels().map(|(n, _)| n);
        let drive = crane::rig::DriveParams::IDEAL.fields().map(|(n, _)| n);
        if let Some(k) = KNOWNS.iter().position(|k| *k == name) {
            Ok(Known::Column(k))
        } else if let Some(k) = INITIAL_STATES.iter().position(|k| *k == name) {
            Ok(if self.plant.is_none() {
                Known::Column(k)
            } else {
                Known::Zero
            })
        } else if name == "h_max" || drive.contains(&name) {
            Ok(Known::Zero)
        } else if let Some(n) = sensors.iter().find(|n| **n == name) {
            Ok(Known::Sensor(n))
        } else {
            Err(format!(
                "value reference {vr} ({}): derivatives are taken with respect to the states \
                 x, v, theta, omega, the inputs F, d1_ext, d2_ext and the real parameters only",
                if name.is_empty() { "no variable" } else { name }
            ))
        }
    }

    /// The partial derivatives of unknown `vr` with respect to [`KNOWNS`] at the current
    /// point, from the exact Jacobian `j` of the right-hand side ([`crane::jacobian`]).
    /// After initialisation for Co-Simulation the outputs are those of the last step,
    /// held until the next: they do not depend on the inputs set since (no direct
    /// feedthrough); under Model Exchange, and before initialisation, they are functions
    /// of the current states and inputs. The rig's sensors (quantisation, noise) make
    /// the held `*_meas` not differentiable: with any of them on, those are refused.
    fn partials(&self, j: &crane::jacobian::Jacobian, vr: u32) -> Result<[f64; 11], String> {
        let name = name_of(vr);
        let unit = |k: usize| std::array::from_fn(|c| if c == k { 1.0 } else { 0.0 });
        let exact_sensors = self
            .config
            .sensors
            .channels()
            .iter()
            .all(|(_, v)| *v == 0.0);
        let state = KNOWNS[..4].iter().position(|n| *n == name);
        let reading = READINGS.iter().position(|n| *n == name);
        if let Some(r) = DERIVATIVES.iter().position(|n| *n == name) {
            let (a, b, p) = (j.states[r], j.inputs[r], j.parameters[r]);
            return Ok([
                a[0], a[1], a[2], a[3], b[0], b[1], b[2], p[0], p[1], p[2], p[3],
            ]);
        }
        if let Some(k) = state.or(reading.filter(|_| exact_sensors || !self.held())) {
            return Ok(unit(k));
        }
        if reading.is_some() {
            return Err(format!(
                "{name}: the rig's sensors quantise it or add noise, so it has no derivative"
            ));
        }
        let feedthrough = if self.held() { 0.0 } else { 1.0 };
        Ok(match name {
            "d1" | "d2" => {
                let r = usize::from(name == "d2");
                let (d, p) = (j.disturbances[r], j.disturbance_parameters[r]);
                let mut row = [
                    d[0], d[1], d[2], d[3], 0.0, 0.0, 0.0, p[0], p[1], p[2], p[3],
                ];
                row[5 + r] = feedthrough;
                row
            }
            // Before initialisation F_applied is 0; under Model Exchange it is F.
            "F_applied" => unit(4).map(|u| u * f64::from(u8::from(self.model_exchange))),
            _ => {
                return Err(format!(
                    "value reference {vr} ({}): derivatives are of the state derivatives \
                     der(x) … der(omega) and the outputs only",
                    if name.is_empty() { "no variable" } else { name }
                ));
            }
        })
    }

    /// The shipped rig ([`crane::rig::presets`]: the deployment study's scenario R2): its
    /// sensors and drive on a fresh instance, what `modelDescription/rig.ssv` sets.
    pub fn rig() -> Self {
        let mut fmu = Self::default();
        fmu.config.sensors = crane::rig::presets::SENSORS;
        fmu.config.drive = crane::rig::presets::DRIVE;
        fmu
    }
}

const DISTURBANCES: &[(&str, &str)] = &[
    (
        "none",
        "No state-dependent disturbance (d1 = d2 = 0 besides d1_ext, d2_ext)",
    ),
    ("paper", "Friction and drag of the paper's section 6.4"),
];

static VARIABLES: [Variable<PlantFmu>; 41] = [
    real_parameter!(
        0,
        "M",
        "Cart mass M",
        Some("kg"),
        Some(1e-3),
        Some(1e6),
        config.params.cart_mass
    ),
    real_parameter!(
        1,
        "m",
        "Payload mass m",
        Some("kg"),
        Some(1e-3),
        Some(1e6),
        config.params.payload_mass
    ),
    real_parameter!(
        2,
        "L",
        "Cable length L",
        Some("m"),
        Some(1e-2),
        Some(1e3),
        config.params.cable_length
    ),
    real_parameter!(
        3,
        "g",
        "Gravitational acceleration g",
        Some("m/s2"),
        Some(1e-2),
        Some(1e3),
        config.params.gravity
    ),
    enum_parameter!(
        4,
        "disturbance",
        "State-dependent disturbance model",
        "Disturbance",
        DISTURBANCES,
        [DisturbanceModel::None, DisturbanceModel::Paper],
        config.disturbance
    ),
    real_parameter!(
        5,
        "x0",
        "Initial cart position",
        Some("m"),
        Some(-1e6),
        Some(1e6),
        config.initial.x
    ),
    real_parameter!(
        6,
        "v0",
        "Initial cart velocity",
        Some("m/s"),
        Some(-1e3),
        Some(1e3),
        config.initial.v
    ),
    real_parameter!(
        7,
        "theta0",
        "Initial swing angle (0 = hanging down; the rope holds the payload below the cart: |theta0| <= pi/2)",
        Some("rad"),
        Some(-std::f64::consts::FRAC_PI_2),
        Some(std::f64::consts::FRAC_PI_2),
        config.initial.theta
    ),
    real_parameter!(
        8,
        "omega0",
        "Initial swing rate",
        Some("rad/s"),
        Some(-1e3),
        Some(1e3),
        config.initial.omega
    ),
    real_parameter!(
        9,
        "h_max",
        "Largest RK4 sub-step; a step of length h takes ceil(h / h_max) equal sub-steps",
        Some("s"),
        Some(1e-7),
        Some(PlantConfig::MAX_H_MAX),
        config.h_max
    ),
    real_input!(
        10,
        "F",
        "Force on the cart, held over the step",
        Some("N"),
        force
    ),
    real_input!(
        11,
        "d1_ext",
        "External matched disturbance on the cart",
        Some("N"),
        d1_ext
    ),
    real_input!(
        12,
        "d2_ext",
        "External mismatched disturbance on the swing",
        Some("N.m"),
        d2_ext
    ),
    real_output!(20, "x", "Cart position", Some("m"), |m: &PlantFmu| m
        .outputs()
        .state
        .x),
    real_output!(21, "v", "Cart velocity", Some("m/s"), |m: &PlantFmu| m
        .outputs()
        .state
        .v),
    real_output!(
        22,
        "theta",
        "Swing angle (0 = hanging down)",
        Some("rad"),
        |m: &PlantFmu| m.outputs().state.theta
    ),
    real_output!(23, "omega", "Swing rate", Some("rad/s"), |m: &PlantFmu| m
        .outputs()
        .state
        .omega),
    real_output!(
        24,
        "F_applied",
        "Force integrated over the last step, through the drive if set (0 before the first)",
        Some("N"),
        |m: &PlantFmu| m.outputs().f_applied
    ),
    real_output!(
        25,
        "d1",
        "Total matched disturbance at the end of the last step",
        Some("N"),
        |m: &PlantFmu| m.outputs().d1
    ),
    real_output!(
        26,
        "d2",
        "Total mismatched disturbance at the end of the last step",
        Some("N.m"),
        |m: &PlantFmu| m.outputs().d2
    ),
    real_output!(
        27,
        "x_meas",
        "Cart position as the rig's encoder reads it (resolution, noise; x without them, and then its directional derivatives are x's; with them it has none)",
        Some("m"),
        |m: &PlantFmu| m.outputs().x_meas
    ),
    real_output!(
        28,
        "theta_meas",
        "Swing angle as the rig's angle sensor reads it (resolution, noise; theta without them, and then its directional derivatives are theta's; with them it has none)",
        Some("rad"),
        |m: &PlantFmu| m.outputs().theta_meas
    ),
    real_parameter!(
        30,
        "x_resolution",
        "Encoder resolution of x_meas (0: exact)",
        Some("m"),
        Some(0.0),
        Some(1.0),
        config.sensors.x_resolution
    ),
    real_parameter!(
        31,
        "theta_resolution",
        "Resolution of theta_meas (0: exact)",
        Some("rad"),
        Some(0.0),
        Some(1.0),
        config.sensors.theta_resolution
    ),
    real_parameter!(
        32,
        "x_noise",
        "Standard deviation of the Gaussian noise on x_meas",
        Some("m"),
        Some(0.0),
        Some(1.0),
        config.sensors.x_noise
    ),
    real_parameter!(
        33,
        "theta_noise",
        "Standard deviation of the Gaussian noise on theta_meas",
        Some("rad"),
        Some(0.0),
        Some(1.0),
        config.sensors.theta_noise
    ),
    Variable {
        vr: 34,
        name: "noise_seed",
        description: "Seed of the sensor noise: the same seed gives the same run",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        ty: Type::Integer {
            min: 0,
            max: i32::MAX,
        },
        get: |m| Value::Integer(m.config.sensors.seed as i32),
        set: Some(|m, v| {
            if let Value::Integer(i) = v {
                m.config.sensors.seed = i as u64;
            }
        }),
    },
    real_parameter!(
        35,
        "tau_drive",
        "Time constant of the drive's first-order lag between F and the applied force (0: none)",
        Some("s"),
        Some(0.0),
        Some(10.0),
        config.drive.tau
    ),
    real_parameter!(
        36,
        "F_drive_max",
        "Drive saturation |F_applied| <= F_drive_max (0: none)",
        Some("N"),
        Some(0.0),
        Some(1e9),
        config.drive.force_max
    ),
    real_parameter!(
        37,
        "dF_drive_max",
        "Drive rate limit on the applied force (0: none)",
        Some("N/s"),
        Some(0.0),
        Some(1e12),
        config.drive.rate_max
    ),
    real_local!(
        40,
        "der(x)",
        "Model Exchange: time derivative of x (= v)",
        Some("m/s"),
        |m: &PlantFmu| m.derivative().x
    ),
    real_local!(
        41,
        "der(v)",
        "Model Exchange: time derivative of v, the cart's acceleration",
        Some("m/s2"),
        |m: &PlantFmu| m.derivative().v
    ),
    real_local!(
        42,
        "der(theta)",
        "Model Exchange: time derivative of theta (= omega)",
        Some("rad/s"),
        |m: &PlantFmu| m.derivative().theta
    ),
    real_local!(
        43,
        "der(omega)",
        "Model Exchange: time derivative of omega, the swing's angular acceleration",
        Some("rad/s2"),
        |m: &PlantFmu| m.derivative().omega
    ),
    real_parameter!(
        50,
        "dead_time",
        "Dead time of the drive: F reaches it that much later, 0 N before (0: none)",
        Some("s"),
        Some(0.0),
        Some(crane::rig::DriveParams::MAX_DEAD_TIME),
        config.drive.dead_time
    ),
    real_parameter!(
        51,
        "v_resolution",
        "Tachometer resolution of v_meas (0: exact)",
        Some("m/s"),
        Some(0.0),
        Some(1.0),
        config.sensors.v_resolution
    ),
    real_parameter!(
        52,
        "v_noise",
        "Standard deviation of the Gaussian noise on v_meas",
        Some("m/s"),
        Some(0.0),
        Some(1.0),
        config.sensors.v_noise
    ),
    real_parameter!(
        53,
        "omega_resolution",
        "Gyro resolution of omega_meas (0: exact)",
        Some("rad/s"),
        Some(0.0),
        Some(1.0),
        config.sensors.omega_resolution
    ),
    real_parameter!(
        54,
        "omega_noise",
        "Standard deviation of the Gaussian noise on omega_meas",
        Some("rad/s"),
        Some(0.0),
        Some(1.0),
        config.sensors.omega_noise
    ),
    real_output!(
        55,
        "v_meas",
        "Cart velocity as the rig's tachometer reads it (resolution, noise; v without them, and then its directional derivatives are v's; with them it has none)",
        Some("m/s"),
        |m: &PlantFmu| m.outputs().v_meas
    ),
    real_output!(
        56,
        "omega_meas",
        "Swing rate as the rig's gyro reads it (resolution, noise; omega without them, and then its directional derivatives are omega's; with them it has none)",
        Some("rad/s"),
        |m: &PlantFmu| m.outputs().omega_meas
    ),
];

/// The continuous states under Model Exchange, in the order of the state vector.
const CONTINUOUS_STATES: &[ContinuousState] = &[
    ContinuousState {
        state: "x",
        derivative: "der(x)",
        nominal: 1.0,
    },
    ContinuousState {
        state: "v",
        derivative: "der(v)",
        nominal: 1.0,
    },
    ContinuousState {
        state: "theta",
        derivative: "der(theta)",
        nominal: 1.0,
    },
    ContinuousState {
        state: "omega",
        derivative: "der(omega)",
        nominal: 1.0,
    },
];

impl Model for PlantFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "CranePlant",
        model_identifier: "fmu_plant",
        description: "Overhead crane (cart + payload), exact nonlinear dynamics with friction and drag (Lin & Wu 2026)",
        version: env!("CARGO_PKG_VERSION"),
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    const PARAMETER_SETS: &'static [ParameterSet<Self>] = &[ParameterSet {
        name: "rig",
        description: "The rig of docs/deployment.md, scenario R2: x quantised to 0.1 mm with 0.2 mm \
         noise, theta to 0.05 deg with 0.1 deg noise, a drive with a 5 ms lag and |F| <= 200 N",
        values: Self::rig,
    }];

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        self.plant = Some(Plant::new(self.config).map_err(|e| e.to_string())?);
        Ok(())
    }

    const CONTINUOUS_STATES: &'static [ContinuousState] = CONTINUOUS_STATES;

    fn initialize_model_exchange(&mut self, start_time: f64) -> Result<(), String> {
        let (s, d) = (&self.config.sensors, &self.config.drive);
        let (sensors, drive) = (s.channels(), d.fields());
        let mut rig = sensors.iter().chain(&drive);
        if let Some((name, value)) = rig.find(|(_, v)| *v != 0.0) {
            return Err(format!(
                "{name} = {value}: the rig's sensors and drive act per communication step, \
                 which Model Exchange has not; allowed under Model Exchange: 0"
            ));
        }
        self.initialize(start_time)?;
        self.model_exchange = true;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        let s = self.state();
        x.copy_from_slice(&[s.x, s.v, s.theta, s.omega]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        if let (Some(plant), [x, v, theta, omega]) = (&mut self.plant, x) {
            let s = State {
                x: *x,
                v: *v,
                theta: *theta,
                omega: *omega,
            };
            // Finite: checked by the caller, so the plant takes it.
            let _ = plant.set_state(s);
        }
    }

    #[inline]
    fn derivatives(&self, _t: f64, dx: &mut [f64]) -> Result<(), String> {
        // Four elements: checked by the caller against CONTINUOUS_STATES.
        if let [x, v, theta, omega] = dx {
            let d = self.derivative();
            (*x, *v, *theta, *omega) = (d.x, d.v, d.theta, d.omega);
        }
        Ok(())
    }

    const DIRECTIONAL_DERIVATIVES: bool = true;

    fn dependencies(unknown: &str) -> Option<&'static [&'static str]> {
        DEPENDENCIES
            .iter()
            .find(|(u, ..)| *u == unknown)
            .map(|(_, after, _)| *after)
    }

    fn initial_dependencies(unknown: &str) -> Option<&'static [&'static str]> {
        DEPENDENCIES
            .iter()
            .find(|(u, ..)| *u == unknown)
            .map(|(_, _, initial)| *initial)
    }

    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), String> {
        let knowns = knowns
            .iter()
            .map(|&vr| self.known(vr))
            .collect::<Result<Vec<_>, _>>()?;
        let j = self
            .config
            .jacobian(&self.state(), self.force, self.d1_ext, self.d2_ext);
        for (out, &vr) in sensitivity.iter_mut().zip(unknowns) {
            let row = self.partials(&j, vr)?;
            let mut sum = 0.0;
            for (known, s) in knowns.iter().zip(seed) {
                sum += match *known {
                    Known::Column(k) => row[k] * s,
                    Known::Sensor(n) if self.held() && READINGS.contains(&name_of(vr)) => {
                        return Err(format!(
                            "{}: the rig reads it through the sensor's {n}, which it is not \
                             differentiable with respect to",
                            name_of(vr)
                        ));
                    }
                    Known::Zero | Known::Sensor(_) => 0.0,
                };
            }
            *out = sum;
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        let plant = self.plant.as_mut().ok_or("not initialised")?;
        plant
            .set_external_disturbance(self.d1_ext, self.d2_ext)
            .and_then(|()| plant.step(self.force, h))
            .map_err(|e| e.to_string())
    }

    fn save_dynamic(&self, out: &mut Vec<f64>) {
        // 0: not initialised, 1: initialised for Co-Simulation, 2: for Model Exchange.
        out.push(match (&self.plant, self.model_exchange) {
            (None, _) => 0.0,
            (Some(_), false) => 1.0,
            (Some(_), true) => 2.0,
        });
        if let Some(plant) = &self.plant {
            plant.save(out);
        }
    }

    fn restore_dynamic(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), String> {
        match words.next() {
            Some(0.0) => Ok(()),
            Some(flag @ (1.0 | 2.0)) => {
                let mut plant = Plant::new(self.config).map_err(|e| e.to_string())?;
                plant.restore(words).map_err(|e| e.to_string())?;
                self.plant = Some(plant);
                self.model_exchange = *flag == 2.0;
                Ok(())
            }
            _ => Err("invalid plant flag".into()),
        }
    }
}

fmi_export::export_fmi2!(PlantFmu);
fmi_export::export_fmi3!(PlantFmu);

#[cfg(test)]
mod tests {
    use super::*;
    use crane::plant::State;

    #[test]
    fn every_parameter_declares_a_range_that_excludes_the_meaningless() {
        let classes = fmi_export::table::RangeClasses {
            // Masses, the rope's length, gravity and the sub-step.
            positive: &["M", "m", "L", "g", "h_max"],
            // The rig's options: 0 is off (the paper's ideal sensors and drive).
            non_negative: &[
                "x_resolution",
                "theta_resolution",
                "x_noise",
                "theta_noise",
                "tau_drive",
                "F_drive_max",
                "dF_drive_max",
                "dead_time",
                "v_resolution",
                "v_noise",
                "omega_resolution",
                "omega_noise",
            ],
            // The initial state, either way of 0.
            signed: &["x0", "v0", "theta0", "omega0"],
        };
        let problems = fmi_export::table::range_problems(PlantFmu::variables(), classes);
        assert!(problems.is_empty(), "{problems:#?}");
        // The rope holds the payload below the cart: |theta0| <= pi/2.
        let theta0 = PlantFmu::variables()
            .iter()
            .find(|v| v.name == "theta0")
            .map(|v| v.ty);
        assert_eq!(
            theta0,
            Some(fmi_export::table::Type::Real {
                unit: Some("rad"),
                min: Some(-std::f64::consts::FRAC_PI_2),
                max: Some(std::f64::consts::FRAC_PI_2),
            })
        );
    }

    #[test]
    fn model_exchange_refuses_each_rig_parameter_by_its_variable_name() {
        use fmi_export::Model;
        let fresh = PlantFmu::default();
        let sensors = fresh.config.sensors.channels().map(|(n, _)| n);
        let drive = fresh.config.drive.fields().map(|(n, _)| n);
        let names = sensors.iter().chain(&drive);
        let mut refused = 0;
        for name in names {
            let mut fmu = PlantFmu::default();
            let v = PlantFmu::variables()
                .iter()
                .find(|v| v.name == *name)
                .unwrap();
            (v.set.unwrap())(&mut fmu, Value::Real(1e-3));
            let e = fmu.initialize_model_exchange(0.0).unwrap_err();
            assert!(e.starts_with(&format!("{name} = 0.001: ")), "{e}");
            refused += 1;
        }
        assert_eq!(refused, 12);
        assert!(PlantFmu::default().initialize_model_exchange(0.0).is_ok());
    }

    #[test]
    fn before_initialisation_the_outputs_are_the_initial_state_with_every_disturbance() {
        let mut fmu = PlantFmu::default();
        fmu.config.disturbance = DisturbanceModel::Paper;
        fmu.config.initial = State {
            x: 0.3,
            v: 0.5,
            theta: 0.1,
            omega: -0.2,
        };
        (fmu.d1_ext, fmu.d2_ext) = (2.0, -0.75);
        let (d1, d2) = fmu
            .config
            .disturbance
            .evaluate(&fmu.config.params, &fmu.config.initial);
        let y = fmu.outputs();
        assert_eq!(y.state, fmu.config.initial);
        assert_eq!((y.d1, y.d2, y.f_applied), (d1 + 2.0, d2 - 0.75, 0.0));
        assert!(d1 != 0.0 && d2 != 0.0);
        // After initialisation the plant reports the same.
        fmu.initialize(0.0).unwrap();
        fmu.plant
            .as_mut()
            .unwrap()
            .set_external_disturbance(2.0, -0.75)
            .unwrap();
        assert_eq!(fmu.outputs(), y);
    }

    /// Under Co-Simulation the outputs are the last step's (with the force the plant
    /// applied over it, and the sensors' readings); under Model Exchange those of the
    /// state the importer set, with `F_applied = F` (docs/architecture.md).
    #[test]
    fn outputs_are_the_steps_in_co_simulation_and_the_set_states_in_model_exchange() {
        use fmi_export::Model;
        let mut cs = PlantFmu::default();
        cs.config.sensors.x_resolution = 1e-3;
        cs.initialize(0.0).unwrap();
        cs.force = 40.0;
        cs.do_step(0.0, 1e-3).unwrap();
        let stepped = *cs.plant.as_ref().unwrap().outputs();
        let y = cs.outputs();
        assert_eq!(y, stepped);
        assert_eq!(y.f_applied, 40.0);
        assert!(y.x_meas != y.state.x, "{y:?}: the quantised reading");

        let mut me = PlantFmu::default();
        me.initialize_model_exchange(0.0).unwrap();
        me.force = 12.5;
        let x = [0.25, -0.5, 0.125, 0.75];
        me.set_continuous_states(&x);
        let mut read = [0.0; 4];
        me.continuous_states(&mut read);
        assert_eq!(read, x);
        let y = me.outputs();
        assert_eq!([y.state.x, y.state.v, y.state.theta, y.state.omega], x);
        assert_eq!(y.f_applied, 12.5);
        assert_eq!((y.x_meas, y.theta_meas), (x[0], x[2]));
    }
}
