//! The order validator: the first violation of the permutation, Criteria 2 or Criteria 1.

use crate::error::Error;
use crate::graph_gen::CurveGraph;
use serde::Serialize;
use std::fmt;

/// Why an order is not a valid printing order; positions index the order.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrderViolation {
    /// The order does not list as many curves as the graph has.
    WrongLength { expected: usize, got: usize },
    /// A curve index the graph does not have.
    OutOfRange { position: usize, curve: u32 },
    /// A curve listed a second time.
    Repeated { position: usize, curve: u32, first: usize },
    /// Criteria 2: `curve` comes before its lower neighbour `lower`.
    Unsupported { position: usize, curve: u32, lower: u32 },
    /// Criteria 1: `curve` does not follow `previous` along an edge, and the jump is not allowed:
    /// `previous` could have continued to `could_continue_to` (strict rule), or the jump is not
    /// flagged (`could_continue_to` is `None`).
    Disconnected {
        position: usize,
        previous: u32,
        curve: u32,
        could_continue_to: Option<u32>,
    },
    /// A flagged jump position outside `1..len`.
    BadJumpFlag { flag: usize, len: usize },
    /// The graph itself is inconsistent (neighbour lists of the wrong size or out of range).
    InvalidGraph(String),
}

impl fmt::Display for OrderViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OrderViolation::WrongLength { expected, got } => {
                write!(f, "the order lists {got} curves, the graph has {expected}")
            }
            OrderViolation::OutOfRange { position, curve } => {
                write!(f, "position {position}: curve {curve} does not exist")
            }
            OrderViolation::Repeated { position, curve, first } => {
                write!(
                    f,
                    "position {position}: curve {curve} was already printed at position {first}"
                )
            }
            OrderViolation::Unsupported { position, curve, lower } => write!(
                f,
                "Criteria 2, position {position}: curve {curve} is printed before curve {lower} beneath it"
            ),
            OrderViolation::Disconnected {
                position,
                previous,
                curve,
                could_continue_to,
            } => {
                write!(
                    f,
                    "Criteria 1, position {position}: curve {curve} is not adjacent to curve {previous}"
                )?;
                match could_continue_to {
                    Some(u) => write!(f, ", which could have continued to curve {u}"),
                    None => write!(f, " and the jump is not flagged"),
                }
            }
            OrderViolation::BadJumpFlag { flag, len } => {
                write!(f, "flagged jump at position {flag} is outside 1..{len}")
            }
            OrderViolation::InvalidGraph(m) => write!(f, "inconsistent graph: {m}"),
        }
    }
}

impl std::error::Error for OrderViolation {}

impl From<OrderViolation> for Error {
    fn from(v: OrderViolation) -> Error {
        Error::Topology(format!("invalid printing order: {v}"))
    }
}

/// Checks `order` against both criteria; jumps only where the curve just printed cannot continue.
pub fn validate(graph: &CurveGraph, order: &[u32]) -> Result<(), OrderViolation> {
    let position = check_common(graph, order)?;
    for i in 1..order.len() {
        let (a, b) = (order[i - 1], order[i]);
        if graph.is_adjacent(a, b) {
            continue;
        }
        // Could `a` have continued upward at this moment?
        let ready_now =
            |u: u32| position[u as usize] >= i && graph.lower[u as usize].iter().all(|&l| position[l as usize] < i);
        if let Some(&u) = graph.upper[a as usize].iter().find(|&&u| ready_now(u)) {
            return Err(OrderViolation::Disconnected {
                position: i,
                previous: a,
                curve: b,
                could_continue_to: Some(u),
            });
        }
    }
    Ok(())
}

/// Checks `order` against both criteria; jumps allowed exactly at the positions in `jumps`.
pub fn validate_flagged(graph: &CurveGraph, order: &[u32], jumps: &[usize]) -> Result<(), OrderViolation> {
    check_common(graph, order)?;
    let mut flagged = vec![false; order.len()];
    for &j in jumps {
        if j == 0 || j >= order.len() {
            return Err(OrderViolation::BadJumpFlag {
                flag: j,
                len: order.len(),
            });
        }
        flagged[j] = true;
    }
    for i in 1..order.len() {
        let (a, b) = (order[i - 1], order[i]);
        if !flagged[i] && !graph.is_adjacent(a, b) {
            return Err(OrderViolation::Disconnected {
                position: i,
                previous: a,
                curve: b,
                could_continue_to: None,
            });
        }
    }
    Ok(())
}

/// Permutation and Criteria 2; returns each curve's position.
fn check_common(graph: &CurveGraph, order: &[u32]) -> Result<Vec<usize>, OrderViolation> {
    let n = graph.n_curves;
    if graph.lower.len() != n || graph.upper.len() != n {
        return Err(OrderViolation::InvalidGraph(format!(
            "neighbour lists cover {} / {} curves, not {n}",
            graph.lower.len(),
            graph.upper.len()
        )));
    }
    if let Some(&c) = graph
        .lower
        .iter()
        .chain(&graph.upper)
        .flatten()
        .find(|&&c| c as usize >= n)
    {
        return Err(OrderViolation::InvalidGraph(format!(
            "a neighbour list names curve {c} of {n}"
        )));
    }
    if order.len() != n {
        return Err(OrderViolation::WrongLength {
            expected: n,
            got: order.len(),
        });
    }
    let mut position = vec![usize::MAX; n];
    for (i, &c) in order.iter().enumerate() {
        let slot = position
            .get_mut(c as usize)
            .ok_or(OrderViolation::OutOfRange { position: i, curve: c })?;
        if *slot != usize::MAX {
            return Err(OrderViolation::Repeated {
                position: i,
                curve: c,
                first: *slot,
            });
        }
        *slot = i;
    }
    for (i, &c) in order.iter().enumerate() {
        if let Some(&l) = graph.lower[c as usize].iter().find(|&&l| position[l as usize] > i) {
            return Err(OrderViolation::Unsupported {
                position: i,
                curve: c,
                lower: l,
            });
        }
    }
    Ok(position)
}
