//! The paper's experiments (§6): load cases, methods with their published gains,
//! and the published Tables 1 and 2, for side-by-side comparison.
//!
//! Only the plant changes between cases; every controller keeps its gains (and the
//! baselines their nominal model), as in the paper.

use crane::control::{Law, Lei, LeiParams, TdeSmc, TdeSmcParams, Wu, WuParams};
use crane::metrics::{self, Metrics};
use crane::plant::{CraneParams, DisturbanceModel, Plant, PlantConfig};
use crane::runner::{self, Coupling, RunFailure, Trace};
use crane::trajectory::TrajectoryParams;

/// Communication step of the paper's simulations [s].
pub const H: f64 = 1e-3;
/// Simulated time [s].
pub const T_END: f64 = 20.0;
/// Number of communication steps in one run.
pub const STEPS: usize = 20_000;

/// A load case of §6.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// `m = 8 kg, L = 1.2 m` (§6.1).
    Nominal,
    /// `m = 2 kg, L = 0.8 m` (§6.2).
    LightShort,
    /// `m = 20 kg, L = 1.8 m` (§6.3).
    HeavyLong,
    /// Nominal crane with the friction and drag of §6.4.
    Disturbed,
}

impl Case {
    /// All four, in the paper's order.
    pub const ALL: [Case; 4] = [
        Case::Nominal,
        Case::LightShort,
        Case::HeavyLong,
        Case::Disturbed,
    ];

    /// Name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Case::Nominal => "nominal",
            Case::LightShort => "light-short",
            Case::HeavyLong => "heavy-long",
            Case::Disturbed => "disturbed",
        }
    }

    /// The plant of this case.
    pub fn plant(self) -> PlantConfig {
        let (payload_mass, cable_length, disturbance) = match self {
            Case::Nominal => (8.0, 1.2, DisturbanceModel::None),
            Case::LightShort => (2.0, 0.8, DisturbanceModel::None),
            Case::HeavyLong => (20.0, 1.8, DisturbanceModel::None),
            Case::Disturbed => (8.0, 1.2, DisturbanceModel::Paper),
        };
        PlantConfig {
            params: CraneParams {
                payload_mass,
                cable_length,
                ..CraneParams::NOMINAL
            },
            disturbance,
            ..PlantConfig::default()
        }
    }

    /// Settling band: 2 % in Table 1, 5 % in Table 2.
    pub fn band(self) -> f64 {
        match self {
            Case::Disturbed => 0.05,
            _ => 0.02,
        }
    }
}

/// A controller with its published gains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// TDE-SMC with `ϵ = 0.1`, as printed.
    ProposedPrinted,
    /// TDE-SMC with `ϵ = 4`, which reproduces the paper's settling times.
    ProposedReproduced,
    /// Wu et al., nominal model.
    Wu,
    /// Lei et al., nominal model.
    Lei,
}

impl Method {
    /// All four.
    pub const ALL: [Method; 4] = [
        Method::ProposedPrinted,
        Method::ProposedReproduced,
        Method::Wu,
        Method::Lei,
    ];

