//! The exact Jacobian of the crane's right-hand side (`crate::plant`, equations (1)–(2)
//! with the paper's friction and drag), for directional derivatives and linearisation.
//!
//! With `s = sin θ`, `c = cos θ`, the state `(x, v, θ, ω)`, the inputs `(F, d1_ext,
//! d2_ext)` and `d1 = d1_ext + d1_model`, `d2 = d2_ext + d2_model`:
//!
//! ```text
//! ẋ = v,  θ̇ = ω
//! v̇ = N / D,   N = F + d1 + m L ω² s + m g s c − c d2 / L,   D = M + m s²
//! ω̇ = (d2 / (m L) − c v̇ − g s) / L
//! ```
//!
//! so that, for any variable `q`,
//!
//! ```text
//! ∂v̇/∂q = (∂N/∂q − v̇ ∂D/∂q) / D
//! ∂ω̇/∂q = (∂d2/∂q / (m L) − c ∂v̇/∂q − v̇ ∂c/∂q − g ∂s/∂q) / L
//! ∂N/∂v = ∂d1/∂v − (c/L) ∂d2/∂v
//! ∂N/∂θ = m L ω² c + m g (c² − s²) + s d2 / L + ∂d1/∂θ − (c/L) ∂d2/∂θ,   ∂D/∂θ = 2 m s c
//! ∂N/∂ω = 2 m L ω s + ∂d1/∂ω − (c/L) ∂d2/∂ω
//! ∂N/∂F = ∂N/∂d1_ext = 1,   ∂N/∂d2_ext = −c/L,   ∂d2/∂d2_ext = 1
//! ```
//!
//! and, for the disturbance model of §6.4 (`d1_model = −(5.5 v + 5 tanh(50 v) + 2 v|v| +
//! 0.5 L ω c)`, `d2_model = −0.5 L (v c + L ω)`; none for `DisturbanceModel::None`):
//!
//! ```text
//! ∂d1/∂v = −(5.5 + 250 (1 − tanh²(50 v)) + 4|v|),  ∂d1/∂θ = 0.5 L ω s,  ∂d1/∂ω = −0.5 L c
//! ∂d2/∂v = −0.5 L c,                               ∂d2/∂θ = 0.5 L v s,  ∂d2/∂ω = −0.5 L²
//! ```
//!
//! With respect to the parameters `(M, m, L, g)` (`∂D/∂M = 1`, `∂D/∂m = s²`):
//!
//! ```text
//! ∂N/∂m = L ω² s + g s c,   ∂N/∂g = m s c,   ∂N/∂L = m ω² s + c d2 / L² + ∂d1/∂L − (c/L) ∂d2/∂L
//! ∂ω̇/∂m = (−d2 / (m² L) + ∂d2/∂m / (m L) − c ∂v̇/∂m) / L,   ∂ω̇/∂g = (−c ∂v̇/∂g − s) / L
//! ∂ω̇/∂L = (−d2 / (m L²) + ∂d2/∂L / (m L) − c ∂v̇/∂L − ω̇) / L
//! ∂d1/∂L = −0.5 ω c,   ∂d2/∂L = −0.5 (v c + 2 L ω)   (§6.4; M, m, g enter neither)
//! ```
//!
//! Nothing depends on `x`. Every entry is the derivative of the computed right-hand side
//! at the same point, not a difference quotient; `v|v|` is differentiable everywhere
//! (`2|v|`), and so is `tanh`.

use crate::plant::{DisturbanceModel, PlantConfig, State};

/// `∂f/∂state`, `∂f/∂input` and `∂f/∂parameter` of the right-hand side `f = (ẋ, v̇, θ̇,
/// ω̇)`: rows in that order; state columns `x, v, θ, ω`; input columns `F, d1_ext,
/// d2_ext`; parameter columns `M, m, L, g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobian {
    /// `A = ∂f/∂(x, v, θ, ω)`.
    pub states: [[f64; 4]; 4],
    /// `B = ∂f/∂(F, d1_ext, d2_ext)`.
    pub inputs: [[f64; 3]; 4],
    /// `∂f/∂(M, m, L, g)`.
    pub parameters: [[f64; 4]; 4],
    /// `∂(d1_model, d2_model)/∂(x, v, θ, ω)`: the disturbance model's part of the total
    /// disturbances `d1`, `d2` (whose `∂/∂d_ext` is 1).
    pub disturbances: [[f64; 4]; 2],
    /// `∂(d1_model, d2_model)/∂(M, m, L, g)`.
    pub disturbance_parameters: [[f64; 4]; 2],
}

