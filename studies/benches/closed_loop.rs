//! One 20 s closed loop at 1 ms (20,000 steps, 10 RK4 sub-steps each), TDE-SMC on the
//! nominal crane, Gauss–Seidel coupling; and one plant step alone.
//!
//! `cargo bench -p studies --bench closed_loop` prints the medians; the cost per RK4
//! sub-step is the closed-loop median / 200,000. `floor_800k_sincos` measures, in the
//! same run, the 4 × 200,000 `sin_cos` evaluations that any RK4 of this crane needs:
//! the compute floor the closed loop is compared against.

use crane::plant::Plant;
use crane::runner::{Coupling, run};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use studies::paper::{Case, H, Method, STEPS};

fn closed_loop(c: &mut Criterion) {
    let mut group = c.benchmark_group("closed_loop_20s");
    group.sample_size(20);
    for coupling in Coupling::ALL {
        group.bench_function(coupling.name(), |b| {
            b.iter(|| {
                let mut plant = Plant::new(Case::Nominal.plant()).unwrap();
                let mut controller = Method::ProposedReproduced.controller();
                black_box(run(&mut plant, &mut controller, coupling, H, STEPS).unwrap())
            })
        });
    }
    group.finish();

    // The floor of docs/performance.md: the C library's `sin_cos`, as measured there.
    #[expect(
        clippy::disallowed_methods,
        reason = "the floor is defined on the C library's sin_cos"
    )]
    c.bench_function("floor_800k_sincos", |b| {
        b.iter(|| {
            let mut theta = black_box(0.1_f64);
            for _ in 0..800_000 {
                let (sin, cos) = theta.sin_cos();
                theta += 1e-7 * (sin + cos);
            }
            theta
        })
    });

    c.bench_function("plant_step_1ms_10_substeps", |b| {
        let mut plant = Plant::new(Case::Disturbed.plant()).unwrap();
        b.iter(|| plant.step(black_box(10.0), black_box(H)).unwrap())
    });
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
