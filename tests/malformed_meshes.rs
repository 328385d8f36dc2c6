//! The catalog of malformed inputs: each one must give its own error variant and a message that
//! names the offending element (face, vertex, edge, line or byte). None may panic.

use appg::mesh::{io, MeshWarning};
use appg::{Error, Mesh};
use std::path::{Path, PathBuf};

/// A mesh as hosts pass it: xyz, flat indices, face sizes.
#[derive(Clone)]
struct Flat {
    xyz: Vec<f64>,
    idx: Vec<u32>,
    sizes: Vec<u32>,
}

/// An open cylinder of `nu` x `nv` quads (radius 1, height 1) as flat arrays.
fn cylinder(nu: u32, nv: u32) -> Flat {
    let mut xyz = Vec::new();
    for j in 0..=nv {
        for i in 0..nu {
            let a = i as f64 / nu as f64 * std::f64::consts::TAU;
            xyz.extend([a.cos(), a.sin(), j as f64 / nv as f64]);
        }
    }
    let id = |i: u32, j: u32| j * nu + i % nu;
    let mut idx = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            idx.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Flat {
        xyz,
        idx,
        sizes: vec![4; (nu * nv) as usize],
    }
}

fn invalid(m: &str) -> Error {
    Error::InvalidMesh(m.to_string())
}

fn parse(path: &Path, location: &str, message: &str) -> Error {
    Error::Parse {
        path: path.display().to_string(),
        location: location.to_string(),
        message: message.to_string(),
    }
}

/// A fresh directory for this test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("appg-malformed-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn file(dir: &Path, name: &str, content: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, content).unwrap();
    path
}

/// Runs every case, then reports all that did not give exactly the expected error.
fn check(cases: Vec<(&str, Result<Mesh, Error>, Error)>) {
    let n = cases.len();
    let failures: Vec<String> = cases
        .into_iter()
        .filter_map(|(name, got, want)| match got {
            Err(e) if e == want => None,
            Err(e) => Some(format!("{name}:\n  got  {e:?}\n  want {want:?}")),
            Ok(_) => Some(format!("{name}: accepted, want {want:?}")),
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {n} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn flat_array_catalog() {
    let base = cylinder(8, 2);
    let with = |edit: &dyn Fn(&mut Flat)| {
        let mut m = base.clone();
        edit(&mut m);
        Mesh::from_flat(&m.xyz, &m.idx, &m.sizes)
    };
    // Small meshes given vertex by vertex.
    let square = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0];
    let tetra = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let two_triangles_apart = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 0.0, 0.0, 6.0, 0.0, 0.0, 5.0, 1.0, 0.0,
    ];
    let bowtie = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, -1.0, 0.0, 0.0, -1.0, -1.0, 0.0,
    ];
    let fin = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.5, -1.0, 0.0, 0.5, 0.0, 1.0,
    ];
    check(vec![
        (
            "index out of range",
            with(&|m| m.idx[17] = 9001),
            invalid("face 4 uses vertex 9001, but the mesh has 24 vertices"),
        ),
        (
            "NaN coordinate",
            with(&|m| m.xyz[3 * 5 + 1] = f64::NAN),
            invalid("vertex 5 has a non-finite coordinate (-0.7071067811865477, NaN, 0)"),
        ),
        (
            "infinite coordinate",
            with(&|m| m.xyz[3 * 16 + 2] = f64::NEG_INFINITY),
            invalid("vertex 16 has a non-finite coordinate (1, 0, -inf)"),
        ),
        (
            "coordinate so large that lengths overflow",
            with(&|m| m.xyz[3 * 2] = -1e300),
            invalid("vertex 2 has coordinate -1e300, beyond ±1e100; its geometry would overflow"),
        ),
        (
            "degenerate face (collinear corners)",
            Mesh::from_flat(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 0.0, 0.0], &[0, 1, 2], &[3]),
            invalid("face 0 has zero area (vertices 0, 1, 2 are collinear or coincide)"),
        ),
        (
            "degenerate face (two corners coincide)",
            with(&|m| m.xyz[3 * 9..3 * 9 + 3].copy_from_slice(&[1.0, 0.0, 0.5])),
            invalid("face 0 has zero area (vertices 0, 9, 8 are collinear or coincide)"),
        ),
        (
            "repeated vertex in a face",
            with(&|m| m.idx[4 * 3 + 2] = m.idx[4 * 3]),
            invalid("face 3 uses vertex 3 twice"),
        ),
        (
            "non-manifold edge (three faces on one edge)",
            Mesh::from_flat(&fin, &[0, 1, 2, 1, 0, 3, 0, 1, 4], &[3, 3, 3]),
            invalid("non-manifold edge (0, 1): shared by 3 faces (0, 1, 2)"),
        ),
        (
            "non-manifold vertex (bowtie)",
            Mesh::from_flat(&bowtie, &[0, 1, 2, 0, 3, 4], &[3, 3]),
            invalid("non-manifold vertex 0: its faces form more than one fan (two sheets touch there)"),
        ),
        (
            "inconsistent orientation (one quad flipped)",
            with(&|m| m.idx[4 * 5..4 * 5 + 4].reverse()),
            invalid("inconsistent orientation: faces 4 and 5 both traverse edge (5, 13) in the same direction"),
        ),
        (
            "closed mesh (tetrahedron, no boundary)",
            Mesh::from_flat(&tetra, &[0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3], &[3, 3, 3, 3]),
            invalid("the mesh has no boundary (it is closed); appg needs the open tube ends as source and sinks"),
        ),
        (
            "several components",
            Mesh::from_flat(&two_triangles_apart, &[0, 1, 2, 3, 4, 5], &[3, 3]),
            invalid("the mesh has 2 connected components (vertex counts 3, 3); appg needs one connected tube"),
        ),
        (
            "face of size 2",
            with(&|m| {
                m.idx.drain(6..8);
                m.sizes[1] = 2;
            }),
            invalid("face 1 has 2 vertices; a face needs at least 3"),
        ),
        (
            "face of size 0",
            with(&|m| m.sizes.insert(3, 0)),
            invalid("face 3 has 0 vertices; a face needs at least 3"),
        ),
        (
            "index count does not match the face sizes",
            with(&|m| {
                m.idx.pop();
            }),
            invalid("the face sizes add up to 64 indices, but 63 indices were given"),
        ),
        (
            "empty mesh",
            Mesh::from_flat(&[], &[], &[]),
            invalid("the mesh has no vertices"),
        ),
        (
            "vertices but no faces",
            Mesh::from_flat(&square, &[], &[]),
            invalid("the mesh has no faces"),
        ),
        (
            "xyz length not a multiple of 3",
            Mesh::from_flat(&square[..11], &[0, 1, 2], &[3]),
            Error::InvalidArgument("xyz holds 11 doubles, which is not a multiple of 3".into()),
        ),
    ]);
}

