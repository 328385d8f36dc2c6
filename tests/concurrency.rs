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
