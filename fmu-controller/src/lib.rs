//! FMI 2.0 Co-Simulation FMU of the crane controller: the variable table and the glue
//! to [`crane::control`], where the laws live.
//!
//! A sampled controller: `doStep(t, h)` reads the inputs (the plant's outputs at `t`),
//! computes the force with the chosen `law` and holds it as output `F` until the next
//! step; `F` does not depend on the inputs within a step (no direct feedthrough). The
//! TDE uses by default the plant's `F_applied`, which keeps the estimate right under
//! Gauss–Seidel and Jacobi coupling alike (`force_source`). The baselines use their own
//! nominal model `M_nom, m_nom, L_nom, g_nom`. An optional actuator limit
//! `|F| ≤ F_max` (`limit_force`, off by default) applies to every law. For a rig, also
//! off by default: `estimator` (v and omega from x and theta alone, Kalman or Levant),
//! and for the TDE-SMC `switching` with `phi`, a filter `tau_N` on the estimate and a
//! wash-out `theta_washout` of the anti-sway integral (`crane::control`). Start values
//! are the paper's.

use crane::control::{
    ControlOutput, Controller, Estimator, EstimatorChoice, EstimatorParams, ForceSource, Law, Lei,
    LeiParams, LeiReading, Limited, Measurement, Observed, Switching, TdeSmc, TdeSmcParams, Wu,
    WuParams, WuReading,
};
use crane::persist::Persist;
use crane::plant::CraneParams;
use fmi_export::table::{
    Causality, Initial, ModelInfo, ParameterSet, Type, Value, Variability, Variable,
};
use fmi_export::{Model, enum_parameter, real_input, real_output, real_parameter};

/// Which law computes the force.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LawChoice {
    /// The proposed TDE-SMC.
    #[default]
    TdeSmc,
    /// Wu et al.
    Wu,
    /// Lei et al.
    Lei,
}

/// The controller FMU's data: parameters, inputs and, after initialisation, the law.
#[derive(Clone, Debug)]
pub struct ControllerFmu {
    law: LawChoice,
    tde: TdeSmcParams,
    wu: WuParams,
    lei: LeiParams,
    nominal: CraneParams,
    limit_force: bool,
    f_max: f64,
    estimator: EstimatorParams,
    y: Measurement,
    controller: Option<Observed>,
    out: ControlOutput,
}

impl Default for ControllerFmu {
    fn default() -> Self {
        Self {
            law: LawChoice::default(),
            tde: TdeSmcParams::PAPER,
            wu: WuParams::PAPER,
            lei: LeiParams::PAPER,
            nominal: CraneParams::NOMINAL,
            limit_force: false,
            f_max: 1000.0,
            estimator: EstimatorParams::MEASURED,
            y: Measurement::default(),
            controller: None,
            out: ControlOutput::default(),
        }
    }
}

impl ControllerFmu {
    /// The deployable set ([`crane::control::presets::deployable`]) on a fresh instance: what
    /// `modelDescription/deployable.ssv` sets (`docs/deployment.md` measures it).
    pub fn deployable() -> Self {
        let (tde, estimator) = crane::control::presets::deployable();
        Self {
            tde,
            estimator,
            ..Self::default()
        }
    }
}

impl ControllerFmu {
    /// A set the tuner wrote, as the deployment study runs it
    /// ([`crane::control::presets::TUNED`]; `docs/deployment/tuned/<rig>.ssv` sets the same).
    pub fn tuned(set: &crane::control::presets::Tuned) -> Self {
        let defaults = Self::default();
        Self {
            tde: set.tde,
            estimator: set.estimator,
            limit_force: set.f_max.is_some(),
            f_max: set.f_max.unwrap_or(defaults.f_max),
            ..defaults
        }
    }
}