/// Partial derivatives of one quantity with respect to `(v, θ, ω, F, d1_ext, d2_ext, M,
/// m, L, g)`.
type Partials = [f64; 10];
/// The columns of `M`, `m`, `L`, `g` in [`Partials`].
const CART_MASS: usize = 6;
const PAYLOAD_MASS: usize = 7;
const CABLE_LENGTH: usize = 8;
const GRAVITY: usize = 9;

impl PlantConfig {
    /// The exact Jacobian of [`PlantConfig::derivative`] at state `s` with the force
    /// `force` and the external disturbances `d1_ext`, `d2_ext`.
    pub fn jacobian(&self, s: &State, force: f64, d1_ext: f64, d2_ext: f64) -> Jacobian {
        let p = &self.params;
        let (big_m, m, l, g) = (p.cart_mass, p.payload_mass, p.cable_length, p.gravity);
        let (sin, cos) = libm::sincos(s.theta);
        let (d1_model, d2_model) = self.disturbance.evaluate(p, s);
        let (d1, d2) = (d1_ext + d1_model, d2_ext + d2_model);
        let (dd1, dd2) = self.disturbance_partials(s, sin, cos, l);
        let dd1: Partials = [dd1[0], dd1[1], dd1[2], 0.0, 1.0, 0.0, 0.0, 0.0, dd1[3], 0.0];
        let dd2: Partials = [dd2[0], dd2[1], dd2[2], 0.0, 0.0, 1.0, 0.0, 0.0, dd2[3], 0.0];
        let n = force + d1 + m * l * s.omega * s.omega * sin + m * g * sin * cos - cos * d2 / l;
        let d = big_m + m * sin * sin;
        let v_dot = n / d;
        let mut dn: Partials = std::array::from_fn(|k| dd1[k] - cos / l * dd2[k]);
        dn[1] += m * l * s.omega * s.omega * cos + m * g * (cos * cos - sin * sin) + sin * d2 / l;
        dn[2] += 2.0 * m * l * s.omega * sin;
        dn[3] += 1.0;
        dn[PAYLOAD_MASS] += l * s.omega * s.omega * sin + g * sin * cos;
        dn[CABLE_LENGTH] += m * s.omega * s.omega * sin + cos * d2 / (l * l);
        dn[GRAVITY] += m * sin * cos;
        let mut dd: Partials = [0.0; 10];
        (dd[1], dd[CART_MASS], dd[PAYLOAD_MASS]) = (2.0 * m * sin * cos, 1.0, sin * sin);
        let dv: Partials = std::array::from_fn(|k| (dn[k] - v_dot * dd[k]) / d);
        let (mut dcos, mut dsin): (Partials, Partials) = ([0.0; 10], [0.0; 10]);
        (dcos[1], dsin[1]) = (-sin, cos);
        let mut dw: Partials = std::array::from_fn(|k| {
            (dd2[k] / (m * l) - cos * dv[k] - v_dot * dcos[k] - g * dsin[k]) / l
        });
        // The parameters also enter through 1/(m L), g and the outer 1/L.
        let w_dot = (d2 / (m * l) - cos * v_dot - g * sin) / l;
        dw[PAYLOAD_MASS] -= d2 / (m * m * l) / l;
        dw[CABLE_LENGTH] -= (d2 / (m * l * l) + w_dot) / l;
        dw[GRAVITY] -= sin / l;
        // Rows ẋ, v̇, θ̇, ω̇; columns x, v, θ, ω (nothing depends on x).
        let states = [
            [0.0, 1.0, 0.0, 0.0],
            [0.0, dv[0], dv[1], dv[2]],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, dw[0], dw[1], dw[2]],
        ];
        let inputs = [
            [0.0; 3],
            [dv[3], dv[4], dv[5]],
            [0.0; 3],
            [dw[3], dw[4], dw[5]],
        ];
        let parameters = [
            [0.0; 4],
            std::array::from_fn(|k| dv[CART_MASS + k]),
            [0.0; 4],
            std::array::from_fn(|k| dw[CART_MASS + k]),
        ];
        let disturbances = [[0.0, dd1[0], dd1[1], dd1[2]], [0.0, dd2[0], dd2[1], dd2[2]]];
        let disturbance_parameters = [
            std::array::from_fn(|k| dd1[CART_MASS + k]),
            std::array::from_fn(|k| dd2[CART_MASS + k]),
        ];
        Jacobian {
            states,
            inputs,
            parameters,
            disturbances,
            disturbance_parameters,
        }
    }

    /// `(∂d1, ∂d2)` of the disturbance model with respect to `(v, θ, ω, L)`.
    fn disturbance_partials(&self, s: &State, sin: f64, cos: f64, l: f64) -> ([f64; 4], [f64; 4]) {
        match self.disturbance {
            DisturbanceModel::None => ([0.0; 4], [0.0; 4]),
            DisturbanceModel::Paper => {
                let tanh = libm::tanh(50.0 * s.v);
                (
                    [
                        -(5.5 + 250.0 * (1.0 - tanh * tanh) + 4.0 * s.v.abs()),
                        0.5 * l * s.omega * sin,
                        -0.5 * l * cos,
                        -0.5 * s.omega * cos,
                    ],
                    [
                        -0.5 * l * cos,
                        0.5 * l * s.v * sin,
                        -0.5 * l * l,
                        -0.5 * (s.v * cos + 2.0 * l * s.omega),
                    ],
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::CraneParams;

    fn config(disturbance: DisturbanceModel, payload_mass: f64, cable_length: f64) -> PlantConfig {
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

    /// `c` with parameter `k` (M, m, L, g) moved by `h`.
    fn moved_parameter(c: &PlantConfig, k: usize, h: f64) -> PlantConfig {
        let mut c = *c;
        let p = &mut c.params;
        *[
            &mut p.cart_mass,
            &mut p.payload_mass,
            &mut p.cable_length,
            &mut p.gravity,
        ][k] += h;
        c
    }

    /// `f` at the point with variable `k` (v, θ, ω, F, d1_ext, d2_ext, M, m, L, g) moved
    /// by `h`.
    fn moved(c: &PlantConfig, s: State, u: [f64; 3], k: usize, h: f64) -> [f64; 4] {
        let (mut s, mut u, mut c) = (s, u, *c);
        match k {
            0 => s.v += h,
            1 => s.theta += h,
            2 => s.omega += h,
            3..6 => u[k - 3] += h,
            _ => c = moved_parameter(&c, k - 6, h),
        }
        let f = c.derivative(&s, u[0], u[1], u[2]);
        [f.x, f.v, f.theta, f.omega]
    }

    /// Central differences at steps `h` and `h/2`, and the estimate of their error: the
    /// two differ by about 3/4 of the first one's O(h²) error, so `|D(h/2) − D(h)|`
    /// bounds the error of `D(h/2)` (with rounding, `ε |f| / h`, added).
    fn central(c: &PlantConfig, s: State, u: [f64; 3], k: usize, h: f64) -> ([f64; 4], [f64; 4]) {
        let diff = |h: f64| -> [f64; 4] {
            let (a, b) = (moved(c, s, u, k, h), moved(c, s, u, k, -h));
            std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
        };
        let (coarse, fine) = (diff(h), diff(h / 2.0));
        let f = moved(c, s, u, k, 0.0);
        let error = std::array::from_fn(|i| {
            (fine[i] - coarse[i]).abs() + 4.0 * f64::EPSILON * (1.0 + f[i].abs()) / h
        });
        (fine, error)
    }

    fn column(j: &Jacobian, k: usize) -> [f64; 4] {
        std::array::from_fn(|i| {
            if k < 3 {
                j.states[i][k + 1]
            } else if k < 6 {
                j.inputs[i][k - 3]
            } else {
                j.parameters[i][k - 6]
            }
        })
    }

    #[test]
    fn the_jacobian_agrees_with_central_differences_within_their_own_error() {
        let points = [
            (
                State {
                    x: 0.3,
                    v: 0.4,
                    theta: 0.2,
                    omega: -0.7,
                },
                [12.0, 1.5, -0.4],
            ),
            (
                State {
                    x: 2.0,
                    v: -0.9,
                    theta: -1.1,
                    omega: 1.3,
                },
                [-40.0, 0.0, 0.2],
            ),
            // Near rest, where the friction's tanh(50 v) is steepest.
            (
                State {
                    x: 3.0,
                    v: 1e-3,
                    theta: 1e-3,
                    omega: 0.0,
                },
                [0.5, 0.0, 0.0],
            ),
            (
                State {
                    x: 3.0,
                    v: -2e-4,
                    theta: 0.0,
                    omega: 2e-3,
                },
                [0.0, 0.0, 0.0],
            ),
        ];
        for disturbance in [DisturbanceModel::None, DisturbanceModel::Paper] {
            for (m, l) in [(8.0, 1.2), (2.0, 0.8), (40.0, 3.0)] {
                let c = config(disturbance, m, l);
                for (s, u) in points {
                    let j = c.jacobian(&s, u[0], u[1], u[2]);
                    for k in 0..10 {
                        // A step far below the friction's scale 1/50 m/s near rest.
                        let (d, error) = central(&c, s, u, k, 1e-5);
                        let exact = column(&j, k);
                        for i in 0..4 {
                            assert!(
                                (exact[i] - d[i]).abs() <= 10.0 * error[i] + 1e-9 * d[i].abs(),
                                "{disturbance:?} m {m} L {l} {s:?} {u:?}: ∂f{i}/∂q{k} {} vs {} (±{})",
                                exact[i],
                                d[i],
                                error[i]
                            );
                        }
                    }
                    assert!(
                        j.states.iter().all(|row| row[0] == 0.0),
                        "nothing depends on x"
                    );
                    // The disturbances' part, against central differences of the model
                    // (v, θ, ω, then M, m, L, g).
                    for k in 0..7 {
                        let d = |h: f64| {
                            let at = |h: f64| {
                                let (mut s, mut c) = (s, c);
                                if k < 3 {
                                    *[&mut s.v, &mut s.theta, &mut s.omega][k] += h;
                                } else {
                                    c = moved_parameter(&c, k - 3, h);
                                }
                                c.disturbance.evaluate(&c.params, &s)
                            };
                            let (a, b) = (at(h), at(-h));
                            [(a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h)]
                        };
                        let (coarse, fine) = (d(1e-5), d(5e-6));
                        for i in 0..2 {
                            let error = (fine[i] - coarse[i]).abs() + 1e-9;
                            let exact = if k < 3 {
                                j.disturbances[i][k + 1]
                            } else {
                                j.disturbance_parameters[i][k - 3]
                            };
                            assert!(
                                (exact - fine[i]).abs() <= 10.0 * error,
                                "{disturbance:?} {s:?}: ∂d{}/∂q{k} {exact} vs {}",
                                i + 1,
                                fine[i]
                            );
                        }
                        assert_eq!(j.disturbances[0][0], 0.0);
                    }
                }
            }
        }
    }

    /// At the hanging rest without friction the linearised crane is the textbook one:
    /// `v̇ = (m g / M) θ + F / M`, `ω̇ = −g (M + m) / (M L) θ − F / (M L)`, so its poles
    /// are 0, 0 (the cart) and ±j √(g (M + m) / (M L)) (the pendulum).
    #[test]
    fn at_the_hanging_rest_the_linearisation_is_the_analytic_one() {
        for (m, l) in [(8.0, 1.2), (2.0, 0.8), (20.0, 1.8), (1.0, 3.0), (40.0, 0.5)] {
            let c = config(DisturbanceModel::None, m, l);
            let (big_m, g) = (c.params.cart_mass, c.params.gravity);
            let j = c.jacobian(&State::default(), 0.0, 0.0, 0.0);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
            assert!(close(j.states[1][2], m * g / big_m), "{:?}", j.states);
            assert!(
                close(j.states[3][2], -g * (big_m + m) / (big_m * l)),
                "{:?}",
                j.states
            );
            assert!(
                close(j.inputs[1][0], 1.0 / big_m) && close(j.inputs[3][0], -1.0 / (big_m * l))
            );
            assert_eq!(
                [
                    j.states[1][1],
                    j.states[1][3],
                    j.states[3][1],
                    j.states[3][3]
                ],
                [0.0; 4]
            );
            // det(λ − A) = λ² (λ² − a₄₃): the pendulum's poles ±j √(−a₄₃).
            let omega_n = (-j.states[3][2]).sqrt();
            assert!(close(omega_n, (g * (big_m + m) / (big_m * l)).sqrt()));
        }
    }
}
