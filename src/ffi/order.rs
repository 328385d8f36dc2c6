//! DFS through the ABI: printing orders (depth-first, layer-first, or edited by the host) and the
//! order validator.

use super::args::{fill, index, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard, FfiResult};
use super::graph::appg_graph;
use super::layers::appg_layers;
use super::status::appg_status;
use crate::dfs::{self, Order};
use crate::graph_gen::CurveGraph;
use crate::slicing::Layers;

/// A printing order of the curves, with its jumps. Immutable; shareable between threads.
pub struct appg_order {
    pub(crate) order: Order,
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
        let graph = input(graph, "graph")?;
        let layers = input(layers, "layers")?;
        let out = output(out, "out")?;
        put_handle(
            out,
            appg_order {
                order: order(&graph.graph, &layers.layers)?,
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
        let graph = input(graph, "graph")?;
        let layers = input(layers, "layers")?;
        let curves = slice(curves, n_curves, "curves")?;
        let out = output(out, "out")?;
        put_handle(
            out,
            appg_order {
                order: Order::new(&graph.graph, &layers.layers, curves.to_vec())?,
            },
        );
        Ok(())
    })
}

/// Checks a printing order (`n_curves` curve indices) against the graph: every curve once,
/// Criteria 2 (a curve after the curves beneath it) and Criteria 1 (jump only where the curve
/// just printed cannot continue). Returns APPG_STATUS_OK for a valid order, else
/// APPG_STATUS_TOPOLOGY with a message naming the position and curves at fault.
///
/// Nullability: `graph` must not be NULL; `curves` may be NULL only when `n_curves` is 0.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_order_validate(
    graph: *const appg_graph,
    curves: *const u32,
    n_curves: usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let graph = input(graph, "graph")?;
        let curves = slice(curves, n_curves, "curves")?;
        dfs::validate(&graph.graph, curves).map_err(crate::Error::from)?;
        Ok(())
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
        let order = input(order, "order")?;
        fill(Buffer::new(curves, capacity, len, "curves")?, &order.order.curves)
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
        let order = input(order, "order")?;
        let jumps = order
            .order
            .jumps
            .iter()
            .map(|&j| index(j))
            .collect::<FfiResult<Vec<u32>>>()?;
        fill(Buffer::new(positions, capacity, len, "positions")?, &jumps)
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
        let order = input(order, "order")?;
        output(out, "out")?.write(order.order.jump_travel);
        Ok(())
    })
}
