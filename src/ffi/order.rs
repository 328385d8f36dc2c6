//! DFS through the ABI: printing orders (depth-first, layer-first, or edited by the host) and the
//! order validator.

use super::args::{fill, index, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard, Failure, FfiResult};
use super::graph::appg_graph;
use super::layers::appg_layers;
use super::mirror::codes;
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::dfs::{self, Order, OrderRules};
use crate::graph_gen::CurveGraph;
use crate::options::Vocabulary;
use crate::slicing::Layers;

/// A printing order of the curves, with its jumps. Immutable; shareable between threads.
pub struct appg_order {
    pub(crate) order: Order,
    pub(crate) origin: Origin,
}

/// The origin of an order on `graph`, which must be the graph of `layers`.
fn graph_of(graph: &appg_graph, layers: &appg_layers) -> FfiResult<Origin> {
    belongs(
        graph.origin.layers,
        layers.origin.id,
        "the graph was built from other layers than these",
    )?;
    Ok(Origin::on(&graph.origin)
        .layers(layers.origin.id)
        .graph(graph.origin.id))
}

/// Runs an order builder on checked handles.
unsafe fn build(
    graph: *const appg_graph,
    layers: *const appg_layers,
    out: *mut *mut appg_order,
    err: *mut *mut appg_error,
    order: impl FnOnce(&CurveGraph, &Layers) -> crate::Result<Order>,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let graph = input(graph, "graph")?;
        let layers = input(layers, "layers")?;
        let origin = graph_of(graph, layers)?;
        put_handle(
            out,
            appg_order {
                order: order(&graph.graph, &layers.layers)?,
                origin,
            },
        );
        Ok(())
    })
}

/// The depth-first printing order (paper Algorithm 2): each branch printed up as far as Criteria
/// 1 and 2 allow before jumping.
///
/// Nullability: no argument but `err` may be NULL; `graph` must come from `layers`. Ownership:
/// on success `*out` is new; free it with `appg_order_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_dfs(
    graph: *const appg_graph,
    layers: *const appg_layers,
    out: *mut *mut appg_order,
    err: *mut *mut appg_error,
) -> appg_status {
    build(graph, layers, out, err, dfs::dfs)
}

/// The layer-first printing order (every level before the next). As `appg_order_dfs`.
#[no_mangle]
pub unsafe extern "C" fn appg_order_lfs(
    graph: *const appg_graph,
    layers: *const appg_layers,
    out: *mut *mut appg_order,
    err: *mut *mut appg_error,
) -> appg_status {
    build(graph, layers, out, err, dfs::lfs)
}

/// An order from a host-given curve sequence (e.g. edited in Grasshopper); jumps and their travel
/// are measured, the order is not judged (see `appg_order_validate`).
///
/// Nullability: `curves` must hold `n_curves` indices. Ownership: on success `*out` is new; free
/// it with `appg_order_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_new(
    graph: *const appg_graph,
    layers: *const appg_layers,
    curves: *const u32,
    n_curves: usize,
    out: *mut *mut appg_order,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let graph = input(graph, "graph")?;
        let layers = input(layers, "layers")?;
        let curves = slice(curves, n_curves, "curves")?;
        let origin = graph_of(graph, layers)?;
        put_handle(
            out,
            appg_order {
                order: Order::new(&graph.graph, &layers.layers, curves.to_vec())?,
                origin,
            },
        );
        Ok(())
    })
}

/// `rules` of the order checks: every curve once, each after the curves beneath it (Criteria 2).
/// What curve adjustment, the lattice and the path require; DFS and LFS orders both pass.
pub const APPG_ORDER_RULES_PRINTABLE: u32 = 0;
/// `rules` of the order checks: printable, and a jump only where the curve just printed cannot
/// continue (Criteria 1 and 2: the paper's DFS; LFS fails it).
pub const APPG_ORDER_RULES_PAPER: u32 = 1;
codes!(OrderRules {
    APPG_ORDER_RULES_PRINTABLE => OrderRules::Printable,
    APPG_ORDER_RULES_PAPER => OrderRules::Paper,
});

