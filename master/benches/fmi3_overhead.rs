//! FMI 3.0 against FMI 2.0 and Model Exchange against a direct call, side by side in
//! one run, through the packaged FMUs (the `fmi` importer):
//!
//! - groups `doStep_plant_fmi3`, `doStep_controller_fmi3`: one 1 ms step of the plant (10 RK4 sub-steps) and of the
//!   controller (TDE-SMC, ϵ = 4) through `fmi2DoStep` and through `fmi3DoStep` (target:
//!   FMI 3.0 within 5 % of FMI 2.0);
//! - group `derivatives`: the plant's right-hand side through
//!   `fmi3GetContinuousStateDerivatives` and `fmi2GetDerivatives` (after setting the
//!   states, as an integrator does before each evaluation) against
//!   `crane::plant::PlantConfig::derivative` called directly (`direct`; target: ≤ 1.2 ×).
//!
//! `scripts/package.sh && cargo bench -p master --bench fmi3_overhead`

use crane::plant::{PlantConfig, State};
use criterion::{Criterion, criterion_group, criterion_main};
use fmi::fmi2::instance::{CoSimulation as _, Common as _, ModelExchange as _};
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _, ModelExchange as _};
use master::fmi3::{import3, set_case, vr3};
use master::{import, vr};
use std::hint::black_box;
use studies::paper::Case;

const H: f64 = 1e-3;
const X: [f64; 4] = [0.5, 0.3, 0.02, -0.05];

fn do_step(c: &mut Criterion) {
    for id in ["fmu_plant", "fmu_controller"] {
        let what = id.trim_start_matches("fmu_");
        let mut group = c.benchmark_group(format!("doStep_{what}_fmi3"));
        let fmu2 = import(id);
        let mut two = fmu2.instantiate_cs("bench-2", false, false).unwrap();
        two.setup_experiment(None, 0.0, None).unwrap();
        two.enter_initialization_mode().unwrap();
        two.exit_initialization_mode().unwrap();
        let input = [vr(&fmu2, if what == "plant" { "F" } else { "x" })];
        two.set_real(&input, &[2.0]).unwrap();
        let mut k = 0u64;
        group.bench_function("FMI 2.0", |b| {
            b.iter(|| {
                two.do_step(k as f64 * H, H, true).unwrap();
                k += 1;
            })
        });
        let fmu3 = import3(id);
        let mut three = fmu3
            .instantiate_cs("bench-3", false, false, false, false, &[])
            .unwrap();
        three.enter_initialization_mode(None, 0.0, None).unwrap();
        three.exit_initialization_mode().unwrap();
        let input = [vr3(&fmu3, if what == "plant" { "F" } else { "x" })];
        three.set_float64(&input, &[2.0]).unwrap();
        let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
        let mut k = 0u64;
        group.bench_function("FMI 3.0", |b| {
            b.iter(|| {
                three
                    .do_step(k as f64 * H, H, true, &mut e, &mut t, &mut r, &mut last)
                    .unwrap();
                k += 1;
            })
        });
        group.finish();
    }
}

fn derivatives(c: &mut Criterion) {
    let mut group = c.benchmark_group("derivatives");
    let fmu3 = import3("fmu_plant");
    let mut me = fmu3.instantiate_me("bench-me", false, false).unwrap();
    set_case(&fmu3, &mut me, Case::Disturbed).unwrap();
    me.enter_initialization_mode(None, 0.0, None).unwrap();
    me.exit_initialization_mode().unwrap();
    me.enter_continuous_time_mode().unwrap();
    me.set_float64(&[vr3(&fmu3, "F")], &[12.0]).unwrap();
    let mut dx = [0.0; 4];
    group.bench_function("FMI 3.0 set states + get derivatives", |b| {
        b.iter(|| {
            me.set_continuous_states(black_box(&X)).unwrap();
            me.get_continuous_state_derivatives(&mut dx).unwrap();
            black_box(dx);
        })
    });
    group.bench_function("FMI 3.0 get derivatives", |b| {
        b.iter(|| {
            me.get_continuous_state_derivatives(&mut dx).unwrap();
            black_box(dx);
        })
    });
    let fmu2 = import("fmu_plant");
    let mut me2 = fmu2.instantiate_me("bench-me2", false, false).unwrap();
    me2.set_real(&[vr(&fmu2, "m"), vr(&fmu2, "L")], &[8.0, 1.2])
        .unwrap();
    me2.set_integer(&[vr(&fmu2, "disturbance")], &[2]).unwrap();
    me2.setup_experiment(None, 0.0, None).unwrap();
    me2.enter_initialization_mode().unwrap();
    me2.exit_initialization_mode().unwrap();
    me2.enter_continuous_time_mode().unwrap();
    me2.set_real(&[vr(&fmu2, "F")], &[12.0]).unwrap();
    group.bench_function("FMI 2.0 set states + get derivatives", |b| {
        b.iter(|| {
            me2.set_continuous_states(black_box(&X)).unwrap();
            me2.get_derivatives(&mut dx).unwrap();
            black_box(dx);
        })
    });
    let config: PlantConfig = Case::Disturbed.plant();
    group.bench_function("direct", |b| {
        b.iter(|| {
            let [x, v, theta, omega] = *black_box(&X);
            let d = config.derivative(&State { x, v, theta, omega }, 12.0, 0.0, 0.0);
            black_box([d.x, d.v, d.theta, d.omega]);
        })
    });
    group.finish();
}

criterion_group!(benches, do_step, derivatives);
criterion_main!(benches);
