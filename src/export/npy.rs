//! NumPy `.npy` (format version 1.0) for `f64` vectors and tables: the companion files that keep
//! per-vertex and per-curve-point data out of `result.json` (`numpy.load("field.npy")` reads them,
//! and so do [`read`] and [`read_rows`]). Little-endian `<f8`, C order (a table row by row), the
//! header padded to a multiple of 64 bytes.

use crate::error::{Error, Result};
use std::io::Write;

const MAGIC: &[u8] = b"\x93NUMPY\x01\x00";

/// The header dictionary of an array of `shape` (a Python tuple: `(n,)` or `(rows, columns)`).
fn header(shape: &str) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (8) + header length (2) + dictionary + padding + newline: a multiple of 64.
    let unpadded = MAGIC.len() + 2 + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let mut text = dict.into_bytes();
    text.resize(text.len() + pad, b' ');
    text.push(b'\n');
    text
}

/// Writes `values` as a one-dimensional `.npy` file; `what` names it in messages.
pub fn write(values: &[f64], what: &str, out: &mut dyn Write) -> Result<()> {
    write_shaped(values, &format!("({},)", values.len()), what, out)
}

/// Writes `values`, `columns` to a row, as a two-dimensional `.npy` file.
pub fn write_rows(values: &[f64], columns: usize, what: &str, out: &mut dyn Write) -> Result<()> {
    if columns == 0 || values.len() % columns != 0 {
        return Err(Error::InvalidArgument(format!(
            "{what}: {} values do not make rows of {columns}",
            values.len()
        )));
    }
    write_shaped(values, &format!("({}, {columns})", values.len() / columns), what, out)
}

fn write_shaped(values: &[f64], shape: &str, what: &str, out: &mut dyn Write) -> Result<()> {
    let text = header(shape);
    let len = u16::try_from(text.len())
        .map_err(|_| Error::InvalidArgument(format!("{what}: the .npy header is too long")))?;
    let mut bytes = Vec::with_capacity(MAGIC.len() + 2 + text.len() + 8 * values.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&len.to_le_bytes());
    bytes.extend_from_slice(&text);
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    out.write_all(&bytes).map_err(super::write_error(what))
}

/// Reads a one-dimensional `<f8` `.npy` file, as [`write`] writes it.
pub fn read(bytes: &[u8]) -> Result<Vec<f64>> {
    match read_shaped(bytes)? {
        (values, shape) if shape.len() == 1 => Ok(values),
        (_, shape) => Err(not_npy(&format!("shape {shape:?}, not one-dimensional"))),
    }
}

/// Reads a two-dimensional `<f8` `.npy` file, as [`write_rows`] writes it: the values row by row
/// and the number of columns.
pub fn read_rows(bytes: &[u8]) -> Result<(Vec<f64>, usize)> {
    match read_shaped(bytes)? {
        (values, shape) if shape.len() == 2 => Ok((values, shape[1])),
        (_, shape) => Err(not_npy(&format!("shape {shape:?}, not two-dimensional"))),
    }
}

fn not_npy(why: &str) -> Error {
    Error::InvalidArgument(format!("not a C-order <f8 .npy file: {why}"))
}

fn read_shaped(bytes: &[u8]) -> Result<(Vec<f64>, Vec<usize>)> {
    let rest = bytes.strip_prefix(MAGIC).ok_or_else(|| not_npy("no NUMPY 1.0 magic"))?;
    let (len, rest) = rest
        .split_first_chunk::<2>()
        .ok_or_else(|| not_npy("no header length"))?;
    let len = u16::from_le_bytes(*len) as usize;
    let (text, data) = rest
        .split_at_checked(len)
        .ok_or_else(|| not_npy("the header is cut short"))?;
    let text = std::str::from_utf8(text).map_err(|_| not_npy("the header is not text"))?;
    if !text.contains("'descr': '<f8'") || !text.contains("'fortran_order': False") {
        return Err(not_npy(text.trim()));
    }
    let shape: Vec<usize> = text
        .split_once("'shape': (")
        .and_then(|(_, s)| s.split_once(')'))
        .map(|(dims, _)| dims.split(',').map(str::trim).filter(|d| !d.is_empty()))
        .ok_or_else(|| not_npy("no shape"))?
        .map(|d| d.parse().map_err(|_| not_npy(&format!("shape entry {d:?}"))))
        .collect::<Result<_>>()?;
    let n = shape
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .ok_or_else(|| not_npy("the shape overflows"))?;
    if shape.is_empty() || data.len() != 8 * n {
        return Err(not_npy(&format!("{} data bytes for shape {shape:?}", data.len())));
    }
    Ok((
        data.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect(),
        shape,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrays_round_trip_with_an_aligned_header() {
        for values in [vec![], vec![1.5], vec![0.0, -2.25, f64::MAX, 1e-300, 3.0]] {
            let mut bytes = Vec::new();
            write(&values, "test", &mut bytes).unwrap();
            let header = 10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            assert_eq!(header % 64, 0, "numpy aligns the data");
            assert_eq!(bytes[header - 1], b'\n');
            assert_eq!(read(&bytes).unwrap(), values);
        }
        let mut bytes = Vec::new();
        write(&[1.0, 2.0], "test", &mut bytes).unwrap();
        assert!(read(&bytes[..bytes.len() - 1]).is_err(), "a cut file");
        assert!(read(b"\x93NUMPY\x02\x00").is_err(), "another version");
    }

    #[test]
    fn tables_round_trip_row_by_row() {
        let values = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let mut bytes = Vec::new();
        write_rows(&values, 3, "test", &mut bytes).unwrap();
        assert!(String::from_utf8_lossy(&bytes).contains("'shape': (2, 3)"));
        assert_eq!(read_rows(&bytes).unwrap(), (values.to_vec(), 3));
        assert!(read(&bytes).is_err(), "a table is not a vector");
        assert!(write_rows(&values, 4, "test", &mut Vec::new()).is_err());
        assert!(write_rows(&values, 0, "test", &mut Vec::new()).is_err());
        let mut vector = Vec::new();
        write(&values, "test", &mut vector).unwrap();
        assert!(read_rows(&vector).is_err(), "a vector is not a table");
    }
}