#[test]
fn unreferenced_vertices_are_a_warning_not_an_error() {
    let mut m = cylinder(8, 2);
    m.xyz.extend([5.0, 5.0, 5.0, 6.0, 6.0, 6.0]);
    let mesh = Mesh::from_flat(&m.xyz, &m.idx, &m.sizes).unwrap();
    assert_eq!(
        mesh.warnings(),
        &[MeshWarning::UnreferencedVertices { count: 2, first: 24 }]
    );
    assert_eq!(
        mesh.warnings()[0].to_string(),
        "2 vertices are used by no face (first: vertex 24); they are ignored"
    );
    assert_eq!(mesh.n_vertices(), 26, "indices stay valid");
}

#[test]
fn huge_coordinates_up_to_the_limit_are_not_called_degenerate() {
    let s = 1e100;
    let mesh = Mesh::from_flat(
        &[0.0, 0.0, 0.0, s, 0.0, 0.0, s, s, 0.0, 0.0, s, 0.0],
        &[0, 1, 2, 3],
        &[4],
    );
    assert_eq!(mesh.map(|m| m.n_triangles()), Ok(2));
}

const OBJ_SQUARE: &str = "# a square of two triangles\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut d = vec![b' '; 80];
    d.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        d.extend([0u8; 12]);
        t.iter().flatten().for_each(|c| d.extend(c.to_le_bytes()));
        d.extend([0, 0]);
    }
    d
}

fn binary_ply(body: &[u8], faces: u32) -> Vec<u8> {
    let mut d = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    d.extend(body);
    d
}

fn triangle_ply_body(face: [i32; 3]) -> Vec<u8> {
    let mut body = Vec::new();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        body.extend(c.to_le_bytes());
    }
    body.push(3);
    face.iter().for_each(|v| body.extend(v.to_le_bytes()));
    body
}

