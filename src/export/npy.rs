//! NumPy `.npy` (format version 1.0) for one-dimensional `f64` arrays: the companion files that
//! keep per-vertex data out of `result.json` (`numpy.load("field.npy")` reads them, and so does
//! [`read`]). Little-endian `<f8`, C order, the header padded to a multiple of 64 bytes.

use crate::error::{Error, Result};
use std::io::Write;

const MAGIC: &[u8] = b"\x93NUMPY\x01\x00";

/// The header dictionary of an array of `n` values.
fn header(n: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({n},), }}");
    // Magic (8) + header length (2) + dictionary + padding + newline: a multiple of 64.
    let unpadded = MAGIC.len() + 2 + dict.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    let mut text = dict.into_bytes();
    text.resize(text.len() + pad, b' ');
    text.push(b'\n');
    text
}

/// Writes `values` as a `.npy` file; `what` names it in messages.
pub fn write(values: &[f64], what: &str, out: &mut dyn Write) -> Result<()> {
    let text = header(values.len());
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

/// Reads a `.npy` file that [`write`] wrote (a one-dimensional `<f8` array).
pub fn read(bytes: &[u8]) -> Result<Vec<f64>> {
    let bad = |why: &str| Error::InvalidArgument(format!("not a one-dimensional <f8 .npy file: {why}"));
    let rest = bytes.strip_prefix(MAGIC).ok_or_else(|| bad("no NUMPY 1.0 magic"))?;
    let (len, rest) = rest.split_first_chunk::<2>().ok_or_else(|| bad("no header length"))?;
    let len = u16::from_le_bytes(*len) as usize;
    let (text, data) = rest
        .split_at_checked(len)
        .ok_or_else(|| bad("the header is cut short"))?;
    let text = std::str::from_utf8(text).map_err(|_| bad("the header is not text"))?;
    if !text.contains("'descr': '<f8'") || !text.contains("'fortran_order': False") {
        return Err(bad(text.trim()));
    }
    let n: usize = text
        .split_once("'shape': (")
        .and_then(|(_, s)| s.split_once(",)"))
        .and_then(|(n, _)| n.trim().parse().ok())
        .ok_or_else(|| bad("no one-dimensional shape"))?;
    if data.len() != 8 * n {
        return Err(bad(&format!("{} data bytes for {n} values", data.len())));
    }
    Ok(data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect())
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
}
