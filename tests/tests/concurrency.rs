//! Instances share nothing: 16 closed loops stepped from 8 threads at once give
//! results bit-identical to the same runs one after the other, and free → instantiate
//! again works; one loaded library serves 8 threads that instantiate, step and free at
//! once.

use crane::runner::Coupling;
use master::closed_loop;
use studies::paper::{Case, H, Method};

const STEPS: usize = 2_000;

fn runs() -> Vec<(Case, Method, Coupling)> {
    let mut all = Vec::new();
    for case in Case::ALL {
        for method in [Method::ProposedReproduced, Method::Wu] {
            for coupling in Coupling::ALL {
                all.push((case, method, coupling));
            }
        }
    }
    all
}

fn fingerprint(case: Case, method: Method, coupling: Coupling) -> Vec<u64> {
    let run = closed_loop(case, method, coupling, H, STEPS).unwrap();
    run.samples
        .iter()
        .flat_map(|s| s.plant.iter().chain([&s.force]).map(|v| v.to_bits()))
        .collect()
}

#[test]
fn sixteen_instances_on_eight_threads_equal_serial_runs() {
    let all = runs();
    assert_eq!(all.len(), 16);
    let serial: Vec<Vec<u64>> = all.iter().map(|&(c, m, k)| fingerprint(c, m, k)).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let chunks: Vec<_> = all
            .chunks(2)
            .map(|pair| {
                scope.spawn(move || {
                    pair.iter()
                        .map(|&(c, m, k)| fingerprint(c, m, k))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        chunks.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial.len(), parallel.len());
    for (i, (a, b)) in serial.iter().zip(&parallel).enumerate() {
        assert!(
            a == b,
            "run {i} differs between serial and threaded execution"
        );
    }
}

/// One loaded library (not one copy per thread) used by 8 threads at once: each runs
/// instantiate → initialise → 50 steps → FMU state get/serialize/free → free, 100 times
/// (the live-instance registry is the one shared structure); all statuses are as in a
/// serial run and every thread's outputs equal the serial ones bit for bit.
#[test]
fn one_library_eight_threads_instantiate_step_and_free_concurrently() {
    use crane_fmu_tests::host::{Host, OK};
    use fmi::fmi2::binding::Fmi2Binding;
    use std::ffi::CString;
    fn cycles(lib: &Fmi2Binding, guid: &CString, thread: usize) -> Vec<u64> {
        let callbacks = fmi::fmi2::CallbackFunctions::default();
        let mut out = Vec::new();
        for k in 0..100 {
            let name = CString::new(format!("thread-{thread}-{k}")).unwrap();
            // SAFETY: the callbacks outlive the instance, which is live until freed.
            unsafe {
                let c = lib.fmi2Instantiate(
                    name.as_ptr(),
                    fmi::fmi2::binding::fmi2Type_fmi2CoSimulation,
                    guid.as_ptr(),
                    c"".as_ptr(),
                    &callbacks as *const _ as _,
                    0,
                    0,
                );
                assert!(!c.is_null());
                assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
                assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
                let force = 10.0 * (k % 7) as f64;
                assert_eq!(lib.fmi2SetReal(c, &10, 1, &force), OK);
                for j in 0..50 {
                    assert_eq!(lib.fmi2DoStep(c, j as f64 * 1e-3, 1e-3, 1), OK);
                }
                let mut state = std::ptr::null_mut();
                assert_eq!(lib.fmi2GetFMUstate(c, &mut state), OK);
                let mut size = 0;
                assert_eq!(lib.fmi2SerializedFMUstateSize(c, state, &mut size), OK);
                let mut bytes = vec![0; size];
                assert_eq!(
                    lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
                    OK
                );
                assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
                let mut x = 0.0;
                assert_eq!(lib.fmi2GetReal(c, &20, 1, &mut x), OK);
                out.push(x.to_bits());
                lib.fmi2FreeInstance(c);
            }
        }
        out
    }
    let host = Host::new("fmu_plant");
    let serial = cycles(&host.lib, &host.guid, 0);
    let threaded: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..8)
            .map(|t| {
                let (lib, guid) = (&host.lib, &host.guid);
                scope.spawn(move || cycles(lib, guid, t))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (t, run) in threaded.iter().enumerate() {
        assert!(*run == serial, "thread {t} differs from the serial run");
    }
}