const LAWS: &[(&str, &str)] = &[
    (
        "tde_smc",
        "Proposed: time-delay estimation + sliding mode, eq. (18)",
    ),
    ("wu", "Wu et al., nominal model"),
    (
        "lei",
        "Lei et al., nominal model (not reproduced: docs/baselines.md)",
    ),
];
const FORCE_SOURCES: &[(&str, &str)] = &[
    (
        "applied",
        "F_applied from the plant: right under Gauss-Seidel and Jacobi coupling",
    ),
    (
        "own_output",
        "The controller's previous output: right only without coupling delay",
    ),
    (
        "none",
        "No force: N_hat = -Lambda a, acceleration feedback alone (for a drive that lags)",
    ),
];
const WU_READINGS: &[(&str, &str)] = &[
    (
        "literal",
        "Every lost sign a minus, brackets as printed (reproduces the paper)",
    ),
    (
        "product",
        "Reading R: -k_d k_p xi_dot - k_p xi, xi = x - P_d - lambda int sin(theta) - k_E sin(theta)",
    ),
    (
        "split",
        "Reading B: the damping bracket as in literal, then -k_p xi",
    ),
];
const LEI_READINGS: &[(&str, &str)] = &[
    (
        "gains_on_cart",
        "k_p, k_d on the cart terms only (closest to the paper)",
    ),
    ("gains_on_chi", "k_p, k_d on chi and its rate (reading R)"),
];

const ESTIMATORS: &[(&str, &str)] = &[
    (
        "measured",
        "v and omega from the inputs (velocity sensors; the paper's setting)",
    ),
    (
        "kalman",
        "Kalman filter on x and theta alone (v and omega inputs ignored)",
    ),
    (
        "levant",
        "Levant's robust exact differentiator on x and theta alone (v and omega inputs ignored)",
    ),
];
const SWITCHINGS: &[(&str, &str)] = &[
    ("sign", "sgn(s), eq. (18) as printed"),
    ("sat", "sat(s/phi): linear inside the boundary layer"),
    ("tanh", "tanh(s/phi)"),
];

const BIG: Option<f64> = Some(1e6);
const TINY: Option<f64> = Some(1e-6);
/// The largest `Lambda`: Lemma 1's `Λ < 2 M_act` (`M_act ≥ M`) for the largest cart mass
/// the plant accepts, 1e6 kg.
const LAMBDA_MAX: f64 = 2e6;
const ZERO: Option<f64> = Some(0.0);

