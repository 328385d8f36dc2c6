//! Wavefront OBJ: `v` and `f` statements; texture and normal references (`f 1/2/3`, `f 1//3`)
//! and negative (relative) indices are accepted, grouping and material statements ignored.

use super::text::{parse_f64, parse_i64, shown, words};
use super::{check_face_indices, finite_point, parse_error, read_file, write_file, Location, PolygonSoup, Polygons};
use crate::error::Result;
use nalgebra::Point3;
use std::path::Path;

/// Statements that carry nothing appg uses: texture/normal data, grouping, materials, lines,
/// points and free-form geometry.
const IGNORED: &[&[u8]] = &[
    b"vt",
    b"vn",
    b"vp",
    b"o",
    b"g",
    b"s",
    b"usemtl",
    b"mtllib",
    b"l",
    b"p",
    b"mg",
    b"lod",
    b"maplib",
    b"usemap",
    b"shadow_obj",
    b"trace_obj",
    b"bevel",
    b"c_interp",
    b"d_interp",
    b"ctech",
    b"stech",
    b"cstype",
    b"deg",
    b"bmat",
    b"step",
    b"curv",
    b"curv2",
    b"surf",
    b"parm",
    b"trim",
    b"hole",
    b"scrv",
    b"sp",
    b"end",
    b"con",
    b"call",
    b"csh",
];

/// Reads an OBJ file as polygon soup.
pub fn read_obj(path: impl AsRef<Path>) -> Result<PolygonSoup> {
    let path = path.as_ref();
    parse_obj(&read_file(path)?, &path.display().to_string())
}

/// Parses OBJ text; `path` names the source in errors.
///
/// Well-formed `v` and `f` lines take a fast path (about 0.1 s per 100 MB on one core); any other
/// line, and any line the fast path cannot read, goes through the full statement parser, which
/// gives the error messages.
pub fn parse_obj(data: &[u8], path: &str) -> Result<PolygonSoup> {
    // About 40 bytes per vertex line and 2 faces per vertex in a triangle mesh.
    let vertices = data.len() / 120;
    let mut soup = Soup {
        positions: Vec::with_capacity(vertices),
        indices: Vec::with_capacity(6 * vertices),
        sizes: Vec::with_capacity(2 * vertices),
        face_at: Vec::with_capacity(2 * vertices),
    };
    for (k, line) in data.split(|&b| b == b'\n').enumerate() {
        if !soup.fast_line(line, k + 1) {
            soup.statement(line, Location::Line(k + 1), path)?;
        }
    }
    check_face_indices(
        path,
        soup.positions.len(),
        &soup.indices,
        &soup.sizes,
        &soup.face_at,
        true,
    )?;
    Ok((soup.positions, soup.indices, soup.sizes))
}

/// What the OBJ statements read so far.
struct Soup {
    positions: Vec<Point3<f64>>,
    indices: Vec<u32>,
    sizes: Vec<u32>,
    face_at: Vec<Location>,
}

impl Soup {
    /// Reads a plain `v x y z ...` or `f i j k ...` line; false (with nothing read) for any other
    /// line or anything unusual in it, which [`Soup::statement`] then reads or reports.
    fn fast_line(&mut self, line: &[u8], line_no: usize) -> bool {
        let mut w = words(line);
        match w.next() {
            Some(b"v") => {
                let mut xyz = [0.0; 3];
                for c in &mut xyz {
                    match w.next().and_then(parse_f64) {
                        Some(x) if x.is_finite() => *c = x,
                        _ => return false,
                    }
                }
                self.positions.push(Point3::from(xyz));
                true
            }
            Some(b"f") => {
                let before = self.indices.len();
                for token in w {
                    match fast_index(token) {
                        Some(v) => self.indices.push(v),
                        None => {
                            self.indices.truncate(before);
                            return false;
                        }
                    }
                }
                let size = self.indices.len() - before;
                if size < 3 {
                    self.indices.truncate(before);
                    return false;
                }
                self.sizes.push(size as u32);
                self.face_at.push(Location::Line(line_no));
                true
            }
            _ => false,
        }
    }