fn rules_of(rules: u32) -> FfiResult<OrderRules> {
    OrderRules::from_code(rules).ok_or_else(|| {
        Failure::new(
            appg_status::InvalidArgument,
            format!(
                "rules {rules} is not a known {}: give one of {}",
                OrderRules::WHAT,
                OrderRules::listing()
            ),
        )
    })
}

/// Checks a printing order (`n_curves` curve indices) against the graph by `rules`
/// (`APPG_ORDER_RULES_*`; every stage given an order judges it as `APPG_ORDER_RULES_PRINTABLE`).
/// Returns APPG_STATUS_OK for a valid order, else APPG_STATUS_TOPOLOGY with a message naming the
/// position and curves at fault.
///
/// Nullability: `graph` must not be NULL; `curves` may be NULL only when `n_curves` is 0.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_validate(
    graph: *const appg_graph,
    curves: *const u32,
    n_curves: usize,
    rules: u32,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let graph = input(graph, "graph")?;
        let curves = slice(curves, n_curves, "curves")?;
        dfs::check(&graph.graph, curves, rules_of(rules)?).map_err(crate::Error::from)?;
        Ok(())
    })
}

/// The order that prints `branches` (`n_branches` branch indices of `appg_graph_branches`, the
/// order a designer edits) one after the other, each bottom-up; refused with
/// APPG_STATUS_TOPOLOGY when it is not valid by `rules`.
///
/// Nullability: no pointer but `err` may be NULL (`branches` when `n_branches` is 0). Ownership:
/// on success `*out` is new; free it with `appg_order_free`; on failure `*out` is NULL.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_from_branches(
    graph: *const appg_graph,
    layers: *const appg_layers,
    branches: *const u32,
    n_branches: usize,
    rules: u32,
    out: *mut *mut appg_order,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let graph = input(graph, "graph")?;
        let layers = input(layers, "layers")?;
        let branches = slice(branches, n_branches, "branches")?;
        let rules = rules_of(rules)?;
        let origin = graph_of(graph, layers)?;
        let curves = dfs::editing::from_branches(&graph.graph, branches, rules)?;
        put_handle(
            out,
            appg_order {
                order: Order::new(&graph.graph, &layers.layers, curves)?,
                origin,
            },
        );
        Ok(())
    })
}

/// The curves that may be printed right after `prefix` (`n_prefix` curves, a valid start of an
/// order) by `rules`, ascending, into `curves`; `*len` receives their count (0: the prefix is a
/// whole order). For a user interface that offers only valid choices.
///
/// Nullability: `prefix` may be NULL when `n_prefix` is 0; `curves` when `capacity` is 0.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_next(
    graph: *const appg_graph,
    prefix: *const u32,
    n_prefix: usize,
    rules: u32,
    curves: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(curves, capacity, len, "curves")?;
        let graph = input(graph, "graph")?;
        let prefix = slice(prefix, n_prefix, "prefix")?;
        fill(out, &dfs::editing::next_curves(&graph.graph, prefix, rules_of(rules)?)?)
    })
}

/// Frees an order. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_order_free(order: *mut appg_order) {
    free_handle(order)
}

/// The curves in printing order; `*len` receives the curve count. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_curves(
    order: *const appg_order,
    curves: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let curves_out = Buffer::new(curves, capacity, len, "curves")?;
        let order = input(order, "order")?;
        fill(curves_out, &order.order.curves)
    })
}

/// The positions `i` in the order where curve `i` does not follow curve `i - 1` along a graph
/// edge (the extruder travels); `*len` receives the jump count. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_jumps(
    order: *const appg_order,
    positions: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let positions_out = Buffer::new(positions, capacity, len, "positions")?;
        let order = input(order, "order")?;
        let jumps = order
            .order
            .jumps
            .iter()
            .map(|&j| index(j))
            .collect::<FfiResult<Vec<u32>>>()?;
        fill(positions_out, &jumps)
    })
}

/// The travel the jumps cost: the sum of centre-to-centre distances (mm). Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_jump_travel(
    order: *const appg_order,
    out: *mut f64,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let order = input(order, "order")?;
        out_out.write(order.order.jump_travel);
        Ok(())
    })
}