static VARIABLES: [Variable<ControllerFmu>; 50] = [
    enum_parameter!(
        0,
        "law",
        "Control law",
        "Law",
        LAWS,
        [LawChoice::TdeSmc, LawChoice::Wu, LawChoice::Lei],
        law
    ),
    real_parameter!(
        1,
        "Lambda",
        "TDE gain Lambda, stable for 0 < Lambda < 2 M_act (Lemma 1; the declared max is twice the plant's largest cart mass M)",
        Some("kg"),
        Some(1e-3),
        Some(LAMBDA_MAX),
        tde.lambda
    ),
    real_parameter!(
        2,
        "k_x",
        "Sliding-surface gain k_x",
        Some("1/s"),
        TINY,
        BIG,
        tde.k_x
    ),
    real_parameter!(
        3,
        "eta",
        "Switching gain eta",
        Some("m/s2"),
        ZERO,
        BIG,
        tde.eta
    ),
    real_parameter!(4, "k", "Reaching-law gain k", Some("1/s"), TINY, BIG, tde.k),
    real_parameter!(
        5,
        "P_d",
        "Target position P_d (all laws)",
        Some("m"),
        Some(-1e6),
        BIG,
        tde.trajectory.p_d
    ),
    real_parameter!(
        6,
        "k_v",
        "Trajectory velocity coefficient k_v",
        Some("m/s"),
        TINY,
        Some(1e3),
        tde.trajectory.k_v
    ),
    real_parameter!(
        7,
        "k_a",
        "Trajectory acceleration coefficient k_a",
        Some("m/s2"),
        TINY,
        Some(1e3),
        tde.trajectory.k_a
    ),
    real_parameter!(
        8,
        "epsilon",
        "Trajectory start shift epsilon > 0 (paper: 0.1; 4 reproduces its settling times)",
        None,
        TINY,
        Some(1e3),
        tde.trajectory.epsilon
    ),
    real_parameter!(
        9,
        "k_theta",
        "Anti-sway gain k_theta",
        Some("m/(rad.s)"),
        ZERO,
        Some(1e3),
        tde.trajectory.k_theta
    ),
    enum_parameter!(
        10,
        "force_source",
        "Force paired with the measured acceleration in the TDE",
        "ForceSource",
        FORCE_SOURCES,
        [
            ForceSource::Applied,
            ForceSource::OwnOutput,
            ForceSource::None
        ],
        tde.force_source
    ),
    real_parameter!(11, "wu_k_d", "Wu et al.: k_d", Some("s"), TINY, BIG, wu.k_d),
    real_parameter!(12, "wu_k_E", "Wu et al.: k_E", Some("m"), TINY, BIG, wu.k_e),
    real_parameter!(
        13,
        "wu_k_p",
        "Wu et al.: k_p",
        Some("1/s2"),
        TINY,
        BIG,
        wu.k_p
    ),
    real_parameter!(
        14,
        "wu_lambda",
        "Wu et al.: lambda",
        Some("m/s"),
        TINY,
        BIG,
        wu.lambda
    ),
    enum_parameter!(
        15,
        "wu_reading",
        "Wu et al.: reading of the garbled printed law",
        "WuReading",
        WU_READINGS,
        [WuReading::Literal, WuReading::Product, WuReading::Split],
        wu.reading
    ),
    real_parameter!(
        16,
        "lei_k1",
        "Lei et al.: super-twisting gain k1",
        None,
        ZERO,
        BIG,
        lei.k1
    ),
    real_parameter!(
        17,
        "lei_k2",
        "Lei et al.: super-twisting integral gain k2",
        None,
        ZERO,
        BIG,
        lei.k2
    ),
    real_parameter!(
        18,
        "lei_k_p",
        "Lei et al.: k_p",
        Some("1/s2"),
        TINY,
        BIG,
        lei.k_p
    ),
    real_parameter!(
        19,
        "lei_k_d",
        "Lei et al.: k_d",
        Some("1/s"),
        TINY,
        BIG,
        lei.k_d
    ),
    real_parameter!(
        20,
        "lei_alpha1",
        "Lei et al.: alpha1",
        None,
        TINY,
        Some(1e3),
        lei.alpha1
    ),
    real_parameter!(
        21,
        "lei_alpha2",
        "Lei et al.: alpha2 (negative: the +alpha2 reading)",
        None,
        Some(-1e3),
        Some(1e3),
        lei.alpha2
    ),
    enum_parameter!(
        22,
        "lei_reading",
        "Lei et al.: reading of the garbled printed law",
        "LeiReading",
        LEI_READINGS,
        [LeiReading::GainsOnCart, LeiReading::GainsOnChi],
        lei.reading
    ),
    real_parameter!(
        23,
        "M_nom",
        "Baselines' nominal cart mass",
        Some("kg"),
        Some(1e-3),
        BIG,
        nominal.cart_mass
    ),
    real_parameter!(
        24,
        "m_nom",
        "Baselines' nominal payload mass",
        Some("kg"),
        Some(1e-3),
        BIG,
        nominal.payload_mass
    ),
    real_parameter!(
        25,
        "L_nom",
        "Baselines' nominal cable length",
        Some("m"),
        Some(1e-2),
        Some(1e3),
        nominal.cable_length
    ),
    real_parameter!(
        26,
        "g_nom",
        "Baselines' nominal gravity",
        Some("m/s2"),
        Some(1e-2),
        Some(1e3),
        nominal.gravity
    ),
    Variable {
        vr: 27,
        name: "limit_force",
        description: "Limit the force to |F| <= F_max (off by default, as in the paper)",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        ty: Type::Boolean,
        get: |m| Value::Boolean(m.limit_force),
        set: Some(|m, v| {
            if let Value::Boolean(b) = v {
                m.limit_force = b;
            }
        }),
    },
    real_parameter!(
        28,
        "F_max",
        "Force limit F_max, when limit_force is on",
        Some("N"),
        Some(1e-3),
        Some(1e9),
        f_max
    ),
    real_input!(30, "x", "Cart position", Some("m"), y.x),
    real_input!(31, "v", "Cart velocity", Some("m/s"), y.v),
    real_input!(32, "theta", "Swing angle", Some("rad"), y.theta),
    real_input!(33, "omega", "Swing rate", Some("rad/s"), y.omega),
    real_input!(
        34,
        "F_applied",
        "Force the plant applied over its last step",
        Some("N"),
        y.f_applied
    ),
    real_output!(
        40,
        "F",
        "Force on the cart, held until the next step",
        Some("N"),
        |m: &ControllerFmu| m.out.force
    ),
    real_output!(
        41,
        "x_ref",
        "Reference position x_r (P_d for the baselines)",
        Some("m"),
        |m: &ControllerFmu| m.out.x_ref
    ),
    real_output!(
        42,
        "e",
        "Tracking error e = x - x_r",
        Some("m"),
        |m: &ControllerFmu| m.out.e
    ),
    real_output!(
        43,
        "s",
        "Sliding variable s (Wu: xi; Lei: its surface)",
        None,
        |m: &ControllerFmu| m.out.s
    ),
    real_output!(
        44,
        "N_hat",
        "Lumped-disturbance estimate (TDE, filtered if tau_N > 0; Lei: its integral term)",
        Some("N"),
        |m: &ControllerFmu| m.out.n_hat
    ),
    enum_parameter!(
        50,
        "estimator",
        "Where v and omega come from (all laws)",
        "Estimator",
        ESTIMATORS,
        [
            EstimatorChoice::Measured,
            EstimatorChoice::Kalman,
            EstimatorChoice::Levant
        ],
        estimator.choice
    ),
    real_parameter!(
        51,
        "kf_q_x",
        "Kalman: jerk spectral density of the cart",
        Some("m2/s5"),
        Some(1e-12),
        Some(1e12),
        estimator.q_x
    ),
    real_parameter!(
        52,
        "kf_q_theta",
        "Kalman: angular jerk spectral density of the swing",
        Some("rad2/s5"),
        Some(1e-12),
        Some(1e12),
        estimator.q_theta
    ),
    real_parameter!(
        53,
        "kf_sigma_x",
        "Kalman: standard deviation of the x measurement",
        Some("m"),
        Some(1e-9),
        Some(1.0),
        estimator.sigma_x
    ),
    real_parameter!(
        54,
        "kf_sigma_theta",
        "Kalman: standard deviation of the theta measurement",
        Some("rad"),
        Some(1e-9),
        Some(1.0),
        estimator.sigma_theta
    ),
    real_parameter!(
        55,
        "levant_L_x",
        "Levant: bound of the cart's third derivative",
        Some("m/s3"),
        Some(1e-9),
        Some(1e9),
        estimator.l_x
    ),
    real_parameter!(
        56,
        "levant_L_theta",
        "Levant: bound of the swing angle's third derivative",
        Some("rad/s3"),
        Some(1e-9),
        Some(1e9),
        estimator.l_theta
    ),
    enum_parameter!(
        57,
        "switching",
        "TDE-SMC switching function in eq. (18)",
        "Switching",
        SWITCHINGS,
        [Switching::Sign, Switching::Saturation, Switching::Tanh],
        tde.switching
    ),
    real_parameter!(
        58,
        "phi",
        "TDE-SMC boundary-layer width of sat and tanh",
        Some("m/s"),
        Some(1e-9),
        Some(1e3),
        tde.phi
    ),
    real_parameter!(
        59,
        "tau_N",
        "TDE-SMC: time constant of the low-pass filter on the estimate (0: none)",
        Some("s"),
        ZERO,
        Some(10.0),
        tde.tau_n
    ),
    real_parameter!(
        60,
        "theta_washout",
        "Wash-out time constant of the anti-sway integral (0: the paper's pure integral)",
        Some("s"),
        ZERO,
        Some(1e4),
        tde.trajectory.theta_washout
    ),
];

