//! The cost of one `fmi2DoStep` through the C ABI of the packaged FMUs (loaded with the
//! `fmi` importer) against the same step called directly in Rust, side by side in one
//! run: the controller (TDE-SMC, ϵ = 4; and with the deployable set of
//! `modelDescription/deployable.ssv`: Kalman filter, sat switching, filtered estimate) and the plant (1 ms, 10 RK4 sub-steps). Group
//! `exchange`: the four `fmi2GetReal`/`fmi2SetReal` calls of one Gauss–Seidel step of
//! the native master (plant outputs, controller inputs, controller `F`, plant `F`).
//!
//! `scripts/package.sh && cargo bench -p master --bench fmi_overhead`

use crane::control::{Controller, Measurement};
use crane::plant::Plant;
use criterion::{Criterion, criterion_group, criterion_main};
use fmi::fmi2::instance::{CoSimulation, Common};
use master::{import, vr};
use model_description::ssv::Value;
use std::hint::black_box;
use studies::paper::{Case, Method};

const H: f64 = 1e-3;

fn overhead(c: &mut Criterion) {
    let mut group = c.benchmark_group("doStep");
    let y = Measurement {
        x: 0.5,
        v: 0.3,
        theta: 0.02,
        omega: -0.05,
        f_applied: 12.0,
    };

    let controller_fmu = import("fmu_controller");
    let mut controller = controller_fmu
        .instantiate_cs("bench-controller", false, false)
        .unwrap();
    controller
        .set_real(&[vr(&controller_fmu, "epsilon")], &[4.0])
        .unwrap();
    controller.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut controller).unwrap();
    Common::exit_initialization_mode(&mut controller).unwrap();
    let inputs = ["x", "v", "theta", "omega", "F_applied"].map(|n| vr(&controller_fmu, n));
    controller
        .set_real(&inputs, &[y.x, y.v, y.theta, y.omega, y.f_applied])
        .unwrap();
    let mut k = 0u64;
    group.bench_function("controller via FMI", |b| {
        b.iter(|| {
            controller.do_step(k as f64 * H, H, true).unwrap();
            k += 1;
        })
    });
    // The deployable set (modelDescription/deployable.ssv), set by name as a master would.
    let mut deployable = controller_fmu
        .instantiate_cs("bench-deployable", false, false)
        .unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/deployable.ssv"
    );
    let set = std::fs::read_to_string(path).unwrap();
    for (name, value) in model_description::ssv::parameters(&set).unwrap() {
        let vr = [vr(&controller_fmu, &name)];
        match value {
            Value::Real(x) => deployable.set_real(&vr, &[x]),
            Value::Integer(i) => deployable.set_integer(&vr, &[i]),
            Value::Boolean(b) => deployable.set_boolean(&vr, &[i32::from(b)]),
        }
        .unwrap();
    }
    deployable.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut deployable).unwrap();
    Common::exit_initialization_mode(&mut deployable).unwrap();
    deployable
        .set_real(&inputs, &[y.x, y.v, y.theta, y.omega, y.f_applied])
        .unwrap();
    let mut k = 0u64;
    group.bench_function("controller deployable via FMI", |b| {
        b.iter(|| {
            deployable.do_step(k as f64 * H, H, true).unwrap();
            k += 1;
        })
    });
    let mut direct = Method::ProposedReproduced.controller();
    let mut j = 0u64;
    group.bench_function("controller direct", |b| {
        b.iter(|| {
            black_box(direct.sample(j as f64 * H, black_box(&y)).unwrap());
            j += 1;
        })
    });

    let plant_fmu = import("fmu_plant");
    let mut plant = plant_fmu
        .instantiate_cs("bench-plant", false, false)
        .unwrap();
    plant.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    Common::exit_initialization_mode(&mut plant).unwrap();
    plant.set_real(&[vr(&plant_fmu, "F")], &[5.0]).unwrap();
    let mut k = 0u64;
    group.bench_function("plant via FMI", |b| {
        b.iter(|| {
            plant.do_step(k as f64 * H, H, true).unwrap();
            k += 1;
        })
    });
    let mut direct = Plant::new(Case::Nominal.plant()).unwrap();
    group.bench_function("plant direct", |b| {
        b.iter(|| direct.step(black_box(5.0), H).unwrap())
    });
    group.finish();

    let mut group = c.benchmark_group("exchange");
    let y_out = ["x", "v", "theta", "omega", "F_applied"].map(|n| vr(&plant_fmu, n));
    let mut y5 = [0.0; 5];
    group.bench_function("plant get 5 outputs", |b| {
        b.iter(|| plant.get_real(&y_out, black_box(&mut y5)).unwrap())
    });
    group.bench_function("controller set 5 inputs", |b| {
        b.iter(|| controller.set_real(&inputs, black_box(&y5)).unwrap())
    });
    let (force_out, mut force) = ([vr(&controller_fmu, "F")], [0.0]);
    group.bench_function("controller get F", |b| {
        b.iter(|| {
            controller
                .get_real(&force_out, black_box(&mut force))
                .unwrap()
        })
    });
    let force_in = [vr(&plant_fmu, "F")];
    group.bench_function("plant set F", |b| {
        b.iter(|| plant.set_real(&force_in, black_box(&[5.0])).unwrap())
    });
    group.finish();
}

criterion_group!(benches, overhead);
criterion_main!(benches);
