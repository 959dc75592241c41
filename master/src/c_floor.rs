//! The compute floor of the plant step: `master/c-host/crane_rk4.c`, the same RK4 of the
//! same crane equations as `crane::plant` (no disturbance model) in plain C, compiled
//! with -O2 by `build.rs`. Benchmarked against the plant FMU in `benches/c_floor.rs`;
//! the test below checks that both compute the same states (to 1e-12: GCC turns the
//! C's `sin` and `cos` into one call of the C library's `sincos`, the plant calls the
//! `libm` crate's `sincos`, and the two may differ in the last bit).

use crane::plant::{CraneParams, State};

/// `crane_params` of the C file.
#[repr(C)]
struct CParams {
    cart_mass: f64,
    payload_mass: f64,
    cable_length: f64,
    gravity: f64,
}

/// `crane_state` of the C file.
#[repr(C)]
struct CState {
    x: f64,
    v: f64,
    theta: f64,
    omega: f64,
}

// The signature of `crane_rk4_step` in `master/c-host/crane_rk4.c`, linked by `build.rs`.
unsafe extern "C" {
    fn crane_rk4_step(
        p: *const CParams,
        s: *mut CState,
        force: f64,
        d1: f64,
        d2: f64,
        h: f64,
        h_max: f64,
    );
}

/// The C crane: parameters, state and external disturbances.
#[derive(Clone, Copy, Debug)]
pub struct CPlant {
    params: CraneParams,
    state: State,
    d1_ext: f64,
    d2_ext: f64,
    h_max: f64,
}

impl CPlant {
    /// A crane with `params` at `state`, RK4 sub-step at most `h_max` [s], no external
    /// disturbance.
    pub fn new(params: CraneParams, state: State, h_max: f64) -> Self {
        assert!(h_max > 0.0 && h_max.is_finite(), "h_max = {h_max}");
        Self {
            params,
            state,
            d1_ext: 0.0,
            d2_ext: 0.0,
            h_max,
        }
    }

    /// The current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// One step of length `h` [s] with `force` [N] held: `ceil(h / h_max)` RK4 sub-steps.
    pub fn step(&mut self, force: f64, h: f64) {
        assert!(h > 0.0 && h / self.h_max <= 1e6, "h = {h}");
        let p = &self.params;
        let params = CParams {
            cart_mass: p.cart_mass,
            payload_mass: p.payload_mass,
            cable_length: p.cable_length,
            gravity: p.gravity,
        };
        let mut s = CState {
            x: self.state.x,
            v: self.state.v,
            theta: self.state.theta,
            omega: self.state.omega,
        };
        // SAFETY: `CParams` and `CState` are `#[repr(C)]` copies of the C structs; both
        // pointers are valid for the call and the C function keeps neither; the
        // sub-step count is bounded by the assertion above.
        unsafe {
            crane_rk4_step(
                &params,
                &mut s,
                force,
                self.d1_ext,
                self.d2_ext,
                h,
                self.h_max,
            );
        }
        self.state = State {
            x: s.x,
            v: s.v,
            theta: s.theta,
            omega: s.omega,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crane::plant::{Plant, PlantConfig};

    #[test]
    fn c_step_and_rust_plant_agree_over_1000_steps() {
        let config = PlantConfig {
            initial: State {
                x: 0.1,
                v: -0.2,
                theta: 0.3,
                omega: 0.4,
            },
            ..studies::paper::Case::Nominal.plant()
        };
        let mut plant = Plant::new(config).unwrap();
        let mut c = CPlant::new(config.params, config.initial, config.h_max);
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            let force = 20.0 * (k as f64 * 0.01).sin();
            plant.step(force, 1e-3).unwrap();
            c.step(force, 1e-3);
            let (a, b) = (plant.state(), c.state());
            for (p, q) in [
                (a.x, b.x),
                (a.v, b.v),
                (a.theta, b.theta),
                (a.omega, b.omega),
            ] {
                worst = worst.max((p - q).abs());
            }
        }
        assert!(worst <= 1e-12, "largest state difference {worst:e}");
        // The crane has moved: the comparison is not of two resting states.
        assert!(c.state().theta.abs() > 1e-3 && c.state().x != 0.1);
    }
}