#[test]
fn file_catalog() {
    let dir = scratch("files");
    let obj = |name: &str, text: &str| file(&dir, name, text.as_bytes());
    let square_stl = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
    ];
    let mut truncated_stl = binary_stl(&square_stl);
    truncated_stl.truncate(84 + 50 + 20);
    let stl_sliver = binary_stl(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]]);
    let ascii_stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";

    let p1 = obj("index0.obj", &OBJ_SQUARE.replace("f 1 3 4", "f 0 3 4"));
    let p2 = obj("negative.obj", &OBJ_SQUARE.replace("f 1 3 4", "f -1 -2 -5"));
    let p3 = obj("word.obj", &OBJ_SQUARE.replace("v 1 1 0", "v 1 one 0"));
    let p4 = obj("range.obj", &OBJ_SQUARE.replace("f 1 3 4", "f 1 3 9001"));
    let p5 = obj("statement.obj", &OBJ_SQUARE.replace("# a square", "solid a square"));
    let p6 = obj("short.obj", &OBJ_SQUARE.replace("f 1 3 4", "f 1//1 3//1"));
    let p7 = obj("nan.obj", &OBJ_SQUARE.replace("v 1 0 0", "v 1 nan 0"));
    let p8 = obj("missing-z.obj", &OBJ_SQUARE.replace("v 0 1 0", "v 0 1"));
    let p9 = obj(
        "closed.OBJ",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n",
    );
    let p10 = file(&dir, "truncated.stl", &truncated_stl);
    let p11 = file(&dir, "header-only.stl", &[b' '; 60]);
    let p12 = file(&dir, "sliver.stl", &stl_sliver);
    let p13 = obj("word.stl", &ascii_stl.replace("vertex 1 0 0", "vertex 1 0 z"));
    let p14 = obj("endloop.stl", &ascii_stl.replace("endloop", "endlop"));
    let p15 = obj("not-ply.ply", "ply format ascii 1.0\n");
    let p16 = obj("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
    let p17 = obj(
        "no-end.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
    );
    let p18 = obj(
        "type.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n",
    );
    let p19 = file(
        &dir,
        "truncated.ply",
        &binary_ply(&triangle_ply_body([0, 1, 2])[..30], 1),
    );
    let p20 = file(&dir, "range.ply", &binary_ply(&triangle_ply_body([0, 1, 7]), 1));
    let p21 = file(&dir, "negative.ply", &binary_ply(&triangle_ply_body([0, -1, 2]), 1));
    let p22 = obj(
        "ascii.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n",
    );
    let p23 = obj(
        "no-xyz.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
    );
    let p24 = obj(
        "list-x.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\nend_header\n1 0 0 0\n",
    );
    let p25 = obj(
        "scalar-face.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty int vertex_indices\nend_header\n0 0 0\n0\n",
    );
    let p26 = obj(
        "empty-element.ply",
        "ply\nformat ascii 1.0\nelement nothing 9000000000000000000\nelement vertex 1\nproperty float x\n\
         property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n3 0 0 1\n",
    );
    let missing = dir.join("missing.obj");
    let io_message = std::fs::read(&missing).unwrap_err().to_string();
    check(vec![
        (
            "OBJ index 0",
            Mesh::load(&p1),
            parse(
                &p1,
                "line 7",
                "face 1: vertex index 0 is invalid (OBJ indices start at 1)",
            ),
        ),
        (
            "OBJ negative index out of range",
            Mesh::load(&p2),
            parse(
                &p2,
                "line 7",
                "face 1: relative vertex index -5 reaches before the first vertex (4 vertices precede this line)",
            ),
        ),
        (
            "OBJ non-numeric coordinate",
            Mesh::load(&p3),
            parse(&p3, "line 4", "vertex 2: y coordinate 'one' is not a number"),
        ),
        (
            "OBJ index beyond the vertex count",
            Mesh::load(&p4),
            parse(
                &p4,
                "line 7",
                "face 1 uses vertex index 9001, but the file has 4 vertices (indices 1 to 4)",
            ),
        ),
        (
            "OBJ unknown statement",
            Mesh::load(&p5),
            parse(&p5, "line 1", "unknown statement 'solid'"),
        ),
        (
            "OBJ face of 2 vertices",
            Mesh::load(&p6),
            parse(&p6, "line 7", "face 1 has 2 vertices; a face needs at least 3"),
        ),
        (
            "OBJ NaN coordinate",
            Mesh::load(&p7),
            parse(&p7, "line 3", "vertex 1 has a non-finite coordinate (1, NaN, 0)"),
        ),
        (
            "OBJ missing coordinate",
            Mesh::load(&p8),
            parse(&p8, "line 5", "vertex 3 has no z coordinate"),
        ),
        (
            "OBJ that parses but is closed",
            Mesh::load(&p9),
            invalid(&format!(
                "{}: the mesh has no boundary (it is closed); appg needs the open tube ends as source and sinks",
                p9.display()
            )),
        ),
        (
            "truncated binary STL",
            Mesh::load(&p10),
            parse(
                &p10,
                "byte 154",
                "the file ends inside triangle 1; its header announces 2 triangles",
            ),
        ),
        (
            "STL shorter than its header",
            Mesh::load(&p11),
            parse(&p11, "byte 60", "the file ends inside the 84-byte binary STL header"),
        ),
        (
            "STL triangle whose corners weld together",
            Mesh::load(&p12),
            invalid(&format!("{}: face 0 uses vertex 1 twice", p12.display())),
        ),
        (
            "ascii STL non-numeric coordinate",
            Mesh::load(&p13),
            parse(&p13, "line 5", "facet 0 vertex: expected a number, found 'z'"),
        ),
        (
            "ascii STL bad keyword",
            Mesh::load(&p14),
            parse(&p14, "line 7", "expected 'endloop', found 'endlop'"),
        ),
        (
            "bad PLY magic",
            Mesh::load(&p15),
            parse(&p15, "line 1", "not a PLY file: the first line must be 'ply'"),
        ),
        (
            "unknown PLY format",
            Mesh::load(&p16),
            parse(&p16, "line 2", "unknown PLY format 'binary_middle_endian'"),
        ),
        (
            "PLY header without end_header",
            Mesh::load(&p17),
            parse(&p17, "line 5", "the header has no end_header line"),
        ),
        (
            "PLY unknown property type",
            Mesh::load(&p18),
            parse(&p18, "line 4", "unknown property type 'float128'"),
        ),
        (
            "truncated binary PLY",
            Mesh::load(&p19),
            parse(
                &p19,
                &format!("byte {}", std::fs::metadata(&p19).unwrap().len()),
                "vertex 2: the file ends here",
            ),
        ),
        (
            "PLY index out of range",
            Mesh::load(&p20),
            parse(
                &p20,
                &format!("byte {}", std::fs::metadata(&p20).unwrap().len() - 13),
                "face 0 uses vertex 7, but the file has 3 vertices",
            ),
        ),
        (
            "PLY negative index",
            Mesh::load(&p21),
            parse(
                &p21,
                &format!("byte {}", std::fs::metadata(&p21).unwrap().len() - 4),
                "face 0: vertex index -1 is not a valid index",
            ),
        ),
        (
            "ascii PLY non-numeric coordinate",
            Mesh::load(&p22),
            parse(&p22, "line 12", "vertex 2: 'x' is not a number"),
        ),
        (
            "PLY vertex without y, z",
            Mesh::load(&p23),
            parse(&p23, "line 3", "the vertex element lacks a scalar x, y or z property"),
        ),
        (
            "PLY coordinate given as a list",
            Mesh::load(&p24),
            parse(&p24, "line 3", "the vertex element lacks a scalar x, y or z property"),
        ),
        (
            "PLY vertex_indices not a list",
            Mesh::load(&p25),
            parse(&p25, "line 7", "the face element has no vertex_indices list"),
        ),
        (
            "PLY huge element without properties, then a bad index",
            Mesh::load(&p26),
            parse(&p26, "line 12", "face 0 uses vertex 1, but the file has 1 vertices"),
        ),
        (
            "missing file",
            Mesh::load(&missing),
            Error::Io {
                path: missing.display().to_string(),
                message: io_message,
            },
        ),
        (
            "unknown extension",
            Mesh::load(dir.join("mesh.off")),
            Error::InvalidArgument(format!(
                "{}: unknown mesh file type; expected .obj, .ply or .stl",
                dir.join("mesh.off").display()
            )),
        ),
    ]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn vertex_set_json_catalog() {
    let dir = scratch("json");
    let good = file(&dir, "boundaryLOW.json", b"[0, 1, 2, 7]");
    assert_eq!(io::read_vertex_set_json(&good).unwrap(), vec![0, 1, 2, 7]);
    let cases = [
        (
            "object.json",
            &b"{\"vertices\": [1]}"[..],
            "line 1",
            "expected a JSON list of vertex indices, e.g. [0, 1, 2]",
        ),
        (
            "negative.json",
            b"[0, -3]",
            "line 1",
            "list item 1 is -3, not a vertex index (an integer >= 0)",
        ),
        (
            "fraction.json",
            b"[0.5]",
            "line 1",
            "list item 0 is 0.5, not a vertex index (an integer >= 0)",
        ),
        (
            "text.json",
            b"[\"a\"]",
            "line 1",
            "list item 0 is \"a\", not a vertex index (an integer >= 0)",
        ),
        (
            "cut.json",
            b"[1,\n2,\n",
            "line 3",
            "EOF while parsing a value (column 0)",
        ),
    ];
    for (name, content, location, message) in cases {
        let path = file(&dir, name, content);
        assert_eq!(
            io::read_vertex_set_json(&path),
            Err(parse(&path, location, message)),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
