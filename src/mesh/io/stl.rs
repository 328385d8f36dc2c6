//! STL, ascii and binary. STL stores each triangle's corners separately: corners with the
//! exact same coordinates are welded into one vertex (no tolerance, so nothing is moved).

use super::text::{parse_f64, shown, Tokens};
use super::{finite_point, parse_error, read_file, write_file, Location, PolygonSoup, Polygons};
use crate::error::Result;
use nalgebra::Point3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::Path;

const HEADER: usize = 80;
const RECORD: usize = 50;

/// Reads an STL file (ascii or binary) as polygon soup of triangles.
pub fn read_stl(path: impl AsRef<Path>) -> Result<PolygonSoup> {
    let path = path.as_ref();
    parse_stl(&read_file(path)?, &path.display().to_string())
}

/// Parses STL data; `path` names the source in errors.
///
/// A file is ascii when it starts with "solid" and holds no NUL byte, unless its size matches
/// the triangle count of a binary header (binary headers may start with "solid" too).
pub fn parse_stl(data: &[u8], path: &str) -> Result<PolygonSoup> {
    let binary_size = binary_count(data).map(|n| HEADER + 4 + RECORD * n as usize);
    let looks_ascii = data.trim_ascii_start().starts_with(b"solid") && !data.contains(&0);
    if binary_size == Some(data.len()) || !looks_ascii {
        parse_binary(data, path)
    } else {
        parse_ascii(data, path)
    }
}

fn binary_count(data: &[u8]) -> Option<u32> {
    let bytes = data.get(HEADER..HEADER + 4)?;
    Some(u32::from_le_bytes(bytes.try_into().ok()?))
}

fn parse_binary(data: &[u8], path: &str) -> Result<PolygonSoup> {
    let n = binary_count(data).ok_or_else(|| {
        parse_error(
            path,
            Location::Byte(data.len()),
            "the file ends inside the 84-byte binary STL header",
        )
    })? as usize;
    let mut weld = Welder::default();
    // Sized by what the file holds, not by what its header claims.
    let available = (data.len() - HEADER - 4) / RECORD;
    let mut indices = Vec::with_capacity(3 * n.min(available));
    for t in 0..n {
        let start = HEADER + 4 + RECORD * t;
        let record = data.get(start..start + RECORD).ok_or_else(|| {
            parse_error(
                path,
                Location::Byte(data.len()),
                format!("the file ends inside triangle {t}; its header announces {n} triangles"),
            )
        })?;
        for corner in 0..3 {
            let offset = 12 + 12 * corner;
            let xyz = [0, 1, 2].map(|k| {
                let b = &record[offset + 4 * k..offset + 4 * k + 4];
                f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
            });
            indices.push(weld.add(path, Location::Byte(start + offset), xyz)?);
        }
    }
    let sizes = vec![3; n];
    Ok((weld.positions, indices, sizes))
}

fn parse_ascii(data: &[u8], path: &str) -> Result<PolygonSoup> {
    let mut t = Tokens::new(data, 1);
    let mut weld = Welder::default();
    let mut indices = Vec::new();
    let expect = |t: &mut Tokens, word: &[u8]| -> Result<()> {
        match t.next() {
            Some(w) if w == word => Ok(()),
            got => Err(parse_error(
                path,
                Location::Line(t.line()),
                format!(
                    "expected '{}', found {}",
                    shown(word),
                    got.map_or("the end of the file".into(), |w| format!("'{}'", shown(w)))
                ),
            )),
        }
    };
    let number = |t: &mut Tokens, what: &str| -> Result<f64> {
        let w = t.next();
        w.and_then(parse_f64).ok_or_else(|| {
            parse_error(
                path,
                Location::Line(t.line()),
                format!(
                    "{what}: expected a number, found {}",
                    w.map_or("the end of the file".into(), |w| format!("'{}'", shown(w)))
                ),
            )
        })
    };
    // The solid's name runs to the end of its line.
    expect(&mut t, b"solid")?;
    t.skip_line();
    loop {
        match t.next() {
            Some(b"facet") => {}
            Some(b"endsolid") => {
                t.skip_line();
                match t.next() {
                    None => break,
                    Some(b"solid") => {
                        t.skip_line();
                        continue;
                    }
                    Some(w) => {
                        return Err(parse_error(
                            path,
                            Location::Line(t.line()),
                            format!(
                                "expected 'solid' or the end of the file after 'endsolid', found '{}'",
                                shown(w)
                            ),
                        ))
                    }
                }
            }
            got => {
                return Err(parse_error(
                    path,
                    Location::Line(t.line()),
                    format!(
                        "expected 'facet' or 'endsolid', found {}",
                        got.map_or("the end of the file".into(), |w| format!("'{}'", shown(w)))
                    ),
                ))
            }
        }
        let f = indices.len() / 3;
        expect(&mut t, b"normal")?;
        for _ in 0..3 {
            number(&mut t, &format!("facet {f} normal"))?;
        }
        expect(&mut t, b"outer")?;
        expect(&mut t, b"loop")?;
        for _ in 0..3 {
            expect(&mut t, b"vertex")?;
            let line = t.line();
            let mut xyz = [0.0; 3];
            for c in &mut xyz {
                *c = number(&mut t, &format!("facet {f} vertex"))?;
            }
            indices.push(weld.add(path, Location::Line(line), xyz)?);
        }
        expect(&mut t, b"endloop")?;
        expect(&mut t, b"endfacet")?;
    }
    let sizes = vec![3; indices.len() / 3];
    Ok((weld.positions, indices, sizes))
}

