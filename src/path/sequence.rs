//! Sequence: the lattice's struts, already in DFS branch order, as node visits; a travel is inserted
//! wherever a strut does not start where the previous one ended (only at jumps of the layer order).

use super::tool_orientation::blend;
use super::{PathOptions, Visit};
use crate::lattice::{Lattice, StrutKind};
use nalgebra::Vector3;

/// The visits and, for each, the strut its move prints (`None` for travels).
pub fn sequence(lattice: &Lattice, axes: &[Vector3<f64>], options: &PathOptions) -> (Vec<Visit>, Vec<Option<u32>>) {
    let struts = &lattice.struts;
    let mut visits = Vec::with_capacity(struts.len() + 16);
    let mut visit_strut = Vec::with_capacity(struts.len() + 16);
    let (mut run_start, mut run_end) = (0, 0);
    for (i, s) in struts.iter().enumerate() {
        // The walk of one layer blends from the axis of the layer it starts on (the one beneath; at
        // a merge, the top it starts from) to its own.
        if i == run_end {
            run_start = i;
            run_end = i + struts[i..].iter().take_while(|t| t.curve == s.curve).count();
        }
        let own = axes[s.curve as usize];
        let from = axes[lattice.nodes[struts[run_start].a as usize].curve as usize];
        let t = |k: usize| (k - run_start) as f64 / (run_end - run_start) as f64;
        if i == 0 || struts[i - 1].b != s.a {
            visits.push(visit(
                lattice,
                s.a,
                blend(&from, &own, t(i)),
                StrutKind::Travel,
                options,
            ));
            visit_strut.push(None);
        }
        visits.push(visit(lattice, s.b, blend(&from, &own, t(i + 1)), s.kind, options));
        visit_strut.push(Some(i as u32));
    }
    (visits, visit_strut)
}

fn visit(lattice: &Lattice, node: u32, tool_axis: Vector3<f64>, kind: StrutKind, options: &PathOptions) -> Visit {
    let extrude = kind != StrutKind::Travel;
    Visit {
        node,
        position: lattice.nodes[node as usize].position,
        tool_axis,
        kind,
        extrude,
        speed: if extrude { options.speed } else { options.travel_speed() },
        dwell: if extrude { options.dwell } else { 0.0 },
    }
}
