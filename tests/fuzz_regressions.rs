//! Replays the fuzz seeds and every input the fuzzers ever found (fuzz/regressions/<target>/)
//! through the same checks as the fuzz targets, so a fixed crash stays fixed under `cargo test`.

#[path = "../fuzz/src/lib.rs"]
mod fuzz_checks;

use std::path::Path;

#[test]
fn fuzz_inputs_replay_without_panic() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut failures = Vec::new();
    for (target, run) in fuzz_checks::TARGETS {
        let mut replayed = 0;
        for dir in ["seeds", "regressions"] {
            let Ok(entries) = std::fs::read_dir(fuzz.join(dir).join(target)) else {
                continue;
            };
            for entry in entries {
                let path = entry.unwrap().path();
                let data = std::fs::read(&path).unwrap();
                if std::panic::catch_unwind(|| run(&data)).is_err() {
                    failures.push(path.display().to_string());
                }
                replayed += 1;
            }
        }
        assert!(replayed > 0, "no seed or regression input for {target}");
    }
    assert!(failures.is_empty(), "inputs that panic: {failures:#?}");
}

#[test]
fn seeds_are_valid_meshes() {
    // The seeds start the fuzzers from inputs that get through the parsers; check they do.
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds");
    for name in [
        "prism.obj",
        "prism-ascii.ply",
        "prism-binary_little_endian.ply",
        "prism-binary_big_endian.ply",
    ] {
        let dir = if name.ends_with("obj") {
            "parse_obj"
        } else {
            "parse_ply"
        };
        let mesh = appg::Mesh::load(seeds.join(dir).join(name)).unwrap();
        assert_eq!(
            (mesh.n_vertices(), mesh.n_faces(), mesh.boundary_loops().len()),
            (6, 3, 2),
            "{name}"
        );
    }
    for name in ["prism-ascii.stl", "prism-binary.stl"] {
        let mesh = appg::Mesh::load(seeds.join("parse_stl").join(name)).unwrap();
        assert_eq!(
            (mesh.n_vertices(), mesh.n_triangles(), mesh.boundary_loops().len()),
            (6, 6, 2),
            "{name}"
        );
    }
    let (xyz, indices, sizes) =
        fuzz_checks::flat_arrays(&std::fs::read(seeds.join("mesh_from_flat/prism.bin")).unwrap());
    let mesh = appg::Mesh::from_flat(&xyz, &indices, &sizes).unwrap();
    assert_eq!(mesh.boundary_loops().len(), 2);
}
