//! The plant's 1 ms step (10 RK4 sub-steps, nominal crane, no disturbance) three ways
//! in one criterion group: the plain C RK4 of `master/c-host/crane_rk4.c` compiled with
//! -O2 (the compute floor), `fmi2DoStep` of the packaged plant FMU through its C ABI
//! (loaded with the `fmi` importer), and `crane::plant::Plant::step` called directly.
//!
//! `scripts/package.sh && cargo bench -p master --bench c_floor`

use crane::plant::Plant;
use criterion::{Criterion, criterion_group, criterion_main};
use fmi::fmi2::instance::{CoSimulation, Common};
use master::c_floor::CPlant;
use master::{import, vr};
use std::hint::black_box;
use studies::paper::Case;

const H: f64 = 1e-3;
const FORCE: f64 = 5.0;

fn plant_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("plant_step_1ms");
    let config = Case::Nominal.plant();

    let mut floor = CPlant::new(config.params, config.initial, config.h_max);
    group.bench_function("C rk4 step (10 substeps)", |b| {
        b.iter(|| floor.step(black_box(FORCE), black_box(H)))
    });

    let fmu = import("fmu_plant");
    let mut plant = fmu.instantiate_cs("bench-plant", false, false).unwrap();
    plant.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    Common::exit_initialization_mode(&mut plant).unwrap();
    plant.set_real(&[vr(&fmu, "F")], &[FORCE]).unwrap();
    let mut k = 0u64;
    group.bench_function("plant via FMI", |b| {
        b.iter(|| {
            plant.do_step(k as f64 * H, H, true).unwrap();
            k += 1;
        })
    });

    let mut direct = Plant::new(config).unwrap();
    group.bench_function("plant direct", |b| {
        b.iter(|| direct.step(black_box(FORCE), black_box(H)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, plant_step);
criterion_main!(benches);
