//! CurveAdjust through the ABI: seams aligned and orientations agreeing along the printing order.

use super::args::{input, output, put_handle};
use super::error::{appg_error, guard};
use super::graph::appg_graph;
use super::layers::appg_layers;
use super::order::appg_order;
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::curve_adjust;

/// New layers with every curve's seam (`points[0]`) aligned to the curve beneath it and its
/// orientation agreeing, visiting curves in `order` (paper Algorithm 3). The input layers are
/// not changed. Fails with APPG_STATUS_TOPOLOGY when `order` is not a valid printing order.
///
/// Nullability: no argument but `err` may be NULL; `graph` and `order` must come from `layers`.
/// Ownership: on success `*out` is new layers the caller frees with `appg_layers_free`.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_adjust(
    layers: *const appg_layers,
    graph: *const appg_graph,
    order: *const appg_order,
    out: *mut *mut appg_layers,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let layers = input(layers, "layers")?;
        let graph = input(graph, "graph")?;
        let order = input(order, "order")?;
        belongs(
            graph.origin.layers,
            layers.origin.id,
            "the graph was built from other layers than these",
        )?;
        belongs(
            order.origin.graph,
            graph.origin.id,
            "the order was made on another graph than this one",
        )?;
        put_handle(
            out,
            appg_layers {
                layers: curve_adjust::adjust(&layers.layers, &graph.graph, &order.order)?,
                origin: Origin::on(&layers.origin)
                    .layers(layers.origin.id)
                    .graph(graph.origin.id)
                    .order(order.origin.id),
            },
        );
        Ok(())
    })
}
