//! PLY, ascii and binary (little and big endian): the `vertex` element's x, y, z and the
//! `face` element's `vertex_indices` (or `vertex_index`) list; every other element and
//! property is read past.

use super::text::{parse_f64, parse_i64, shown, words, Tokens};
use super::{check_face_indices, finite_point, parse_error, read_file, write_file, Location, PolygonSoup, Polygons};
use crate::error::Result;
use std::io::Write;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    Ascii,
    LittleEndian,
    BigEndian,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn from_name(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
    fn range(self) -> Option<(i64, i64)> {
        match self {
            Scalar::I8 => Some((i8::MIN as i64, i8::MAX as i64)),
            Scalar::U8 => Some((0, u8::MAX as i64)),
            Scalar::I16 => Some((i16::MIN as i64, i16::MAX as i64)),
            Scalar::U16 => Some((0, u16::MAX as i64)),
            Scalar::I32 => Some((i32::MIN as i64, i32::MAX as i64)),
            Scalar::U32 => Some((0, u32::MAX as i64)),
            Scalar::F32 | Scalar::F64 => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Property {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Element {
    name: Vec<u8>,
    count: u64,
    properties: Vec<(Vec<u8>, Property)>,
    line: usize,
}

impl Element {
    /// The first property with one of `names` that is a list (or a scalar when `list` is false).
    fn find(&self, names: &[&[u8]], list: bool) -> Option<usize> {
        self.properties
            .iter()
            .position(|(n, p)| names.contains(&n.as_slice()) && matches!(p, Property::List { .. }) == list)
    }
}

struct Header {
    format: Format,
    elements: Vec<Element>,
    body_start: usize,
    body_line: usize,
}

/// Reads a PLY file as polygon soup.
pub fn read_ply(path: impl AsRef<Path>) -> Result<PolygonSoup> {
    let path = path.as_ref();
    parse_ply(&read_file(path)?, &path.display().to_string())
}

/// Parses PLY data; `path` names the source in errors.
pub fn parse_ply(data: &[u8], path: &str) -> Result<PolygonSoup> {
    let header = parse_header(data, path)?;
    let mut body = Body {
        data,
        format: header.format,
        pos: header.body_start,
        tokens: Tokens::new(data.get(header.body_start..).unwrap_or(&[]), header.body_line),
    };
    let (mut positions, mut indices, mut sizes, mut face_at) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let vertex_element = header.elements.iter().position(|e| e.name == b"vertex");
    let face_element = header.elements.iter().position(|e| e.name == b"face");
    for (k, element) in header.elements.iter().enumerate() {
        let name = String::from_utf8_lossy(&element.name);
        let xyz = if Some(k) == vertex_element {
            let axes = [&b"x"[..], b"y", b"z"].map(|a| element.find(&[a], false));
            match axes {
                [Some(x), Some(y), Some(z)] => Some([x, y, z]),
                _ => {
                    return Err(parse_error(
                        path,
                        Location::Line(element.line),
                        "the vertex element lacks a scalar x, y or z property",
                    ))
                }
            }
        } else {
            None
        };
        let face_list = if Some(k) == face_element {
            Some(
                element
                    .find(&[b"vertex_indices", b"vertex_index"], true)
                    .ok_or_else(|| {
                        parse_error(
                            path,
                            Location::Line(element.line),
                            "the face element has no vertex_indices list",
                        )
                    })?,
            )
        } else {
            None
        };
        if element.properties.is_empty() {
            // Nothing to read, however large the count.
            continue;
        }
        for i in 0..element.count {
            let at = body.start_location();
            let fail = |body: &Body, fault: Fault| {
                let (at, what) = match fault {
                    Fault::End => (body.end_location(), "the file ends here".to_string()),
                    Fault::Bad(m) => (body.location(), m),
                };
                parse_error(path, at, format!("{name} {i}: {what}"))
            };
            let mut point = [0.0; 3];
            for (p, &(_, property)) in element.properties.iter().enumerate() {
                match property {
                    Property::Scalar(ty) => {
                        let value = body.scalar(ty).map_err(|f| fail(&body, f))?;
                        if let Some(axis) = xyz.and_then(|a| a.iter().position(|&x| x == p)) {
                            point[axis] = value;
                        }
                    }
                    Property::List { count, item } => {
                        let n = body.scalar(count).map_err(|f| fail(&body, f))?;
                        if n < 0.0 {
                            return Err(fail(&body, Fault::Bad(format!("list length {n} is negative"))));
                        }
                        let n = n as u64;
                        let is_face_list = face_list == Some(p);
                        for _ in 0..n {
                            let value = body.scalar(item).map_err(|f| fail(&body, f))?;
                            if is_face_list {
                                indices.push(vertex_index(value).map_err(|m| fail(&body, Fault::Bad(m)))?);
                            }
                        }
                        if is_face_list {
                            if n < 3 {
                                return Err(parse_error(
                                    path,
                                    at,
                                    format!("face {i} has {n} vertices; a face needs at least 3"),
                                ));
                            }
                            sizes.push(n as u32);
                            face_at.push(at);
                        }
                    }
                }
            }
            if xyz.is_some() {
                positions.push(finite_point(path, at, positions.len(), point)?);
            }
        }
    }
    check_face_indices(path, positions.len(), &indices, &sizes, &face_at, false)?;
    Ok((positions, indices, sizes))
}

fn vertex_index(value: f64) -> std::result::Result<u32, String> {
    if value.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&value) {
        Ok(value as u32)
    } else {
        Err(format!("vertex index {value} is not a valid index"))
    }
}

fn parse_header(data: &[u8], path: &str) -> Result<Header> {
    let mut lines = data.split(|&b| b == b'\n');
    let mut offset = 0usize;
    let mut line_no = 0usize;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(line) = lines.next() else {
            return Err(parse_error(
                path,
                Location::Line(line_no),
                "the header has no end_header line",
            ));
        };
        offset += line.len() + 1;
        line_no += 1;
        let at = Location::Line(line_no);
        let err = |m: String| parse_error(path, at, m);
        let w: Vec<&[u8]> = words(line).collect();
        if line_no == 1 {
            if w != [b"ply"] {
                return Err(err("not a PLY file: the first line must be 'ply'".into()));
            }
            continue;
        }
        match w.as_slice() {
            [] => {}
            [b"comment" | b"obj_info", ..] => {}
            [b"format", kind, version] => {
                if *version != b"1.0" {
                    return Err(err(format!("unsupported PLY version '{}'", shown(version))));
                }
                format = Some(match *kind {
                    b"ascii" => Format::Ascii,
                    b"binary_little_endian" => Format::LittleEndian,
                    b"binary_big_endian" => Format::BigEndian,
                    other => return Err(err(format!("unknown PLY format '{}'", shown(other)))),
                });
            }
            [b"element", name, count] => {
                let count = parse_i64(count)
                    .and_then(|c| u64::try_from(c).ok())
                    .ok_or_else(|| err(format!("element count '{}' is not a number >= 0", shown(count))))?;
                if elements.iter().any(|e| e.name == *name) {
                    return Err(err(format!("element '{}' is declared twice", shown(name))));
                }
                elements.push(Element {
                    name: name.to_vec(),
                    count,
                    properties: Vec::new(),
                    line: line_no,
                });
            }
            [b"property", rest @ ..] => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| err("a property before any element".into()))?;
                let ty = |name: &[u8]| {
                    Scalar::from_name(name).ok_or_else(|| err(format!("unknown property type '{}'", shown(name))))
                };
                let (property, name) = match rest {
                    [b"list", count, item, name] => {
                        let count = ty(count)?;
                        if count.range().is_none() {
                            return Err(err("a list count must have an integer type".into()));
                        }
                        (Property::List { count, item: ty(item)? }, name)
                    }
                    [scalar, name] => (Property::Scalar(ty(scalar)?), name),
                    _ => {
                        return Err(err(
                            "expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'".into()
                        ))
                    }
                };
                element.properties.push((name.to_vec(), property));
            }
            [b"end_header"] => break,
            _ => return Err(err(format!("unexpected header line '{}'", shown(line.trim_ascii())))),
        }
    }
    let format = format.ok_or_else(|| parse_error(path, Location::Line(line_no), "the header has no format line"))?;
    Ok(Header {
        format,
        elements,
        body_start: offset.min(data.len()),
        body_line: line_no + 1,
    })
}

