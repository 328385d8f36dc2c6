//! The order validator: the first violation of the permutation, Criteria 2 or Criteria 1.
//!
//! "Valid" has one meaning per [`OrderRules`], the same in every stage that is given an order:
//! `Printable` (Criteria 2: every curve after the curves beneath it, so every layer is printed
//! on what is already there) is what curve adjustment, the lattice and the path need, and both
//! library orders (DFS and LFS) satisfy it; `Paper` adds Criteria 1 (jump only where the curve
//! just printed cannot continue), which the paper's DFS satisfies and LFS does not.

use crate::error::Error;
use crate::graph_gen::CurveGraph;
use crate::options::Vocabulary;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which rules an order is checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OrderRules {
    /// Every curve once, each after the curves beneath it (Criteria 2).
    #[default]
    Printable,
    /// Printable, and consecutive curves adjacent unless the curve just printed cannot continue
    /// (Criteria 1 and 2: the paper's DFS).
    Paper,
}

impl Vocabulary for OrderRules {
    const ALL: &'static [Self] = &[OrderRules::Printable, OrderRules::Paper];
    const WHAT: &'static str = "set of order rules";
}

/// Checks `order` against `rules`; the first violation.
pub fn check(graph: &CurveGraph, order: &[u32], rules: OrderRules) -> Result<(), OrderViolation> {
    match rules {
        OrderRules::Printable => check_common(graph, order).map(|_| ()),
        OrderRules::Paper => validate(graph, order),
    }
}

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
    /// Criteria 1: `curve` does not follow `previous` along an edge, though `previous` could have
    /// continued to `could_continue_to`.
    Disconnected {
        position: usize,
        previous: u32,
        curve: u32,
        could_continue_to: u32,
    },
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
                    "Criteria 1, position {position}: curve {curve} is not adjacent to curve {previous}, which could \
                     have continued to curve {could_continue_to}"
                )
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
                could_continue_to: u,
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