    /// Name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Method::ProposedPrinted => "proposed (eps=0.1)",
            Method::ProposedReproduced => "proposed (eps=4)",
            Method::Wu => "Wu et al.",
            Method::Lei => "Lei et al.",
        }
    }

    /// A fresh controller with the method's gains.
    pub fn controller(self) -> Law {
        let proposed = |epsilon| {
            let trajectory = TrajectoryParams {
                epsilon,
                ..TrajectoryParams::PAPER
            };
            let params = TdeSmcParams {
                trajectory,
                ..TdeSmcParams::PAPER
            };
            Law::TdeSmc(TdeSmc::new(params).expect("the paper's gains are valid"))
        };
        match self {
            Method::ProposedPrinted => proposed(TrajectoryParams::EPSILON_PRINTED),
            Method::ProposedReproduced => proposed(TrajectoryParams::EPSILON_REPRODUCED),
            Method::Wu => Law::Wu(Wu::new(WuParams::PAPER).expect("the paper's gains are valid")),
            Method::Lei => {
                Law::Lei(Lei::new(LeiParams::PAPER).expect("the paper's gains are valid"))
            }
        }
    }

    /// The paper's published values for this method in `case`.
    pub fn published(self, case: Case) -> Published {
        let row = |t_s, m_p, theta_max_deg| Published {
            settling_time: Some(t_s),
            overshoot: Some(m_p),
            theta_max_deg,
            steady_state_error: None,
        };
        let disturbed = |settling_time, e_ss, theta_max_deg| Published {
            settling_time,
            overshoot: None,
            theta_max_deg,
            steady_state_error: Some(e_ss),
        };
        match (self, case) {
            (Method::Wu, Case::Nominal) => row(7.23, 0.23, 2.93),
            (Method::Wu, Case::LightShort) => row(9.87, 0.00, 3.20),
            (Method::Wu, Case::HeavyLong) => row(13.46, 5.90, 2.49),
            (Method::Wu, Case::Disturbed) => disturbed(None, 0.58, 2.17),
            (Method::Lei, Case::Nominal) => row(6.49, 1.92, 9.32),
            (Method::Lei, Case::LightShort) => row(7.31, 3.18, 10.15),
            (Method::Lei, Case::HeavyLong) => row(8.40, 7.55, 8.05),
            (Method::Lei, Case::Disturbed) => disturbed(Some(4.84), 0.10, 8.89),
            (_, Case::Nominal) => row(6.64, 0.00, 2.74),
            (_, Case::LightShort) => row(6.68, 0.00, 2.66),
            (_, Case::HeavyLong) => row(6.62, 0.13, 2.82),
            (_, Case::Disturbed) => disturbed(Some(6.58), 0.09, 2.81),
        }
    }
}

/// A row of the paper's Table 1 or 2 (`None`: not published, or N/A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Published {
    /// `t_s` [s] (`None` in Table 2 means N/A: never settles).
    pub settling_time: Option<f64>,
    /// `M_p` [%] (Table 1 only).
    pub overshoot: Option<f64>,
    /// `θ_max` [°].
    pub theta_max_deg: f64,
    /// `E_ss` [m] (Table 2 only).
    pub steady_state_error: Option<f64>,
}

/// One simulated experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Every sample.
    pub trace: Trace,
    /// The metrics of the trace.
    pub metrics: Metrics,
}

/// Runs `controller` on the plant of `case` for 20 s at 1 ms.
pub fn simulate_with(
    case: Case,
    mut controller: Law,
    coupling: Coupling,
) -> Result<Outcome, Box<RunFailure>> {
    let mut plant = Plant::new(case.plant()).expect("the paper's plants are valid");
    let trace = runner::run(&mut plant, &mut controller, coupling, H, STEPS)?;
    let metrics = metrics::evaluate(&trace.t, &trace.x(), &trace.theta(), 3.0, case.band())
        .expect("a complete trace has valid metrics");
    Ok(Outcome { trace, metrics })
}

/// Runs `method` on `case`.
pub fn simulate(
    case: Case,
    method: Method,
    coupling: Coupling,
) -> Result<Outcome, Box<RunFailure>> {
    simulate_with(case, method.controller(), coupling)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_words_of_the_command_lines_and_tables() {
        // crane-master parses the case names; the tables print all three.
        let cases: Vec<_> = Case::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(cases, ["nominal", "light-short", "heavy-long", "disturbed"]);
        let methods: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(
            methods,
            [
                "proposed (eps=0.1)",
                "proposed (eps=4)",
                "Wu et al.",
                "Lei et al."
            ]
        );
        let couplings: Vec<_> = Coupling::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(couplings, ["Gauss-Seidel", "Jacobi"]);
    }

    #[test]
    fn the_two_proposed_methods_differ_in_epsilon_only() {
        let params = |m: Method| match m.controller() {
            Law::TdeSmc(c) => *c.params(),
            other => panic!("{other:?}"),
        };
        let (printed, reproduced) = (
            params(Method::ProposedPrinted),
            params(Method::ProposedReproduced),
        );
        assert_eq!(printed.trajectory.epsilon, 0.1);
        assert_eq!(reproduced.trajectory.epsilon, 4.0);
        let mut same = reproduced;
        same.trajectory.epsilon = 0.1;
        assert_eq!(same, printed);
        assert_eq!(printed, TdeSmcParams::PAPER);
        assert!(matches!(Method::Wu.controller(), Law::Wu(_)));
        assert!(matches!(Method::Lei.controller(), Law::Lei(_)));
    }
}