impl Model for ControllerFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "CraneController",
        model_identifier: "fmu_controller",
        description: "Anti-sway crane controller: TDE-SMC with trajectory planner (Lin & Wu 2026), Wu and Lei baselines",
        version: env!("CARGO_PKG_VERSION"),
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    const PARAMETER_SETS: &'static [ParameterSet<Self>] = &[ParameterSet {
        name: "deployable",
        description: "The deployable controller (docs/deployment.md): position-only sensing (Kalman), \
         sat(s/phi) switching, a filtered time-delay estimate, retuned gains, and a reference \
         that ends at P_d under friction",
        values: Self::deployable,
    }];

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        let p_d = self.tde.trajectory.p_d;
        let law = match self.law {
            LawChoice::TdeSmc => TdeSmc::new(self.tde).map(Law::TdeSmc),
            LawChoice::Wu => Wu::new(WuParams {
                model: self.nominal,
                p_d,
                ..self.wu
            })
            .map(Law::Wu),
            LawChoice::Lei => Lei::new(LeiParams {
                model: self.nominal,
                p_d,
                ..self.lei
            })
            .map(Law::Lei),
        };
        let f_max = self.limit_force.then_some(self.f_max);
        let observed = law.and_then(|law| {
            Ok(Observed {
                estimator: Estimator::new(self.estimator)?,
                controller: Limited::new(law, f_max)?,
            })
        });
        self.controller = Some(observed.map_err(|e| e.to_string())?);
        self.out = ControlOutput::default();
        Ok(())
    }

    fn do_step(&mut self, t: f64, _h: f64) -> Result<(), String> {
        let controller = self.controller.as_mut().ok_or("not initialised")?;
        self.out = controller.sample(t, &self.y).map_err(|e| e.to_string())?;
        Ok(())
    }

    fn save_dynamic(&self, out: &mut Vec<f64>) {
        let o = &self.out;
        out.extend([o.force, o.x_ref, o.e, o.s, o.n_hat]);
        out.push(f64::from(u8::from(self.controller.is_some())));
        if let Some(controller) = &self.controller {
            controller.save(out);
        }
    }

    fn restore_dynamic(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), String> {
        let mut o = [0.0; 5];
        for slot in &mut o {
            *slot = *words.next().ok_or("missing outputs")?;
        }
        let [force, x_ref, e, s, n_hat] = o;
        self.out = ControlOutput {
            force,
            x_ref,
            e,
            s,
            n_hat,
        };
        match words.next() {
            Some(0.0) => Ok(()),
            Some(1.0) => {
                let out = self.out;
                self.initialize(0.0)?;
                self.out = out;
                let controller = self.controller.as_mut().ok_or("not initialised")?;
                controller.restore(words).map_err(|e| e.to_string())
            }
            _ => Err("invalid controller flag".into()),
        }
    }
}

