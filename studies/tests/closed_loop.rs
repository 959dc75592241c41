//! Closed-loop behaviour of the controllers on the exact plant, through the
//! reference runner (SPEC §5).

use crane::control::{
    ControlOutput, ForceSource, Law, TdeSmc, TdeSmcParams, Wu, WuParams, WuReading,
};
use crane::runner::Coupling;
use crane::trajectory::TrajectoryParams;
use studies::paper::{Case, Method, Outcome, simulate, simulate_with};

fn proposed(epsilon: f64, lambda: f64, force_source: ForceSource) -> Law {
    let params = TdeSmcParams {
        lambda,
        force_source,
        trajectory: TrajectoryParams {
            epsilon,
            ..TrajectoryParams::PAPER
        },
        ..TdeSmcParams::PAPER
    };
    Law::TdeSmc(TdeSmc::new(params).unwrap())
}

fn peak_force(control: &[ControlOutput]) -> f64 {
    control.iter().fold(0.0, |m, c| m.max(c.force.abs()))
}

/// Settled within the case's band, close to the target, no wild swing.
fn assert_settles(o: &Outcome, what: &str) {
    let m = o.metrics;
    let t_s = m
        .settling_time
        .unwrap_or_else(|| panic!("{what}: never settles: {m:?}"));
    assert!(t_s < 8.0, "{what}: {m:?}");
    assert!(m.steady_state_error < 0.1, "{what}: {m:?}");
    assert!(m.theta_max_deg < 20.0, "{what}: {m:?}");
}

#[test]
fn tde_smc_settles_in_every_load_case_with_both_couplings() {
    for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
        for method in [Method::ProposedPrinted, Method::ProposedReproduced] {
            for coupling in Coupling::ALL {
                let o = simulate(case, method, coupling).unwrap();
                assert_settles(
                    &o,
                    &format!("{} {} {}", case.name(), method.name(), coupling.name()),
                );
                assert!(o.metrics.steady_state_error < 0.02);
            }
        }
    }
}

#[test]
fn tde_smc_rejects_the_paper_disturbance() {
    for coupling in Coupling::ALL {
        let o = simulate(Case::Disturbed, Method::ProposedReproduced, coupling).unwrap();
        assert_settles(&o, coupling.name());
    }
}

#[test]
fn without_delay_both_force_sources_are_the_same_force() {
    // Under Gauss–Seidel the plant applies exactly the controller's last output.
    for case in [Case::Nominal, Case::HeavyLong] {
        let run = |source| {
            simulate_with(case, proposed(4.0, 35.0, source), Coupling::GaussSeidel).unwrap()
        };
        assert_eq!(
            run(ForceSource::Applied).trace,
            run(ForceSource::OwnOutput).trace
        );
    }
}

#[test]
fn naive_pairing_diverges_under_jacobi_which_is_why_applied_is_the_default() {
    // With one step of coupling delay the controller's previous output is not the
    // force behind the measured acceleration: the estimate (8) feeds back on itself.
    for case in [Case::Nominal, Case::HeavyLong] {
        let diverged_by = |t_max: f64| match simulate_with(
            case,
            proposed(4.0, 35.0, ForceSource::OwnOutput),
            Coupling::Jacobi,
        ) {
            Err(failure) => failure.t < t_max || peak_force(&failure.trace.control) > 1e4,
            Ok(o) => {
                let n = (t_max / 1e-3) as usize;
                peak_force(&o.trace.control[..n]) > 1e4
            }
        };
        assert!(diverged_by(0.2), "{}", case.name());
        // The default pairing under the same coupling tracks like the delay-free loop.
        let delayed = simulate_with(
            case,
            proposed(4.0, 35.0, ForceSource::Applied),
            Coupling::Jacobi,
        )
        .unwrap();
        let direct = simulate_with(
            case,
            proposed(4.0, 35.0, ForceSource::Applied),
            Coupling::GaussSeidel,
        )
        .unwrap();
        let (a, b) = (delayed.metrics, direct.metrics);
        assert!(
            (a.settling_time.unwrap() - b.settling_time.unwrap()).abs() <= 2e-3,
            "{a:?} {b:?}"
        );
        assert!(
            (a.theta_max_deg - b.theta_max_deg).abs() < 0.01,
            "{a:?} {b:?}"
        );
    }
}

#[test]
fn lambda_beyond_twice_the_cart_inertia_is_unstable() {
    // The sampled TDE error obeys ε_{k+1} ≈ (1 − Λ/M_act) ε_k: stable for
    // 0 < Λ < 2 M_act (M_act ≥ M = 24 kg). Λ = 60 violates it and diverges; Λ = 5,
    // far below, still tracks (docs/reproduction.md scans the boundary).
    for coupling in Coupling::ALL {
        let unstable = simulate_with(
            Case::Nominal,
            proposed(4.0, 60.0, ForceSource::Applied),
            coupling,
        );
        let diverged = match unstable {
            Err(_) => true,
            Ok(o) => o.metrics.settling_time.is_none() && peak_force(&o.trace.control) > 1e5,
        };
        assert!(diverged, "{}", coupling.name());
        let slow_gain = simulate_with(
            Case::Nominal,
            proposed(4.0, 5.0, ForceSource::Applied),
            coupling,
        )
        .unwrap();
        assert_settles(&slow_gain, coupling.name());
    }
}

