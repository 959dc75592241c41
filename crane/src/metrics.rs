//! Performance metrics of the paper's Tables 1 and 2.
//!
//! ```text
//! t_s   = the earliest sample time after which |x − P_d| ≤ band·|P_d| until the end
//!         (band 2 % in Table 1, 5 % in Table 2); none if the last sample is outside
//! M_p   = max(0, (max x − P_d) / P_d) · 100                 [%]
//! θ_max = max |θ|                                          [°]
//! E_ss  = |x(t_end) − P_d|                                 [m]
//! ```

use crate::error::{Error, positive};

/// The four metrics of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Settling time `t_s` [s]; `None` (N/A) when the cart never settles.
    pub settling_time: Option<f64>,
    /// Overshoot `M_p` [%].
    pub overshoot: f64,
    /// Largest swing `θ_max` [°].
    pub theta_max_deg: f64,
    /// Steady-state error `E_ss = |x(t_end) − P_d|` [m].
    pub steady_state_error: f64,
}

/// The metrics of the samples `(t, x, θ)` for target `p_d` and settling `band`
/// (a fraction: 0.02 for 2 %).
pub fn evaluate(
    t: &[f64],
    x: &[f64],
    theta: &[f64],
    p_d: f64,
    band: f64,
) -> Result<Metrics, Error> {
    if p_d == 0.0 || !p_d.is_finite() {
        return Err(Error::Parameter {
            name: "P_d",
            value: p_d,
            allowed: "finite and != 0",
        });
    }
    positive("band", band)?;
    if t.is_empty() || t.len() != x.len() || t.len() != theta.len() {
        return Err(Error::Parameter {
            name: "samples",
            value: t.len() as f64,
            allowed: "> 0, with t, x and theta of equal length",
        });
    }
    let tolerance = band * p_d.abs();
    let last_outside = x.iter().rposition(|&x| (x - p_d).abs() > tolerance);
    let settling_time = match last_outside {
        None => Some(t[0]),
        Some(i) => t.get(i + 1).copied(),
    };
    let x_max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let theta_max = theta.iter().fold(0.0_f64, |m, th| m.max(th.abs()));
    Ok(Metrics {
        settling_time,
        overshoot: ((x_max - p_d) / p_d).max(0.0) * 100.0,
        theta_max_deg: theta_max.to_degrees(),
        steady_state_error: (x[x.len() - 1] - p_d).abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_made_step_response() {
        // x rises to 3.3 (10 % overshoot) at t = 2, back inside 2 % from t = 4 on.
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let x = [0.0, 2.0, 3.3, 3.1, 3.05, 2.99];
        let theta = [0.0, 0.1, -0.2, 0.05, 0.0, 0.0];
        let m = evaluate(&t, &x, &theta, 3.0, 0.02).unwrap();
        assert_eq!(m.settling_time, Some(4.0));
        assert!((m.overshoot - 10.0).abs() < 1e-12);
        assert!((m.theta_max_deg - 0.2_f64.to_degrees()).abs() < 1e-12);
        assert!((m.steady_state_error - 0.01).abs() < 1e-12);
        // With a 5 % band (0.15 m) it is inside from t = 3 on.
        assert_eq!(
            evaluate(&t, &x, &theta, 3.0, 0.05).unwrap().settling_time,
            Some(3.0)
        );
    }

    #[test]
    fn never_settling_and_never_overshooting() {
        let t = [0.0, 1.0, 2.0];
        let x = [0.0, 2.0, 2.4];
        let m = evaluate(&t, &x, &[0.0; 3], 3.0, 0.05).unwrap();
        assert_eq!(m.settling_time, None);
        assert_eq!(m.overshoot, 0.0);
        assert!((m.steady_state_error - 0.6).abs() < 1e-12);
        // Inside the band from the first sample on.
        assert_eq!(
            evaluate(&t, &[3.0; 3], &[0.0; 3], 3.0, 0.02)
                .unwrap()
                .settling_time,
            Some(0.0)
        );
    }

    #[test]
    fn a_sample_on_the_band_edge_is_settled() {
        // |x − P_d| ≤ band·|P_d| is inside: with P_d = 4 and a 25 % band the edge is
        // 1 m exactly (binary-exact), so x = 5 from t = 1 on has settled at t = 1.
        let t = [0.0, 1.0, 2.0];
        let m = evaluate(&t, &[0.0, 5.0, 5.0], &[0.0; 3], 4.0, 0.25).unwrap();
        assert_eq!(m.settling_time, Some(1.0));
    }

    #[test]
    fn bad_input_is_refused() {
        assert!(evaluate(&[], &[], &[], 3.0, 0.02).is_err());
        assert!(evaluate(&[0.0], &[0.0, 1.0], &[0.0], 3.0, 0.02).is_err());
        assert!(evaluate(&[0.0], &[0.0], &[0.0], 0.0, 0.02).is_err());
        assert!(evaluate(&[0.0], &[0.0], &[0.0], 3.0, 0.0).is_err());
    }
}