fmi_export::export_fmi2!(ControllerFmu);
fmi_export::export_fmi3!(ControllerFmu);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_declares_a_range_that_excludes_the_meaningless() {
        let classes = fmi_export::table::RangeClasses {
            // Lemma 1's Lambda > 0, the sliding and trajectory gains, epsilon (0 or less
            // starts the transfer at or past its midpoint), the baselines' gains and
            // nominal model, the limit, the estimators' densities, deviations and
            // bounds, the boundary layer.
            positive: &[
                "Lambda",
                "k_x",
                "k",
                "k_v",
                "k_a",
                "epsilon",
                "wu_k_d",
                "wu_k_E",
                "wu_k_p",
                "wu_lambda",
                "lei_k_p",
                "lei_k_d",
                "lei_alpha1",
                "M_nom",
                "m_nom",
                "L_nom",
                "g_nom",
                "F_max",
                "kf_q_x",
                "kf_q_theta",
                "kf_sigma_x",
                "kf_sigma_theta",
                "levant_L_x",
                "levant_L_theta",
                "phi",
            ],
            // Gains and time constants that 0 turns off.
            non_negative: &[
                "eta",
                "k_theta",
                "lei_k1",
                "lei_k2",
                "tau_N",
                "theta_washout",
            ],
            // The target, and Lei's alpha2, whose sign picks the reading
            // (docs/baselines.md).
            signed: &["P_d", "lei_alpha2"],
        };
        let problems = fmi_export::table::range_problems(ControllerFmu::variables(), classes);
        assert!(problems.is_empty(), "{problems:#?}");
    }

    /// The first force of the FMU's law against the same law built directly.
    fn first_force(fmu: &mut ControllerFmu, direct: Law) -> (f64, f64) {
        fmu.y = Measurement {
            x: 0.4,
            v: 0.1,
            theta: 0.05,
            omega: -0.2,
            f_applied: 0.0,
        };
        fmu.initialize(0.0).unwrap();
        fmu.do_step(0.0, 1e-3).unwrap();
        let mut direct = Limited::new(direct, None).unwrap();
        let _: &Observed = fmu.controller.as_ref().unwrap();
        (fmu.out.force, direct.sample(0.0, &fmu.y).unwrap().force)
    }

    #[test]
    fn the_baselines_use_the_nominal_model_and_the_target_set_on_the_fmu() {
        let model = CraneParams {
            payload_mass: 20.0,
            cable_length: 1.8,
            ..CraneParams::NOMINAL
        };
        let p_d = 5.0;
        let mut fmu = ControllerFmu {
            law: LawChoice::Wu,
            nominal: model,
            ..ControllerFmu::default()
        };
        fmu.tde.trajectory.p_d = p_d;
        let wu = Wu::new(WuParams {
            model,
            p_d,
            ..WuParams::PAPER
        })
        .unwrap();
        let (a, b) = first_force(&mut fmu, Law::Wu(wu));
        assert_eq!(a, b);
        assert_eq!(fmu.out.x_ref, p_d);
        let mut fmu = ControllerFmu {
            law: LawChoice::Lei,
            nominal: model,
            ..ControllerFmu::default()
        };
        fmu.tde.trajectory.p_d = p_d;
        let lei = Lei::new(LeiParams {
            model,
            p_d,
            ..LeiParams::PAPER
        })
        .unwrap();
        let (a, b) = first_force(&mut fmu, Law::Lei(lei));
        assert_eq!(a, b);
        // Against the paper's nominal model and target the force differs.
        let paper = Wu::new(WuParams::PAPER).unwrap();
        let mut fmu = ControllerFmu {
            law: LawChoice::Wu,
            nominal: model,
            ..ControllerFmu::default()
        };
        let (a, b) = first_force(&mut fmu, Law::Wu(paper));
        assert_ne!(a, b);
    }

    #[test]
    fn the_deployable_instance_computes_what_the_study_measured() {
        let mut fmu = ControllerFmu::deployable();
        fmu.initialize(0.0).unwrap();
        let mut study = studies::deployment::Candidate::Deployable
            .controller(2)
            .unwrap();
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            fmu.y = Measurement {
                x: 0.5 * t.min(3.0),
                v: 0.0,
                theta: 0.02 * (t - 1.5).clamp(-1.0, 1.0),
                omega: 0.0,
                f_applied: fmu.out.force,
            };
            fmu.do_step(t, 1e-3).unwrap();
            let direct = study.sample(t, &fmu.y).unwrap();
            assert_eq!(fmu.out, direct, "t = {t}");
        }
        // And differs from the paper's default instance.
        assert_ne!(fmu.tde, ControllerFmu::default().tde);
    }

    #[test]
    fn with_an_estimator_a_nan_position_fails_the_step_and_the_velocities_are_ignored() {
        let mut fmu = ControllerFmu::deployable();
        fmu.initialize(0.0).unwrap();
        fmu.do_step(0.0, 1e-3).unwrap();
        let mut ignored = fmu.clone();
        ignored.y.v = f64::NAN;
        ignored.y.omega = f64::INFINITY;
        ignored.do_step(1e-3, 1e-3).unwrap();
        fmu.do_step(1e-3, 1e-3).unwrap();
        assert_eq!(ignored.out, fmu.out, "v and omega are not read");
        for (bad, message) in [
            (
                Measurement {
                    x: f64::NAN,
                    ..fmu.y
                },
                "x = NaN is not a finite number",
            ),
            (
                Measurement {
                    theta: f64::NEG_INFINITY,
                    ..fmu.y
                },
                "theta = -inf is not a finite number",
            ),
        ] {
            let mut f = fmu.clone();
            f.y = bad;
            let e = f.do_step(2e-3, 1e-3).unwrap_err();
            assert!(e.contains(message), "{e}");
        }
    }
}
