//! Checks shared by the fuzz targets and by the main crate's regression replay
//! (`tests/fuzz_regressions.rs` includes this file).

use appg::dfs::OrderKind;
use appg::heat_method::{FieldKind, FieldOptions, HeatBoundary, HeatOptions, LayerSpacing};
use appg::lattice::{LatticeOptions, OffsetMode, WeaveDensity, WeavePattern};
use appg::mesh::io::{self, PolygonSoup};
use appg::mesh::{EndsOptions, SourceSelection, SourceSinks};
use appg::options::Vocabulary;
use appg::path::PathOptions;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions, Resolution};
use appg::{Mesh, Result};
use std::sync::OnceLock;

/// A fuzz target's body.
pub type Target = fn(&[u8]);

/// Every fuzz target by name, as the regression replay runs them.
pub const TARGETS: [(&str, Target); 5] = [
    ("parse_obj", parse_obj),
    ("parse_ply", parse_ply),
    ("parse_stl", parse_stl),
    ("mesh_from_flat", mesh_from_flat),
    ("pipeline", pipeline),
];

pub fn parse_obj(data: &[u8]) {
    check_soup(io::parse_obj(data, "fuzz.obj"));
}

pub fn parse_ply(data: &[u8]) {
    check_soup(io::parse_ply(data, "fuzz.ply"));
}

pub fn parse_stl(data: &[u8]) {
    check_soup(io::parse_stl(data, "fuzz.stl"));
}

/// Builds a mesh from flat arrays decoded from the bytes (see [`flat_arrays`]).
pub fn mesh_from_flat(data: &[u8]) {
    let (xyz, indices, sizes) = flat_arrays(data);
    check_mesh(Mesh::from_flat(&xyz, &indices, &sizes), &indices, &sizes);
}

/// A parser's result: soup it returns must be index-valid, and building a mesh from it must
/// not panic; a mesh that builds must give back its faces.
pub fn check_soup(result: Result<PolygonSoup>) {
    let Ok((positions, indices, sizes)) = result else {
        return;
    };
    let n = positions.len();
    assert!(
        indices.iter().all(|&v| (v as usize) < n),
        "a parser returned an index out of range"
    );
    assert_eq!(sizes.iter().map(|&s| s as usize).sum::<usize>(), indices.len());
    check_mesh(Mesh::from_faces(positions, &indices, &sizes), &indices, &sizes);
}

/// Flat arrays decoded from bytes so that small meshes with shared vertices are likely:
/// byte 0 sets the vertex count, then 3 bytes per vertex (on a coarse grid, with NaN and
/// infinity among the values), then faces as a size byte followed by that many index bytes
/// (indices may point past the vertices).
pub fn flat_arrays(data: &[u8]) -> (Vec<f64>, Vec<u32>, Vec<u32>) {
    let Some((&head, rest)) = data.split_first() else {
        return Default::default();
    };
    let nv = (head % 32) as usize;
    let (coords, faces) = rest.split_at((3 * nv).min(rest.len()));
    let xyz = coords
        .iter()
        .map(|&b| match b {
            255 => f64::NAN,
            254 => f64::INFINITY,
            253 => 1e300,
            b => (b as f64 - 128.0) / 8.0,
        })
        .collect();
    let (mut indices, mut sizes) = (Vec::new(), Vec::new());
    let mut it = faces.iter();
    while let Some(&s) = it.next() {
        let size = (s % 7) as usize;
        sizes.push(size as u32);
        indices.extend(it.by_ref().take(size).map(|&b| (b as usize % (nv + 2)) as u32));
    }
    (xyz, indices, sizes)
}

/// The faces as a mesh keeps them: Rhino's quads `A, B, C, C` are the triangles `A, B, C`.
fn kept_faces(indices: &[u32], sizes: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let (mut kept, mut kept_sizes) = (Vec::new(), Vec::new());
    let mut start = 0;
    for &size in sizes {
        let face = &indices[start..start + size as usize];
        start += size as usize;
        let face = match face {
            [a, b, c, d] if c == d => &[*a, *b, *c][..],
            _ => face,
        };
        kept.extend_from_slice(face);
        kept_sizes.push(face.len() as u32);
    }
    (kept, kept_sizes)
}

/// On success, exercises what later stages read.
fn check_mesh(mesh: Result<Mesh>, indices: &[u32], sizes: &[u32]) {
    let Ok(mesh) = mesh else { return };
    assert_eq!(mesh.polygons(), kept_faces(indices, sizes), "faces do not come back");
    assert!(!mesh.boundary_loops().is_empty());
    for l in mesh.boundary_loops() {
        assert!(
            l.vertices.len() >= 3
                && l.normal.iter().chain(l.centroid.iter()).all(|c| c.is_finite())
                && l.perimeter.is_finite(),
            "bad loop {l:?}"
        );
    }
    // No degenerate face and no coordinate near f64's limit passes validation.
    let area = mesh.area();
    assert!(area > 0.0 && area.is_finite(), "area {area}");
    assert!(mesh.mean_edge_length() > 0.0);
    let _ = SourceSinks::select(&mesh, &EndsOptions::default());
}

