//! CSV of path visits, one row per visit, with the KUKA angles of the tool frame for convenience.
//! Numbers are written in Rust's shortest round-trip form, so a reader gets the exact values.

use super::{check_visits, rotation, write_error};
use crate::error::Result;
use crate::path::Visit;
use std::io::Write;

/// The header row.
pub const HEADER: &str = "index,node,x,y,z,axis_x,axis_y,axis_z,a_deg,b_deg,c_deg,kind,extrude,speed_m_s,dwell_s";

/// Writes the CSV of `visits`.
pub fn write(visits: &[Visit], out: &mut dyn Write) -> Result<()> {
    check_visits(visits)?;
    let mut s = String::with_capacity(visits.len() * 120);
    s += HEADER;
    s.push('\n');
    for (i, v) in visits.iter().enumerate() {
        let [a, b, c] = rotation::krl_abc(&rotation::tool_frame(&v.tool_axis)?);
        let (p, t) = (v.position, v.tool_axis);
        s += &format!(
            "{i},{},{},{},{},{},{},{},{a},{b},{c},{},{},{},{}\n",
            v.node,
            p.x,
            p.y,
            p.z,
            t.x,
            t.y,
            t.z,
            v.kind.name(),
            u8::from(v.extrude),
            v.speed,
            v.dwell
        );
    }
    out.write_all(s.as_bytes()).map_err(write_error("CSV"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn rows_round_trip_exactly() {
        let v = visits();
        let mut buf = Vec::new();
        write(&v, &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        let mut lines = s.lines();
        assert_eq!(lines.next(), Some(HEADER));
        for (row, visit) in lines.zip(&v) {
            let cols: Vec<&str> = row.split(',').collect();
            assert_eq!(cols.len(), HEADER.split(',').count());
            let num = |i: usize| cols[i].parse::<f64>().unwrap();
            assert_eq!(
                [num(2), num(3), num(4)],
                [visit.position.x, visit.position.y, visit.position.z]
            );
            assert_eq!(num(13), visit.speed);
            assert_eq!(cols[11], visit.kind.name());
        }
    }
}
