//! Mesh files: OBJ, PLY (ascii, binary little and big endian), STL (ascii and binary), and the
//! vertex-set JSON files of compas_slicer.
//!
//! The parsers are our own: the crates for these formats (tobj, ply-rs, stl_io) report errors
//! without a line or byte position, which users of large files need to find the fault.
//! Readers return raw polygon soup `(positions, indices, face_sizes)` whose indices are checked
//! against the vertex count; [`Mesh::load`] also builds and validates the mesh.

mod obj;
mod ply;
mod polygons;
mod stl;
mod text;
mod vertex_set;

pub use obj::{parse_obj, read_obj, write_obj};
pub use ply::{parse_ply, read_ply, write_ply, write_ply_binary};
pub use polygons::Polygons;
pub use stl::{parse_stl, read_stl, write_stl};
pub use vertex_set::{parse_vertex_set_json, read_vertex_set_json};

use super::{Mesh, MeshOptions};
use crate::error::{Error, Result};
use nalgebra::Point3;
use std::fmt;
use std::io::Write;
use std::path::Path;

/// Positions, flat face indices and one size per face, as read from a file.
pub type PolygonSoup = (Vec<Point3<f64>>, Vec<u32>, Vec<u32>);

impl Mesh {
    /// Reads an `.obj`, `.ply` or `.stl` file (extension case-insensitive) and builds the mesh.
    ///
    /// Mesh validation errors are prefixed with the file name.
    pub fn load(path: impl AsRef<Path>) -> Result<Mesh> {
        Self::load_with(path, &MeshOptions::default())
    }

    /// [`Mesh::load`] with the file's unit and a weld tolerance ([`Mesh::from_faces_with`]).
    pub fn load_with(path: impl AsRef<Path>, options: &MeshOptions) -> Result<Mesh> {
        let path = path.as_ref();
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let (positions, indices, sizes) = match ext.as_deref() {
            Some("obj") => read_obj(path)?,
            Some("ply") => read_ply(path)?,
            Some("stl") => read_stl(path)?,
            _ => {
                return Err(Error::InvalidArgument(format!(
                    "{}: unknown mesh file type; expected .obj, .ply or .stl",
                    path.display()
                )))
            }
        };
        Mesh::from_faces_with(positions, &indices, &sizes, options).map_err(|e| match e {
            Error::InvalidMesh(m) => Error::InvalidMesh(format!("{}: {m}", path.display())),
            other => other,
        })
    }
}

/// Where something was read: a line of a text file or a byte offset of a binary one.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Location {
    Line(usize),
    Byte(usize),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Byte(n) => write!(f, "byte {n}"),
        }
    }
}

fn parse_error(path: &str, at: Location, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_string(),
        location: at.to_string(),
        message: message.into(),
    }
}

fn read_file(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| io_error(path, e))
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Checks a read coordinate: files with NaN or overflowing numbers are refused where they occur.
fn finite_point(path: &str, at: Location, vertex: usize, xyz: [f64; 3]) -> Result<Point3<f64>> {
    if xyz.iter().all(|c| c.is_finite()) {
        Ok(Point3::from(xyz))
    } else {
        Err(parse_error(
            path,
            at,
            format!(
                "vertex {vertex} has a non-finite coordinate ({}, {}, {})",
                xyz[0], xyz[1], xyz[2]
            ),
        ))
    }
}

/// Checks every face index against the vertex count once the whole file is read
/// (formats may list faces before vertices); `face_at` says where each face was read.
fn check_face_indices(
    path: &str,
    n_vertices: usize,
    indices: &[u32],
    face_sizes: &[u32],
    face_at: &[Location],
    one_based: bool,
) -> Result<()> {
    let mut start = 0usize;
    for (f, (&size, &at)) in face_sizes.iter().zip(face_at).enumerate() {
        let end = start + size as usize;
        if let Some(&v) = indices
            .get(start..end)
            .into_iter()
            .flatten()
            .find(|&&v| v as usize >= n_vertices)
        {
            let message = if one_based {
                format!(
                    "face {f} uses vertex index {}, but the file has {n_vertices} vertices (indices 1 to {n_vertices})",
                    v as u64 + 1
                )
            } else {
                format!("face {f} uses vertex {v}, but the file has {n_vertices} vertices")
            };
            return Err(parse_error(path, at, message));
        }
        start = end;
    }
    Ok(())
}