/// The whole pipeline on a fuzzed mesh with fuzzed parameters: byte 0 picks the mesh (a coarse
/// two-branch prototype, or a jittered, bent tube shaped by the next bytes, or raw flat arrays),
/// the next bytes pick each parameter from values that include the absurd. Ok or Err, never a
/// panic; a path that comes back is finite.
pub fn pipeline(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let (params, shape) = rest.split_at(rest.len().min(12));
    let byte = |k: usize| params.get(k).copied().unwrap_or(0);
    let mesh = match mode % 3 {
        0 => Ok(two_branch().clone()),
        1 => jittered_tube(shape),
        _ => {
            let (xyz, indices, sizes) = flat_arrays(shape);
            Mesh::from_flat(&xyz, &indices, &sizes)
        }
    };
    let Ok(mesh) = mesh else { return };
    let pick = |k: usize, values: &[f64]| values[byte(k) as usize % values.len()];
    let lengths = [
        20.0,
        35.0,
        50.0,
        8.0,
        120.0,
        0.0,
        -5.0,
        f64::NAN,
        f64::INFINITY,
        1e-3,
        1e9,
    ];
    let count = [None, None, Some(0), Some(1), Some(2), Some(7), Some(1_000_000)][byte(8) as usize % 7];
    let options = PipelineOptions {
        field: FieldOptions {
            kind: [FieldKind::Geodesic, FieldKind::Equalised][byte(9) as usize % 2],
            spacing: match count {
                Some(n) => LayerSpacing::Count(n),
                None => LayerSpacing::Interval(pick(0, &lengths)),
            },
        },
        lattice: LatticeOptions {
            node_interval: pick(1, &lengths),
            offset: pick(2, &[30.0, 10.0, 0.5, 200.0, 0.0, -1.0, f64::NAN, 1e12]),
            strut_min: pick(6, &[10.0, 0.0, 1.0, 100.0, -1.0, f64::NAN]),
            strut_max: pick(7, &[80.0, 5.0, 1000.0, 0.0, f64::NAN, f64::INFINITY]),
            // The high bits of the offset and strut bytes: the lattice's vocabulary.
            offset_mode: OffsetMode::ALL[byte(2) as usize / 8 % 3],
            weave_pattern: WeavePattern::ALL[byte(6) as usize / 8 % 2],
            density: WeaveDensity::ALL[byte(7) as usize / 8 % 3],
            ..LatticeOptions::default()
        },
        path: PathOptions {
            max_tilt_deg: pick(3, &[30.0, 0.0, 60.0, 90.0, 180.0, -10.0, f64::NAN]),
            speed: pick(4, &[0.03, 1.0, 0.0, -1.0, f64::NAN, 1e9]),
            dwell: pick(5, &[0.0, 0.5, -1.0, f64::NAN, 1e12]),
            ..PathOptions::default()
        },
        order: OrderKind::ALL[byte(10) as usize % 2],
        ends: EndsOptions {
            source: match byte(11) % 4 {
                0 | 1 => SourceSelection::Auto,
                2 => SourceSelection::Loop(byte(11) as usize / 4 % 5),
                _ => SourceSelection::Vertices(vec![byte(11) as u32, 0, 1]),
            },
            sinks: None,
        },
        // The high bits of the field and order bytes (0: the defaults, so older inputs keep their
        // meaning).
        heat: HeatOptions {
            time_step_factor: [2.0, 1.0, 0.0, -1.0, f64::NAN, 1e-9, 1e9][byte(10) as usize / 2 % 7],
            boundary: HeatBoundary::ALL[byte(9) as usize / 4 % 3],
            intrinsic_delaunay: byte(9) & 2 != 0,
        },
        slice: Default::default(),
        // The checks after the path are fuzzed through their own options, not here.
        ..PipelineOptions::default()
    };
    let Ok(result) = pipeline::run(&mesh, &options) else {
        return;
    };
    for v in &result.path.visits {
        assert!(
            v.position.iter().chain(v.tool_axis.iter()).all(|c| c.is_finite()),
            "non-finite visit {v:?}"
        );
    }
    assert!(
        result.figures.l_path_mm.is_finite(),
        "L_path {}",
        result.figures.l_path_mm
    );
}

/// A coarse two-branch prototype, made once.
fn two_branch() -> &'static Mesh {
    static MESH: OnceLock<Mesh> = OnceLock::new();
    MESH.get_or_init(|| {
        let options = PrototypeOptions {
            height: 300.0,
            resolution: Resolution::EdgeLength(15.0),
            ..PrototypeOptions::default()
        };
        prototype::two_branch(&options).expect("the coarse two-branch prototype builds")
    })
}

/// An open tube of `3..=16` segments and `2..=13` rings, its radius, height, taper and bend from
/// the first bytes, each vertex jittered by a later byte.
fn jittered_tube(shape: &[u8]) -> Result<Mesh> {
    let byte = |k: usize| shape.get(k).copied().unwrap_or(0) as f64;
    let (segments, rings) = (3 + byte(0) as usize % 14, 2 + byte(1) as usize % 12);
    let (radius, height) = (1.0 + byte(2), 1.0 + 4.0 * byte(3));
    let (taper, bend) = (byte(4) / 300.0, (byte(5) - 128.0) / 64.0);
    let mut xyz = Vec::with_capacity(3 * segments * rings);
    for r in 0..rings {
        let t = r as f64 / (rings - 1) as f64;
        let rr = radius * (1.0 - taper * t);
        for s in 0..segments {
            let a = std::f64::consts::TAU * s as f64 / segments as f64;
            let jitter = (byte(6 + r * segments + s) - 128.0) / 512.0 * rr;
            xyz.extend([
                rr * a.cos() + bend * height * t * t + jitter,
                rr * a.sin(),
                height * t + jitter,
            ]);
        }
    }
    let mut indices = Vec::new();
    for r in 0..rings - 1 {
        for s in 0..segments {
            let (a, b) = ((r * segments + s) as u32, (r * segments + (s + 1) % segments) as u32);
            indices.extend([a, b, b + segments as u32, a + segments as u32]);
        }
    }
    let sizes = vec![4; indices.len() / 4];
    Mesh::from_flat(&xyz, &indices, &sizes)
}