enum Fault {
    End,
    Bad(String),
}

/// The data after the header: tokens (ascii) or bytes (binary).
struct Body<'a> {
    data: &'a [u8],
    format: Format,
    pos: usize,
    tokens: Tokens<'a>,
}

impl Body<'_> {
    /// Where the next value starts.
    fn start_location(&mut self) -> Location {
        match self.format {
            Format::Ascii => Location::Line(self.tokens.next_line()),
            _ => Location::Byte(self.pos),
        }
    }

    /// Where the last value was read.
    fn location(&self) -> Location {
        match self.format {
            Format::Ascii => Location::Line(self.tokens.line()),
            _ => Location::Byte(self.pos),
        }
    }

    fn end_location(&self) -> Location {
        match self.format {
            Format::Ascii => Location::Line(self.tokens.line()),
            _ => Location::Byte(self.data.len()),
        }
    }

    fn scalar(&mut self, ty: Scalar) -> std::result::Result<f64, Fault> {
        if self.format == Format::Ascii {
            let token = self.tokens.next().ok_or(Fault::End)?;
            return match ty.range() {
                Some((lo, hi)) => parse_i64(token)
                    .filter(|v| (lo..=hi).contains(v))
                    .map(|v| v as f64)
                    .ok_or_else(|| Fault::Bad(format!("'{}' is not an integer in {lo}..={hi}", shown(token)))),
                None => parse_f64(token).ok_or_else(|| Fault::Bad(format!("'{}' is not a number", shown(token)))),
            };
        }
        let size = ty.size();
        let bytes = self.data.get(self.pos..self.pos + size).ok_or(Fault::End)?;
        self.pos += size;
        let mut b = [0u8; 8];
        b[..size].copy_from_slice(bytes);
        if self.format == Format::BigEndian {
            b[..size].reverse();
        }
        let [b0, b1, b2, b3, ..] = b;
        Ok(match ty {
            Scalar::I8 => b0 as i8 as f64,
            Scalar::U8 => b0 as f64,
            Scalar::I16 => i16::from_le_bytes([b0, b1]) as f64,
            Scalar::U16 => u16::from_le_bytes([b0, b1]) as f64,
            Scalar::I32 => i32::from_le_bytes([b0, b1, b2, b3]) as f64,
            Scalar::U32 => u32::from_le_bytes([b0, b1, b2, b3]) as f64,
            Scalar::F32 => f32::from_le_bytes([b0, b1, b2, b3]) as f64,
            Scalar::F64 => f64::from_le_bytes(b),
        })
    }
}