    /// Reads one statement, or names what is wrong with it.
    fn statement(&mut self, line: &[u8], at: Location, path: &str) -> Result<()> {
        let mut w = words(line);
        let Some(key) = w.next() else { return Ok(()) };
        match key {
            b"v" => {
                let v = self.positions.len();
                let mut xyz = [0.0; 3];
                for (c, axis) in xyz.iter_mut().zip(["x", "y", "z"]) {
                    let token = w
                        .next()
                        .ok_or_else(|| parse_error(path, at, format!("vertex {v} has no {axis} coordinate")))?;
                    *c = parse_f64(token).ok_or_else(|| {
                        parse_error(
                            path,
                            at,
                            format!("vertex {v}: {axis} coordinate '{}' is not a number", shown(token)),
                        )
                    })?;
                }
                self.positions.push(finite_point(path, at, v, xyz)?);
            }
            b"f" => {
                let f = self.sizes.len();
                let before = self.indices.len();
                for token in w {
                    let v = resolve(token, self.positions.len())
                        .map_err(|m| parse_error(path, at, format!("face {f}: {m}")))?;
                    self.indices.push(v);
                }
                let size = self.indices.len() - before;
                if size < 3 {
                    return Err(parse_error(
                        path,
                        at,
                        format!("face {f} has {size} vertices; a face needs at least 3"),
                    ));
                }
                self.sizes.push(size as u32);
                self.face_at.push(at);
            }
            _ if key.starts_with(b"#") || IGNORED.contains(&key) => {}
            _ => return Err(parse_error(path, at, format!("unknown statement '{}'", shown(key)))),
        }
        Ok(())
    }
}

/// The 0-based vertex of a face token `v` or `v/...` with a positive index of at most 9 digits and
/// no leading zero (the common case); None for anything else, which [`resolve`] reads or reports.
fn fast_index(token: &[u8]) -> Option<u32> {
    let digits = token.split(|&b| b == b'/').next()?;
    if digits.is_empty() || digits.len() > 9 || digits[0] == b'0' {
        return None;
    }
    let mut i = 0u32;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        i = i * 10 + (d - b'0') as u32;
    }
    Some(i - 1)
}

/// The 0-based vertex of a face token `v`, `v/vt`, `v//vn` or `v/vt/vn`, given the number of
/// vertices read so far (negative indices count back from the last of them).
fn resolve(token: &[u8], n_so_far: usize) -> std::result::Result<u32, String> {
    let vertex = token.split(|&b| b == b'/').next().unwrap_or(token);
    let i = parse_i64(vertex).ok_or_else(|| format!("'{}' is not a vertex index", shown(token)))?;
    let resolved = match i {
        0 => return Err("vertex index 0 is invalid (OBJ indices start at 1)".into()),
        i if i > 0 => i - 1,
        i => {
            let r = n_so_far as i64 + i;
            if r < 0 {
                return Err(format!(
                    "relative vertex index {i} reaches before the first vertex ({n_so_far} vertices precede this line)"
                ));
            }
            r
        }
    };
    u32::try_from(resolved).map_err(|_| format!("vertex index {i} is too large"))
}

/// Writes an OBJ file with full-precision coordinates; polygons keep their vertex count.
pub fn write_obj<'a>(mesh: impl Into<Polygons<'a>>, path: impl AsRef<Path>) -> Result<()> {
    let mesh = mesh.into();
    mesh.check()?;
    write_file(path.as_ref(), |w| {
        writeln!(
            w,
            "# appg mesh: {} vertices, {} faces",
            mesh.positions.len(),
            mesh.face_sizes.len()
        )?;
        for p in mesh.positions {
            writeln!(w, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
        }
        for face in mesh.faces() {
            w.write_all(b"f")?;
            for &v in face {
                write!(w, " {}", v as u64 + 1)?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    fn parse(text: &str) -> Result<PolygonSoup> {
        parse_obj(text.as_bytes(), "t.obj")
    }

    fn location(e: Error) -> (String, String) {
        match e {
            Error::Parse { location, message, .. } => (location, message),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn reads_all_face_forms_and_ignores_the_rest() {
        let text = "# c\nmtllib a.mtl\no x\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
                    g grp\ns off\nusemtl m\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 -1//1\nf 1/1 2/1 3/1 4/1\n";
        let (p, i, s) = parse(text).unwrap();
        assert_eq!(p.len(), 4);
        assert_eq!(p[2].coords.as_slice(), &[1.0, 1.0, 0.0]);
        assert_eq!(i, vec![0, 1, 2, 0, 2, 3, 0, 1, 2, 3]);
        assert_eq!(s, vec![3, 3, 4]);
    }

    #[test]
    fn errors_carry_the_line() {
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 zero\n").unwrap_err();
        assert_eq!(
            location(e),
            ("line 3".into(), "vertex 2: z coordinate 'zero' is not a number".into())
        );
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n").unwrap_err();
        assert_eq!(
            location(e),
            (
                "line 5".into(),
                "face 0 uses vertex index 4, but the file has 3 vertices (indices 1 to 3)".into()
            )
        );
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n").unwrap_err();
        assert_eq!(location(e).0, "line 4");
    }

    #[test]
    fn faces_may_come_before_their_vertices() {
        let (_, i, _) = parse("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(i, vec![0, 1, 2]);
    }
}
