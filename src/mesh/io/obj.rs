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
    let soup = match halves(data) {
        Some((head, tail)) => {
            // The second half on a second thread, fast lines only: what it cannot read alone (a
            // relative index, an error to number) is read again after the first half.
            let (first, second) = std::thread::scope(|s| {
                let second = s.spawn(|| Soup::fast_only(tail));
                (Soup::read(head, 0, path), second.join())
            });
            let (mut soup, lines) = first?;
            let head_lines = lines - 1;
            match second {
                Ok(Some(second)) => {
                    soup.append(second, head_lines);
                    soup
                }
                _ => soup.read_more(tail, head_lines, path)?,
            }
        }
        None => Soup::read(data, 0, path)?.0,
    };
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

/// Below this size one thread parses the whole file (a second one would not pay for itself).
const PARALLEL_MIN_BYTES: usize = 4 << 20;

/// The text split after the line break nearest its middle, each half whole lines; None for small
/// files and files without a break there.
fn halves(data: &[u8]) -> Option<(&[u8], &[u8])> {
    if data.len() < PARALLEL_MIN_BYTES {
        return None;
    }
    let middle = data.len() / 2;
    let cut = middle + data[middle..].iter().position(|&b| b == b'\n')? + 1;
    Some(data.split_at(cut))
}

/// What the OBJ statements read so far.
struct Soup {
    positions: Vec<Point3<f64>>,
    indices: Vec<u32>,
    sizes: Vec<u32>,
    face_at: Vec<Location>,
}

impl Soup {
    fn with_capacity(bytes: usize) -> Soup {
        // About 40 bytes per vertex line and 2 faces per vertex in a triangle mesh.
        let vertices = bytes / 120;
        Soup {
            positions: Vec::with_capacity(vertices),
            indices: Vec::with_capacity(6 * vertices),
            sizes: Vec::with_capacity(2 * vertices),
            face_at: Vec::with_capacity(2 * vertices),
        }
    }

    /// The statements of `data`, its first line numbered `first_line + 1`, and the number of
    /// pieces between line breaks (the lines, plus one when it ends with a break).
    fn read(data: &[u8], first_line: usize, path: &str) -> Result<(Soup, usize)> {
        let mut soup = Soup::with_capacity(data.len());
        let pieces = soup.read_lines(data, first_line, path)?;
        Ok((soup, pieces))
    }

    /// [`Soup::read`] continued: `data` follows what was read, from line `first_line + 1` on.
    fn read_more(mut self, data: &[u8], first_line: usize, path: &str) -> Result<Soup> {
        self.read_lines(data, first_line, path)?;
        Ok(self)
    }

    fn read_lines(&mut self, data: &[u8], first_line: usize, path: &str) -> Result<usize> {
        let mut pieces = 0;
        for (k, line) in data.split(|&b| b == b'\n').enumerate() {
            let line_no = first_line + k + 1;
            if !self.fast_line(line, line_no) {
                self.statement(line, Location::Line(line_no), path)?;
            }
            pieces = k + 1;
        }
        Ok(pieces)
    }

    /// The statements of `data` when every line is a fast one or carries nothing (faces numbered
    /// by their line in `data`); None at the first line that needs what came before it.
    fn fast_only(data: &[u8]) -> Option<Soup> {
        let mut soup = Soup::with_capacity(data.len());
        for (k, line) in data.split(|&b| b == b'\n').enumerate() {
            if !soup.fast_line(line, k + 1) && !carries_nothing(line) {
                return None;
            }
        }
        Some(soup)
    }

    /// Appends `later`, read from the text after this one's `lines` lines.
    fn append(&mut self, later: Soup, lines: usize) {
        self.positions.extend(later.positions);
        self.indices.extend(later.indices);
        self.sizes.extend(later.sizes);
        self.face_at.extend(later.face_at.into_iter().map(|at| match at {
            Location::Line(l) => Location::Line(l + lines),
            other => other,
        }));
    }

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
            _ if carries_nothing(line) => {}
            _ => return Err(parse_error(path, at, format!("unknown statement '{}'", shown(key)))),
        }
        Ok(())
    }
}

/// Whether a line is blank, a comment or a statement appg ignores.
fn carries_nothing(line: &[u8]) -> bool {
    words(line)
        .next()
        .is_none_or(|key| key.starts_with(b"#") || IGNORED.contains(&key))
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

    /// A strip of `columns` x 2 vertices and its triangles as OBJ text past the two-thread
    /// threshold, with the lines the second half is to hold from `tail` on (after the
    /// vertices, so the faces there may use relative indices).
    fn large_strip(columns: usize, tail: &str) -> (String, usize) {
        let mut text = String::new();
        for i in 0..columns {
            text += &format!("v {i}.25 0.5 1.125\nv {i}.25 1.5 1.125\n");
        }
        let faces_from = columns - 1;
        for i in 0..faces_from {
            let (a, b) = (2 * i + 1, 2 * i + 3);
            text += &format!("f {a} {b} {}\nf {a} {} {}\n", b + 1, b + 1, a + 1);
        }
        assert!(text.len() > PARALLEL_MIN_BYTES, "{} bytes", text.len());
        text += tail;
        (text, faces_from)
    }

    #[test]
    fn a_large_file_reads_in_two_halves_as_in_one() {
        let (text, faces) = large_strip(150_000, "# end\n");
        let (p, i, s) = parse(&text).unwrap();
        assert_eq!(p.len(), 300_000);
        assert_eq!(p[299_999], Point3::new(149_999.25, 1.5, 1.125));
        assert_eq!(s, vec![3; 2 * faces]);
        let expected: Vec<u32> = (0..faces as u32)
            .flat_map(|k| [2 * k, 2 * k + 2, 2 * k + 3, 2 * k, 2 * k + 3, 2 * k + 1])
            .collect();
        assert_eq!(i, expected);
    }

    #[test]
    fn the_second_half_reads_relative_indices_and_numbers_its_errors_by_file_line() {
        // Relative indices need the vertex count of the first half: read again after it.
        let (text, _) = large_strip(150_000, "f -1 -2 -3\n");
        let (p, i, _) = parse(&text).unwrap();
        let n = p.len() as u32;
        assert_eq!(i[i.len() - 3..], [n - 1, n - 2, n - 3]);
        let (text, faces) = large_strip(150_000, "f 1 2 x\n");
        let line = 300_000 + 2 * faces + 1;
        let (at, message) = location(parse(&text).unwrap_err());
        assert_eq!(at, format!("line {line}"), "{message}");
        // A face past the last vertex, found by the check after both halves, by its own line.
        let (text, faces) = large_strip(150_000, "f 1 2 300001\n");
        let (at, message) = location(parse(&text).unwrap_err());
        assert_eq!(at, format!("line {}", 300_000 + 2 * faces + 1));
        assert!(message.contains("vertex index 300001"), "{message}");
    }
}