/// Writes an ascii PLY with double coordinates; polygons keep their vertex count.
pub fn write_ply<'a>(mesh: impl Into<Polygons<'a>>, path: impl AsRef<Path>) -> Result<()> {
    let mesh = mesh.into();
    mesh.check()?;
    write_file(path.as_ref(), |w| {
        write_header(w, &mesh, "ascii")?;
        for p in mesh.positions {
            writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
        }
        for face in mesh.faces() {
            write!(w, "{}", face.len())?;
            for v in face {
                write!(w, " {v}")?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

/// Writes a binary little-endian PLY with the same header: about a third of the ascii size for
/// large meshes, and read back bit-exactly.
pub fn write_ply_binary<'a>(mesh: impl Into<Polygons<'a>>, path: impl AsRef<Path>) -> Result<()> {
    let mesh = mesh.into();
    mesh.check()?;
    let short_counts = short_face_counts(&mesh);
    write_file(path.as_ref(), |w| {
        write_header(w, &mesh, "binary_little_endian")?;
        for p in mesh.positions {
            for c in [p.x, p.y, p.z] {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        for face in mesh.faces() {
            match short_counts {
                true => w.write_all(&[face.len() as u8])?,
                false => w.write_all(&(face.len() as u32).to_le_bytes())?,
            }
            for v in face {
                w.write_all(&v.to_le_bytes())?;
            }
        }
        Ok(())
    })
}

/// Whether every face size fits the `uchar` list count.
fn short_face_counts(mesh: &Polygons<'_>) -> bool {
    mesh.face_sizes.iter().all(|&s| s <= u8::MAX as u32)
}

fn write_header(w: &mut dyn Write, mesh: &Polygons<'_>, format: &str) -> std::io::Result<()> {
    let count_type = if short_face_counts(mesh) { "uchar" } else { "uint" };
    writeln!(w, "ply\nformat {format} 1.0\ncomment written by appg")?;
    writeln!(w, "element vertex {}", mesh.positions.len())?;
    writeln!(w, "property double x\nproperty double y\nproperty double z")?;
    writeln!(w, "element face {}", mesh.face_sizes.len())?;
    writeln!(w, "property list {count_type} uint vertex_indices\nend_header")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    const HEAD: &str = "ply\nformat FORMAT 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n\
                        property double z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n\
                        property int flags\nend_header\n";

    fn binary(big: bool) -> Vec<u8> {
        let fmt = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut d = HEAD.replace("FORMAT", fmt).into_bytes();
        let f32b = |x: f32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
        let f64b = |x: f64| if big { x.to_be_bytes() } else { x.to_le_bytes() };
        let i32b = |x: i32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
        for (x, y, z) in [(0.0, 0.0, 0.5), (1.0, 0.0, 0.5), (1.0, 1.0, 0.5), (0.0, 1.0, 0.5)] {
            d.extend(f32b(x));
            d.extend(f32b(y));
            d.extend(f64b(z));
            d.push(200);
        }
        for face in [[0, 1, 2], [0, 2, 3]] {
            d.push(3);
            face.iter().for_each(|&v| d.extend(i32b(v)));
            d.extend(i32b(-7));
        }
        d
    }

    #[test]
    fn binary_both_endians() {
        for big in [false, true] {
            let (p, i, s) = parse_ply(&binary(big), "b.ply").unwrap();
            assert_eq!(p[2].coords.as_slice(), &[1.0, 1.0, 0.5]);
            assert_eq!((i, s), (vec![0, 1, 2, 0, 2, 3], vec![3, 3]));
        }
    }

    #[test]
    fn ascii_with_quad_and_skipped_properties() {
        let text = HEAD.replace("FORMAT", "ascii").replace("face 2", "face 1")
            + "0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n4 0 1 2 3 9\n";
        let (p, i, s) = parse_ply(text.as_bytes(), "a.ply").unwrap();
        assert_eq!((p.len(), i, s), (4, vec![0, 1, 2, 3], vec![4]));
    }

    #[test]
    fn truncated_binary_names_the_byte() {
        let mut d = binary(false);
        let header_len = HEAD.replace("FORMAT", "binary_little_endian").len();
        d.truncate(header_len + 21 + 5);
        let e = parse_ply(&d, "b.ply").unwrap_err();
        assert_eq!(
            e,
            Error::Parse {
                path: "b.ply".into(),
                location: format!("byte {}", header_len + 26),
                message: "vertex 1: the file ends here".into()
            }
        );
    }
}
