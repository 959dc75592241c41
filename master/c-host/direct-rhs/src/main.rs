//! `PlantConfig::derivative` called 2,000 times through one function that is never
//! inlined (`direct_rhs`), on states like the closed loop's, with or without the
//! paper's disturbance (`disturbed`); scripts/count-direct-rhs.sh counts that function.
use crane::plant::{DisturbanceModel, PlantConfig, State};
use std::hint::black_box;

#[inline(never)]
fn direct_rhs(c: &PlantConfig, s: &State, f: f64) -> State {
    c.derivative(s, f, 0.0, 0.0)
}

fn main() {
    let disturbed = std::env::args().nth(1).as_deref() == Some("disturbed");
    let c = PlantConfig {
        disturbance: if disturbed { DisturbanceModel::Paper } else { DisturbanceModel::None },
        ..PlantConfig::default()
    };
    let mut acc = 0.0;
    for k in 0..2000 {
        let t = f64::from(k) * 1e-3;
        let s = State {
            x: t,
            v: 0.5 * t,
            theta: 0.05 * (3.0 * t).sin(),
            omega: 0.1 * (3.0 * t).cos(),
        };
        let d = direct_rhs(black_box(&c), black_box(&s), black_box(20.0));
        acc += d.v + d.omega;
    }
    println!("{acc}");
}
