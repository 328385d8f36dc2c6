//! Eight threads running the whole pipeline at once on one shared mesh give bit-identical results
//! to a single-threaded run (issue 7): no hidden shared state, no order-dependent reductions.

use appg::pipeline::{self, PipelineOptions, PipelineResult};
use appg::prototype::{self, PrototypeOptions};

/// Everything a run computes except its timings, serialised with exact float round-trips.
fn fingerprint(r: &PipelineResult) -> String {
    serde_json::to_string(&(
        &r.field.values,
        &r.layers,
        &r.graph,
        &r.order,
        &r.lattice,
        &r.path.visits,
        &r.path.report,
    ))
    .expect("serialise the run")
}

#[test]
fn eight_threads_match_a_single_run() {
    let mesh = prototype::two_branch(&PrototypeOptions::default()).expect("two-branch prototype");
    let options = PipelineOptions::default();
    let reference = fingerprint(&pipeline::run(&mesh, &options).expect("single run"));
    let runs: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| s.spawn(|| fingerprint(&pipeline::run(&mesh, &options).expect("threaded run"))))
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread")).collect()
    });
    for (i, run) in runs.iter().enumerate() {
        assert!(run == &reference, "thread {i} differs from the single-threaded run");
    }
    assert!(reference.len() > 100_000, "the fingerprint covers the whole run");
}

/// A cancel from another thread while a large run is in its heat method returns `Cancelled`
/// within that stage or the next, not after the whole run.
#[test]
fn a_cancel_from_another_thread_stops_a_large_run_promptly() {
    use appg::pipeline::{CancelToken, Progress};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::Instant;

    let fine = PrototypeOptions {
        resolution: prototype::Resolution::SegmentsAroundRoot(96),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::two_branch(&fine).expect("fine two-branch prototype");
    let token = CancelToken::default();
    let started = AtomicBool::new(false);
    let mut seen: Vec<Progress> = Vec::new();
    let (result, cancelled_at) = std::thread::scope(|s| {
        let canceller = s.spawn(|| {
            while !started.load(Ordering::Acquire) {
                std::thread::yield_now();
            }
            token.cancel();
            Instant::now()
        });
        let result = pipeline::run_monitored(
            &mesh,
            &PipelineOptions::default(),
            &mut |p| {
                if p.stage == 1 {
                    started.store(true, Ordering::Release);
                }
                seen.push(p);
            },
            Some(&token),
        );
        (result, canceller.join().expect("canceller thread"))
    });
    let latency = cancelled_at.elapsed();
    assert_eq!(result.unwrap_err(), appg::Error::Cancelled);
    let last = seen.last().expect("progress was reported");
    assert!(last.stage <= 2, "the run went on to {last:?} after the cancel");
    println!(
        "cancelled a {}-vertex run in {}, {:.1} ms after the cancel",
        mesh.n_vertices(),
        last.name,
        latency.as_secs_f64() * 1e3
    );
}