#[test]
fn wu_stops_short_of_the_target_under_friction() {
    for coupling in Coupling::ALL {
        let o = simulate(Case::Disturbed, Method::Wu, coupling).unwrap();
        let end = o.trace.plant.last().unwrap().state;
        assert_eq!(o.metrics.settling_time, None);
        assert!((2.3..2.5).contains(&end.x), "at {} m after 20 s", end.x);
        // tanh(50 ẋ) has no true stiction: the cart only creeps on, at under 3 cm/s.
        assert!(end.v.abs() < 0.03, "still moving at {} m/s", end.v);
        // Without friction the same law reaches the target.
        let free = simulate(Case::Nominal, Method::Wu, coupling).unwrap();
        assert!(free.metrics.steady_state_error < 1e-3, "{:?}", free.metrics);
    }
}

#[test]
fn wu_reading_r_matches_the_independent_check_of_spec_section_4() {
    // SPEC §4 quotes t_s of an independent implementation of reading R: 8.08, 9.60, 13.63 s.
    let params = WuParams {
        reading: WuReading::Product,
        ..WuParams::PAPER
    };
    for (case, t_s) in [
        (Case::Nominal, 8.08),
        (Case::LightShort, 9.60),
        (Case::HeavyLong, 13.63),
    ] {
        let law = Law::Wu(Wu::new(params).unwrap());
        let m = simulate_with(case, law, Coupling::GaussSeidel)
            .unwrap()
            .metrics;
        assert!(
            (m.settling_time.unwrap() - t_s).abs() < 0.01,
            "{}: {m:?}",
            case.name()
        );
    }
}

#[test]
fn wu_default_reading_reproduces_the_papers_table_1() {
    for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
        let m = simulate(case, Method::Wu, Coupling::GaussSeidel)
            .unwrap()
            .metrics;
        let paper = Method::Wu.published(case);
        let t_s = m.settling_time.unwrap();
        assert!(
            (t_s - paper.settling_time.unwrap()).abs() < 0.15,
            "{}: {m:?}",
            case.name()
        );
        assert!(
            (m.theta_max_deg - paper.theta_max_deg).abs() < 0.1,
            "{}: {m:?}",
            case.name()
        );
    }
}

#[test]
fn every_method_and_case_runs_to_the_end_with_finite_samples() {
    for case in Case::ALL {
        for method in Method::ALL {
            for coupling in Coupling::ALL {
                let o = simulate(case, method, coupling).unwrap();
                assert_eq!(o.trace.plant.len(), 20_001);
                assert_eq!(o.trace.control.len(), 20_000);
                // t_k = k·h up to and including t_N = N·h.
                assert!(
                    o.trace
                        .t
                        .iter()
                        .enumerate()
                        .all(|(k, &t)| t == k as f64 * 1e-3)
                );
                assert_eq!(o.trace.t.len(), 20_001);
                // The trace is allocated once, at its length: a long run's memory is its
                // samples, not the up to twice as much of a vector grown while stepping.
                assert_eq!(
                    (
                        o.trace.t.capacity(),
                        o.trace.plant.capacity(),
                        o.trace.control.capacity()
                    ),
                    (20_001, 20_001, 20_000)
                );
                assert!(
                    o.trace
                        .control
                        .iter()
                        .all(|c| c.force.is_finite() && c.x_ref.is_finite())
                );
            }
        }
    }
}

/// The TDE-SMC (ϵ = 4) with the anti-sway integral washed out over `t_w` on the crane
/// with payload `m` and the paper's friction and drag (or none): final |x − P_d| after
/// `seconds`, and θ_max.
fn washed_out(t_w: f64, m: f64, friction: bool, seconds: usize) -> (f64, f64) {
    use crane::plant::{DisturbanceModel, Plant};
    let params = TdeSmcParams {
        trajectory: TrajectoryParams {
            epsilon: 4.0,
            theta_washout: t_w,
            ..TrajectoryParams::PAPER
        },
        ..TdeSmcParams::PAPER
    };
    let mut config = Case::Nominal.plant();
    config.params.payload_mass = m;
    if friction {
        config.disturbance = DisturbanceModel::Paper;
    }
    let mut plant = Plant::new(config).unwrap();
    let mut law = Law::TdeSmc(TdeSmc::new(params).unwrap());
    let steps = seconds * 1000;
    let trace =
        crane::runner::run(&mut plant, &mut law, Coupling::GaussSeidel, 1e-3, steps).unwrap();
    let x = trace.x();
    let theta_max = trace
        .theta()
        .iter()
        .fold(0.0_f64, |a, t| a.max(t.abs()))
        .to_degrees();
    ((x[x.len() - 1] - 3.0).abs(), theta_max)
}

#[test]
fn a_washed_out_anti_sway_integral_ends_at_the_target() {
    for m in [1.0, 8.0, 40.0] {
        let (stuck, theta_paper) = washed_out(0.0, m, true, 20);
        let (friction, theta) = washed_out(2.0, m, true, 20);
        let (free, _) = washed_out(2.0, m, false, 20);
        let (later, _) = washed_out(2.0, m, false, 40);
        println!(
            "m = {m} kg: final error {stuck:.4} m with the integral, {friction:.2e} m washed out \
             ({free:.2e} m without friction, {later:.2e} m at 40 s); θ_max {theta_paper:.2}° → \
             {theta:.2}°"
        );
        // With the integral the cart stops short under friction (the 0.454 m at
        // 1 kg); washed out it ends at P_d, and without friction converges onto it.
        assert!(stuck > 0.01, "m = {m}: {stuck}");
        assert!(friction < 5e-3, "m = {m}: {friction}");
        assert!(
            free < 1e-3 && later < free / 10.0,
            "m = {m}: {free} {later}"
        );
    }
}
