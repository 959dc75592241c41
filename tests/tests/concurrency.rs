//! Instances share nothing: 16 closed loops stepped from 8 threads at once give
//! results bit-identical to the same runs one after the other, and free → instantiate
//! again works.

use crane::paper::{Case, H, Method};
use crane::runner::Coupling;
use crane_fmu_tests::closed_loop;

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
