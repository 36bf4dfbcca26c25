//! The posture search as a whole: the progress hook, the confidence report and the global quality on seeded
//! random tasks.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use vsa_kinematics::Chain;
use vsa_nullspace::bench_support::random_task;
use vsa_nullspace::{OptimizeOptions, ProgressHook, optimize};

fn robot(name: &str, tip: &str) -> Chain {
    let path = format!(
        "{}/../../fixtures/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Chain::from_urdf_file(path, None, tip).unwrap()
}

/// The hook hears every local search, ends with `done == total`, and does not change the result.
#[test]
fn progress_hook_is_called_and_changes_nothing() {
    let chain = robot("lwr4_on_base", "lwr_flange");
    let task = random_task(&chain, 2).unwrap();
    let plain = OptimizeOptions {
        representatives: 12,
        ..OptimizeOptions::default()
    };
    let calls = Arc::new(AtomicUsize::new(0));
    let seen = Arc::new(Mutex::new(Vec::new()));
    let (c, s) = (calls.clone(), seen.clone());
    let hooked = OptimizeOptions {
        progress: ProgressHook::new(move |done, total| {
            c.fetch_add(1, Ordering::Relaxed);
            s.lock().unwrap().push((done, total));
        }),
        ..plain.clone()
    };
    assert_ne!(plain, hooked);
    assert_eq!(hooked.clone(), hooked);
    let a = optimize(&chain, &task, &plain).unwrap();
    let b = optimize(&chain, &task, &hooked).unwrap();
    assert_eq!(a.best, b.best);
    assert_eq!(a.searches, b.searches);
    assert_eq!(a.confidence, b.confidence);
    let seen = seen.lock().unwrap();
    // One call per local search (screening and finalists) and the closing call.
    let searches = a.representatives.len() + a.confidence.converged_searches;
    assert_eq!(calls.load(Ordering::Relaxed), searches + 1);
    assert!(seen.iter().all(|&(d, t)| d >= 1 && d <= t));
    assert_eq!(seen.last(), Some(&(searches, searches)));
    let mut done: Vec<usize> = seen.iter().map(|x| x.0).collect();
    done.sort_unstable();
    assert_eq!(done[..searches], (1..=searches).collect::<Vec<_>>()[..]);
}