/// Merges corners with bit-identical coordinates (after turning -0.0 into 0.0).
#[derive(Default)]
struct Welder {
    positions: Vec<Point3<f64>>,
    index: HashMap<[u64; 3], u32, BuildHasherDefault<CoordinateHasher>>,
}

/// A fast hash of coordinate bits (the keys come from the file, not from an adversary who could
/// slow the table down, and a slow table only costs time): multiply-rotate per word, then
/// MurmurHash3's finaliser, which spreads the many zero low bits of f32 coordinates widened to f64.
#[derive(Default)]
struct CoordinateHasher(u64);

impl Hasher for CoordinateHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(23) ^ x).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }

    fn finish(&self) -> u64 {
        let mut h = self.0;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        h ^ (h >> 33)
    }
}

impl Welder {
    fn add(&mut self, path: &str, at: Location, xyz: [f64; 3]) -> Result<u32> {
        let p = finite_point(path, at, self.positions.len(), xyz)?;
        let key = xyz.map(|c| (c + 0.0).to_bits());
        let next = self.positions.len() as u32;
        let v = *self.index.entry(key).or_insert(next);
        if v == next {
            self.positions.push(p);
        }
        Ok(v)
    }
}

/// Writes a binary STL (coordinates as f32, as the format stores them); polygons are split
/// into triangles, the mesh's own triangulation when given a [`crate::Mesh`].
pub fn write_stl<'a>(mesh: impl Into<Polygons<'a>>, path: impl AsRef<Path>) -> Result<()> {
    let mesh = mesh.into();
    mesh.check()?;
    let triangles = mesh.triangles();
    let count = u32::try_from(triangles.len()).map_err(|_| {
        crate::error::Error::InvalidArgument(format!(
            "{} triangles do not fit a binary STL (at most 2^32 - 1)",
            triangles.len()
        ))
    })?;
    write_file(path.as_ref(), |w| {
        let mut header = [b' '; HEADER];
        header[..10].copy_from_slice(b"appg mesh ");
        w.write_all(&header)?;
        w.write_all(&count.to_le_bytes())?;
        for tri in triangles.iter() {
            let [a, b, c] = tri.map(|v| mesh.positions[v as usize]);
            let n = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_default();
            for p in [n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z] {
                w.write_all(&(p as f32).to_le_bytes())?;
            }
            w.write_all(&[0, 0])?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    const ASCII: &str = "solid two triangles\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   \
        vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   \
        vertex 1 0 0\n   vertex 1 1 0\n   vertex -0.0 1 0\n  endloop\n endfacet\nendsolid two triangles\n";

    #[test]
    fn ascii_corners_are_welded() {
        let (p, i, s) = parse_stl(ASCII.as_bytes(), "t.stl").unwrap();
        assert_eq!(p.len(), 4, "-0.0 and 0.0 weld too");
        assert_eq!(i, vec![0, 1, 2, 1, 3, 2]);
        assert_eq!(s, vec![3, 3]);
    }

    #[test]
    fn ascii_error_names_the_line() {
        let bad = ASCII.replace("vertex 1 1 0", "vertex 1 one 0");
        let e = parse_stl(bad.as_bytes(), "t.stl").unwrap_err();
        assert_eq!(
            e,
            Error::Parse {
                path: "t.stl".into(),
                location: "line 12".into(),
                message: "facet 1 vertex: expected a number, found 'one'".into()
            }
        );
    }

    #[test]
    fn binary_starting_with_solid_is_read_as_binary() {
        let mut data = b"solid but binary".to_vec();
        data.resize(HEADER, b' ');
        data.extend(1u32.to_le_bytes());
        for c in [0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            data.extend(c.to_le_bytes());
        }
        data.extend([0, 0]);
        let (p, i, _) = parse_stl(&data, "b.stl").unwrap();
        assert_eq!((p.len(), i), (3, vec![0, 1, 2]));
        data.truncate(100);
        let e = parse_stl(&data, "b.stl").unwrap_err();
        assert!(
            matches!(e, Error::Parse { ref location, .. } if location == "byte 100"),
            "{e:?}"
        );
    }
}