/// Writes `path` through a buffer; any failure becomes an [`Error::Io`] naming the file.
fn write_file(path: &Path, body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| io_error(path, e))?;
    let mut w = std::io::BufWriter::new(file);
    body(&mut w).and_then(|()| w.flush()).map_err(|e| io_error(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open cylinder of quads: 3 rings of 6 vertices.
    fn tube() -> PolygonSoup {
        let mut p = Vec::new();
        for j in 0..3 {
            for i in 0..6 {
                let a = i as f64 / 6.0 * std::f64::consts::TAU;
                p.push(Point3::new(a.cos() * 0.1, a.sin() / 3.0, j as f64 * 0.7));
            }
        }
        let id = |i: u32, j: u32| j * 6 + i % 6;
        let mut idx = Vec::new();
        for j in 0..2 {
            for i in 0..6 {
                idx.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        (p, idx, vec![4; 12])
    }

    #[test]
    fn every_format_round_trips_through_mesh_load() {
        let dir = std::env::temp_dir().join(format!("appg-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let soup = tube();
        let mesh = Mesh::from_faces(soup.0.clone(), &soup.1, &soup.2).unwrap();
        assert_eq!(mesh.polygons(), (soup.1.clone(), soup.2.clone()), "quads are recovered");
        for name in ["t.obj", "t.PLY", "b.ply", "t.stl"] {
            let path = dir.join(name);
            match name {
                "t.obj" => write_obj(&mesh, &path),
                "t.PLY" => write_ply(&soup, &path),
                "b.ply" => write_ply_binary(&mesh, &path),
                _ => write_stl(&mesh, &path),
            }
            .unwrap();
            let back = Mesh::load(&path).unwrap();
            assert_eq!(back.n_vertices(), 18, "{name}");
            assert_eq!(back.boundary_loops().len(), 2, "{name}");
            if name == "t.stl" {
                // STL renumbers vertices in order of appearance: compare corner positions.
                for t in 0..mesh.n_triangles() {
                    let (a, b) = (back.triangle_points(t), mesh.triangle_points(t));
                    let err = (0..3).map(|k| (a[k] - b[k]).norm()).fold(0.0, f64::max);
                    assert!(err < 1e-7, "triangle {t} moved by {err} (f32 precision is the limit)");
                }
            } else {
                assert_eq!(back.positions(), mesh.positions(), "{name}: bit-exact coordinates");
                assert_eq!(back.polygons(), (soup.1.clone(), soup.2.clone()), "{name}: quads kept");
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn load_names_the_file() {
        let e = Mesh::load("/nonexistent/x.obj").unwrap_err();
        assert!(
            matches!(e, Error::Io { ref path, .. } if path == "/nonexistent/x.obj"),
            "{e:?}"
        );
        let e = Mesh::load("mesh.off").unwrap_err();
        assert_eq!(
            e,
            Error::InvalidArgument("mesh.off: unknown mesh file type; expected .obj, .ply or .stl".into())
        );
    }

    #[test]
    fn writers_refuse_bad_soup() {
        let (p, mut i, s) = tube();
        i[5] = 99;
        let e = write_obj((&p[..], &i[..], &s[..]), "/nonexistent/never.obj").unwrap_err();
        assert_eq!(
            e,
            Error::InvalidArgument("face 1 uses vertex 99, but the mesh has 18 vertices".into())
        );
    }
}
