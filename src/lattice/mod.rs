//! Lattice: nodes and woven struts over the adjusted, ordered layers (paper 2.2, 3.5, Figs. 8-9).
//!
//! Every node carries its hierarchy path `{branch; layer; k}` (the paper's N = {n_ijk}) and whether
//! it is internal (on the curve) or external (offset outward). Struts are stored directed and in
//! printing order, so [`crate::path::Path`] only adds travels, tool axes and speeds.

pub mod articulation;
pub mod crotch_repair;
pub mod node_division;
pub mod offset;
pub mod strut_kind;
pub mod weaving;

#[cfg(test)]
pub(crate) mod synthetic;

pub use articulation::{ChildBase, RingPositions};
pub use offset::OffsetMode;
pub use strut_kind::StrutKind;
pub use weaving::{Beneath, Strut};

use crate::dfs::{self, Order, OrderRules};
use crate::error::{invalid_arg, require_positive, Error, Result};
use crate::graph_gen::CurveGraph;
use crate::mesh::Mesh;
use crate::monitor::Monitor;
use crate::options::Vocabulary;
use crate::slicing::{Curve, Layers};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// The order in which the weave takes one node from each of two node lists (paper Fig. 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WeavePattern {
    /// The paper's {0;1}.
    #[default]
    ZeroOne,
    /// {1;0}: the zigzags lean the other way (columns walked against the curve orientation).
    OneZero,
}

impl Vocabulary for WeavePattern {
    const ALL: &'static [Self] = &[WeavePattern::ZeroOne, WeavePattern::OneZero];
    const WHAT: &'static str = "weave pattern";
}

/// How many of Fig. 8's strut types the weave lays on each layer step: the choice between stiffness
/// and robot time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WeaveDensity {
    /// All four types on every layer step, about 4.4 struts per node: the stiffest, and the
    /// default because every node hangs on three or more struts while the part grows.
    #[default]
    Full,
    /// The full walk without each column's loop E_U -> I_L -> I_U -> E_U (the inclined strut, the
    /// internal vertical and the zigzag across the column): 2.94 struts per node, still all four
    /// types. On the 700 mm two-branch prototype at the paper's parameters: 84.0 mm of path per
    /// node, Time_unit 100 s against the full weave's 152 s, and it stands (`--structure`: worst
    /// state 0.17 mm against the full weave's 0.10 mm and the 1.5 mm tolerance).
    Braced,
    /// Per column a vertical strut up from the layer below (c), the horizontal zigzag across the
    /// column (a) and a vertical zigzag down the other side to the next column (c), the sides
    /// alternating; past a node-count increase the zigzag runs on over the columns without a rung.
    /// 1.5 struts per node, still one walk per layer step without travels. On the
    /// 700 mm two-branch prototype at the paper's parameters it makes 40.8 mm of path per node
    /// against the paper's 40.6 (106,739 mm / 2628 nodes), a third of the full weave's print time
    /// (`appg demo`); the path is as printable as the full weave's. It is not stiff: 1.5 struts
    /// per node is half the 3 a rigid space truss needs (Maxwell's rule), so the part stands on
    /// the struts' bending. `appg run --structure` on that prototype: worst state 5.9 mm against
    /// the 1.5 mm tolerance, where the full weave's is 0.10 mm.
    Sparse,
}

impl Vocabulary for WeaveDensity {
    const ALL: &'static [Self] = &[WeaveDensity::Full, WeaveDensity::Braced, WeaveDensity::Sparse];
    const WHAT: &'static str = "weave density";
}

/// Options of the lattice (in JSON, fields missing take their defaults). The lattice owns the
/// strut facts: the path, its printability report, the exports and the later checks read the
/// strut range and diameter from the lattice they are given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LatticeOptions {
    /// Target arc length between consecutive nodes of a layer (mm). Node counts change only
    /// gradually within a branch and add up at joints, so actual spacings vary around this target.
    pub node_interval: f64,
    /// Printable distance of the external nodes from the internal ones (mm); the paper uses 30.
    pub offset: f64,
    pub offset_mode: OffsetMode,
    pub weave_pattern: WeavePattern,
    pub density: WeaveDensity,
    /// Printable strut length range (mm; the paper's tool prints 10 to 80): node counts keep the
    /// ring spacing at least `strut_min` and the external spacing at most `EXT_SPACING_SHARE *
    /// strut_max`, so that ring struts and the zigzag diagonals over them stay printable; the
    /// path's printability report checks every strut against it.
    pub strut_min: f64,
    pub strut_max: f64,
    /// Diameter of an extruded strut (mm): the G-code's flow reads it (and the checks of the
    /// printed struts will). 2 mm lies between FrameFab's 1.5 mm PLA struts (its strut radius
    /// 0.75 mm, shared/reference/robot-cell.md) and the 3 mm Choreo prints with.
    pub strut_diameter: f64,
}

impl LatticeOptions {
    /// Share of `strut_max` left to the external ring spacing: the diagonal over it also climbs one
    /// layer (up to 0.6 of `strut_max`), and sqrt(0.8^2 + 0.6^2) = 1.
    pub const EXT_SPACING_SHARE: f64 = 0.8;
    /// Layer interval (mm) of the paper's experiment as `appg demo` runs it: with the default node
    /// interval the 700 mm two-branch prototype gets 2622 nodes against the paper's 2628, on 34
    /// levels (47 curves; the paper reports 31 layers without saying what it counts).
    pub const PAPER_LAYER_INTERVAL: f64 = 22.0;
    /// More nodes than this is refused as absurd parameters: a million nodes is about 4 million
    /// struts, some fifty days of printing at the paper's speed, and gigabytes of path.
    pub const MAX_NODES: usize = 1_000_000;

    /// Refuses values no lattice could be built with, naming the field.
    pub fn validate(&self) -> Result<()> {
        require_positive("node_interval", self.node_interval)?;
        require_positive("offset", self.offset)?;
        require_positive("strut_min", self.strut_min)?;
        require_positive("strut_max", self.strut_max)?;
        require_positive("strut_diameter", self.strut_diameter)?;
        if self.strut_min >= self.strut_max {
            return invalid_arg!(
                "strut_min {} mm must be below strut_max {} mm",
                self.strut_min,
                self.strut_max
            );
        }
        if self.strut_diameter >= self.strut_min {
            return invalid_arg!(
                "strut_diameter {} mm must be below strut_min {} mm: a strut is longer than it is thick",
                self.strut_diameter,
                self.strut_min
            );
        }
        Ok(())
    }
}

impl Default for LatticeOptions {
    fn default() -> Self {
        LatticeOptions {
            node_interval: 15.0,
            offset: 30.0,
            offset_mode: OffsetMode::CentreVector,
            weave_pattern: WeavePattern::ZeroOne,
            density: WeaveDensity::Full,
            strut_min: 10.0,
            strut_max: 80.0,
            strut_diameter: 2.0,
        }
    }
}

/// A lattice node `n_ijk`.
#[derive(Debug, Clone, Serialize)]
pub struct Node {
    pub position: Point3<f64>,
    /// `{branch; layer; k}`: DataTree path of its curve plus its index on the curve.
    pub path: [u32; 3],
    pub external: bool,
    /// The curve the node belongs to.
    pub curve: u32,
}

/// The nodes of one curve's layer, by column k.
#[derive(Debug, Clone, Serialize)]
pub struct CurveRing {
    pub int: Vec<u32>,
    pub ext: Vec<u32>,
}

/// One joint: the parent's top curve and each child's articulated base layer.
#[derive(Debug, Clone, Serialize)]
pub struct Joint {
    pub parent_curve: u32,
    /// `(child's first curve, base)`: base column k is the parent node column under child column k.
    pub children: Vec<(u32, ChildBase)>,
}

/// One merge, a joint in reverse: the tops merging and the merged layer they carry.
#[derive(Debug, Clone, Serialize)]
pub struct Merge {
    /// The merged layer: the first curve of the branch the tops merge into.
    pub child_curve: u32,
    /// `(top curve, base)`: base column k is the merged layer's column over the top's column k.
    pub parents: Vec<(u32, ChildBase)>,
}

/// The woven lattice.
#[derive(Debug, Clone, Serialize)]
pub struct Lattice {
    pub nodes: Vec<Node>,
    /// Directed struts in printing order (DFS branch order).
    pub struts: Vec<Strut>,
    /// Per curve (index as in `Layers::curves`), its node columns.
    pub rings: Vec<CurveRing>,
    /// Per curve, the layer its step is woven onto.
    pub beneath: Vec<Beneath>,
    /// Node count of each branch's first layer; later layers of the branch may change it gradually
    /// (see [`node_division::transition_allowed`]), each curve's count is its ring's length.
    pub branch_nodes: Vec<u32>,
    pub joints: Vec<Joint>,
    pub merges: Vec<Merge>,
    pub options: LatticeOptions,
    /// What the build left out, and why (a layer too short for any printable ring).
    pub warnings: Vec<String>,
}

impl Lattice {
    /// Builds the lattice. For [`OffsetMode::SurfaceNormal`] use [`Lattice::build_on_mesh`], which
    /// has the mesh the normals come from.
    pub fn build(layers: &Layers, graph: &CurveGraph, order: &Order, options: &LatticeOptions) -> Result<Lattice> {
        Self::build_monitored(None, layers, graph, order, options, &Monitor::none())
    }

    /// Builds the lattice; with [`OffsetMode::SurfaceNormal`] the offsets follow the normals of the
    /// mesh the layers were sliced from (each curve point's mesh edge).
    pub fn build_on_mesh(
        mesh: &Mesh,
        layers: &Layers,
        graph: &CurveGraph,
        order: &Order,
        options: &LatticeOptions,
    ) -> Result<Lattice> {
        Self::build_monitored(Some(mesh), layers, graph, order, options, &Monitor::none())
    }

    /// [`Lattice::build_on_mesh`] (or, without a mesh, [`Lattice::build`]) reporting to and
    /// cancelled through `monitor` after each curve's nodes.
    pub fn build_monitored(
        mesh: Option<&Mesh>,
        layers: &Layers,
        graph: &CurveGraph,
        order: &Order,
        options: &LatticeOptions,
        monitor: &Monitor,
    ) -> Result<Lattice> {
        if options.offset_mode == OffsetMode::SurfaceNormal && mesh.is_none() {
            return invalid_arg!("offset_mode surface_normal needs the mesh the layers were sliced from");
        }
        build(layers, graph, order, options, mesh, monitor)
    }

    /// Node positions as `x, y, z` triples.
    pub fn node_xyz(&self) -> Vec<f64> {
        self.nodes
            .iter()
            .flat_map(|n| [n.position.x, n.position.y, n.position.z])
            .collect()
    }

    /// Node paths as `branch, layer, k, external` quadruples.
    pub fn node_paths(&self) -> Vec<u32> {
        self.nodes
            .iter()
            .flat_map(|n| [n.path[0], n.path[1], n.path[2], n.external as u32])
            .collect()
    }

    /// Struts as `a, b` pairs in printing order.
    pub fn strut_pairs(&self) -> Vec<u32> {
        self.struts.iter().flat_map(|s| [s.a, s.b]).collect()
    }

    /// Whether node `i` lies on a build-plate layer (the first layer of a root branch).
    pub fn on_plate(&self, node: u32) -> bool {
        self.nodes
            .get(node as usize)
            .and_then(|n| self.beneath.get(n.curve as usize))
            .is_some_and(|b| matches!(b, Beneath::Plate))
    }

    /// Length of a strut (mm).
    pub fn strut_length(&self, s: &Strut) -> f64 {
        (self.nodes[s.b as usize].position - self.nodes[s.a as usize].position).norm()
    }
}

/// Checks the stage inputs agree with each other; returns each curve's `(branch, layer)`.
fn validate_inputs(layers: &Layers, graph: &CurveGraph, order: &Order) -> Result<Vec<(usize, usize)>> {
    let nc = layers.curves.len();
    if nc == 0 || graph.branches.is_empty() {
        return Err(Error::EmptyResult("no curve or no branch to build a lattice on".into()));
    }
    if graph.n_curves != nc {
        return invalid_arg!("graph has {} curves but layers have {nc}", graph.n_curves);
    }
    let mut place = vec![None; nc];
    for (b, branch) in graph.branches.iter().enumerate() {
        if branch.curves.is_empty() {
            return Err(Error::Topology(format!("branch {b} has no curve")));
        }
        if let Some(p) = branch.parent {
            if p as usize >= graph.branches.len() {
                return Err(Error::Topology(format!(
                    "branch {b} names parent {p}, which does not exist"
                )));
            }
        }
        for (j, &c) in branch.curves.iter().enumerate() {
            let slot = place.get_mut(c as usize).ok_or_else(|| {
                Error::Topology(format!("branch {b} layer {j} is curve {c}, out of range (have {nc})"))
            })?;
            if slot.replace((b, j)).is_some() {
                return Err(Error::Topology(format!("curve {c} belongs to more than one branch")));
            }
        }
    }
    let place: Vec<(usize, usize)> = place
        .iter()
        .enumerate()
        .map(|(c, p)| p.ok_or_else(|| Error::Topology(format!("curve {c} is in no branch"))))
        .collect::<Result<_>>()?;
    for (i, curve) in layers.curves.iter().enumerate() {
        if !curve.closed {
            return Err(Error::Topology(format!(
                "curve {i} is open: a lattice ring needs a closed curve"
            )));
        }
        if curve.points.len() < 3 {
            return Err(Error::Topology(format!(
                "curve {i} has {} points, need 3",
                curve.points.len()
            )));
        }
        let finite = curve
            .points
            .iter()
            .chain([&curve.centre])
            .all(|p| p.coords.iter().all(|v| v.is_finite()));
        let has_length = curve.length.is_finite() && curve.length > 0.0;
        if !(finite && has_length) {
            return invalid_arg!("curve {i} has a non-finite point, centre or a zero length");
        }
        if curve.edges.len() != curve.points.len() {
            return invalid_arg!(
                "curve {i} has {} points but {} edges",
                curve.points.len(),
                curve.edges.len()
            );
        }
    }
    // The order must be printable, as every stage given an order judges it.
    dfs::check(graph, &order.curves, OrderRules::Printable)?;
    Ok(place)
}

fn build(
    layers: &Layers,
    graph: &CurveGraph,
    order: &Order,
    options: &LatticeOptions,
    mesh: Option<&Mesh>,
    monitor: &Monitor,
) -> Result<Lattice> {
    options.validate()?;
    let place = validate_inputs(layers, graph, order)?;
    check_merges_articulable(layers, graph)?;
    let curves = &layers.curves;
    node_division::top_down_order(graph)?;
    check_offset_scale(layers, graph, options.offset)?;
    let spacing = node_division::Spacing {
        target: options.node_interval,
        min: options.strut_min,
        max_ext: LatticeOptions::EXT_SPACING_SHARE * options.strut_max,
        offset: options.offset,
    };
    let counts = node_division::layer_counts(graph, curves, spacing)?;
    // Internal and external nodes: one of each per position.
    let n_nodes = 2 * counts.iter().sum::<usize>();
    if n_nodes > LatticeOptions::MAX_NODES {
        return Err(Error::InvalidArgument(format!(
            "the lattice would have {n_nodes} nodes on {} layers, more than the maximum of {}: raise the layer \
             interval or the node interval ({} mm)",
            curves.len(),
            LatticeOptions::MAX_NODES,
            options.node_interval
        )));
    }

    // Internal positions per curve, then the external ones.
    let mut positions_of = Vec::with_capacity(curves.len());
    for (c, curve) in curves.iter().enumerate() {
        monitor.checkpoint(c, curves.len())?;
        if counts[c] == 0 {
            positions_of.push(RingPositions {
                int: vec![],
                ext: vec![],
            });
            continue;
        }
        let divided = node_division::divide(curve, counts[c]);
        let normals = match (options.offset_mode, mesh) {
            (OffsetMode::SurfaceNormal, Some(m)) => Some(offset::curve_normals(m, c, curve)?),
            _ => None,
        };
        let ext = offset::offset_nodes(
            c,
            curve,
            &divided,
            options.offset,
            options.offset_mode,
            normals.as_deref(),
        )?;
        positions_of.push(RingPositions {
            int: divided.into_iter().map(|d| d.0).collect(),
            ext,
        });
    }
    // What each step weaves onto: the plate, the layer below, or an articulated base at a joint.
    let mut beneath = vec![Beneath::Plate; curves.len()];
    let mut joints = Vec::new();
    let warnings = ringless_warnings(curves, &counts, options.strut_min);
    for branch in &graph.branches {
        for w in branch.curves.windows(2) {
            beneath[w[1] as usize] = Beneath::Curve {
                curve: w[0],
                columns: None,
            };
        }
        let top = *branch.curves.last().unwrap_or(&0);
        let (ringless, children): (Vec<u32>, Vec<u32>) = branch
            .children
            .iter()
            .copied()
            .filter(|&ch| merged_from(graph, ch as usize).is_empty())
            .partition(|&ch| counts[graph.branches[ch as usize].curves[0] as usize] == 0);
        for ch in ringless {
            beneath[graph.branches[ch as usize].curves[0] as usize] = Beneath::Curve {
                curve: top,
                columns: Some(vec![]),
            };
        }
        if children.is_empty() {
            continue;
        }
        let firsts: Vec<u32> = children
            .iter()
            .map(|&ch| graph.branches[ch as usize].curves[0])
            .collect();
        let child_pos: Vec<RingPositions> = firsts.iter().map(|&f| positions_of[f as usize].clone()).collect();
        let mut bases = articulation::articulate(&positions_of[top as usize], &child_pos, options.strut_max);
        articulation::stand_bridges_on_nearest(&positions_of[top as usize], &child_pos, &mut bases, options.strut_max);
        for ((&f, &ch), base) in firsts.iter().zip(&children).zip(&bases) {
            let second = graph.branches[ch as usize].curves.get(1).map(|&c| c as usize);
            blend_onto(
                &mut positions_of,
                f as usize,
                top as usize,
                &base.columns,
                second,
                options.offset,
            );
            beneath[f as usize] = Beneath::Curve {
                curve: top,
                columns: Some(base.columns.clone()),
            };
        }
        debug_assert!(
            counts[top as usize]
                == firsts
                    .iter()
                    .map(|&f| positions_of[f as usize].int.len())
                    .sum::<usize>()
        );
        joints.push(Joint {
            parent_curve: top,
            children: firsts.into_iter().zip(bases).collect(),
        });
    }
    let merges = articulate_merges(graph, &place, &mut positions_of, &mut beneath, options)?;
    let mut nodes = Vec::new();
    let mut rings = vec![
        CurveRing {
            int: vec![],
            ext: vec![]
        };
        curves.len()
    ];
    for &c in &order.curves {
        let c = c as usize;
        let (b, j) = place[c];
        for (external, list) in [(false, &positions_of[c].int), (true, &positions_of[c].ext)] {
            for (k, &position) in list.iter().enumerate() {
                let id = nodes.len() as u32;
                nodes.push(Node {
                    position,
                    path: [b as u32, j as u32, k as u32],
                    external,
                    curve: c as u32,
                });
                if external {
                    rings[c].ext.push(id);
                } else {
                    rings[c].int.push(id);
                }
            }
        }
    }

    let mut positions: Vec<Point3<f64>> = nodes.iter().map(|n| n.position).collect();
    let struts = weaving::weave(&weaving::WeaveInput {
        rings: &rings,
        beneath: &beneath,
        positions: &positions,
        order: &order.curves,
        reverse: options.weave_pattern == WeavePattern::OneZero,
        density: options.density,
    });
    if struts.is_empty() {
        return Err(Error::EmptyResult("the weave produced no strut".into()));
    }
    let normals: Vec<_> = curves
        .iter()
        .map(|c| {
            articulation::newell_normal(&c.points)
                .try_normalize(1e-12)
                .unwrap_or_else(nalgebra::Vector3::z)
        })
        .collect();
    crotch_repair::repair(
        &mut positions,
        &crotch_repair::RepairInput {
            struts: &struts,
            rings: &rings,
            curves,
            normals: &normals,
            offset: options.offset,
            strut_min: options.strut_min,
            strut_max: options.strut_max,
        },
    );
    for (node, p) in nodes.iter_mut().zip(positions) {
        node.position = p;
    }
    Ok(Lattice {
        nodes,
        struts,
        rings,
        beneath,
        branch_nodes: graph
            .branches
            .iter()
            .map(|b| counts[b.curves[0] as usize] as u32)
            .collect(),
        joints,
        merges,
        options: options.clone(),
        warnings,
    })
}

/// One warning per layer left without nodes (count 0, see [`node_division::ringless`]).
fn ringless_warnings(curves: &[Curve], counts: &[usize], strut_min: f64) -> Vec<String> {
    let left_out = (0..curves.len()).filter(|&c| counts[c] == 0);
    left_out
        .map(|c| {
            let curve = &curves[c];
            // Whole millimetres, without a "-0".
            let at = curve.centre.map(|x| x.round() + 0.0);
            format!(
                "curve {c} ({:.1} mm around, near ({}, {}, {}) mm) has nothing above it and holds no ring of \
                 struts of at least {strut_min} mm: it is left without nodes (the top of a dome)",
                curve.length, at.x, at.y, at.z
            )
        })
        .collect()
}

/// The tops merging into branch `b`'s first layer (the curves below it), or none when it does not
/// start at a merge.
pub(crate) fn merged_from(graph: &CurveGraph, b: usize) -> &[u32] {
    let first = graph.branches.get(b).and_then(|br| br.curves.first());
    match first.and_then(|&f| graph.lower.get(f as usize)) {
        Some(lower) if lower.len() > 1 => lower,
        _ => &[],
    }
}

/// Blends the external nodes of layer `ring` towards those of layer `onto` under its `columns`
/// (see [`offset::blend_base_offsets`]); the layer `next` beyond it follows halfway, or the
/// external struts from it converge where `ring` turned sideways. Only over an equal-count step:
/// over a count transition the rungs already lean.
fn blend_onto(
    positions_of: &mut [RingPositions],
    ring: usize,
    onto: usize,
    columns: &[u32],
    next: Option<usize>,
    offset: f64,
) {
    let base = positions_of[onto].clone();
    offset::blend_base_offsets(&mut positions_of[ring], &base, columns, offset);
    let n = positions_of[ring].int.len();
    if let Some(next) = next.filter(|&c| positions_of[c].int.len() == n) {
        let blended = positions_of[ring].clone();
        let under: Vec<u32> = (0..n as u32).collect();
        offset::blend_base_offsets(&mut positions_of[next], &blended, &under, offset);
    }
}

/// Refuses, before any node is placed, a layer that merges into another and also continues,
/// splits or merges elsewhere: it cannot be articulated onto both. When that layer has nothing
/// beneath it, the field has a local minimum inside it, a cup in the surface (five or more
/// branches splitting at one point leave one between them), and the error says so.
fn check_merges_articulable(layers: &Layers, graph: &CurveGraph) -> Result<()> {
    for b in 0..graph.branches.len() {
        let tops = merged_from(graph, b);
        let Some(&merged) = graph.branches[b].curves.first().filter(|_| !tops.is_empty()) else {
            continue;
        };
        let Some(&t) = tops.iter().find(|&&t| graph.upper[t as usize] != [merged]) else {
            continue;
        };
        let cup = if graph.lower[t as usize].is_empty() {
            // Whole millimetres, without a "-0".
            let c = layers.curves[t as usize].centre.map(|x| x.round() + 0.0);
            format!(
                "; curve {t} has nothing beneath it: the field has a local minimum inside it, a cup in the \
                 surface near ({}, {}, {}) mm that a print from the plate up cannot reach; fill or smooth \
                 the crotch (for a prototype, a larger blend), or choose another source",
                c.x, c.y, c.z
            )
        } else {
            String::new()
        };
        return Err(Error::Topology(format!(
            "curve {t} merges into curve {merged} but also continues, splits or merges elsewhere (curves \
             above: {:?}): a layer that merges and splits at once cannot be articulated{cup}",
            graph.upper[t as usize]
        )));
    }
    Ok(())
}

/// Each merge woven like a joint in reverse: the tops merging are articulated onto the merged
/// layer as children onto a parent (each top node gets its own node of the merged layer), their
/// external nodes blended towards it, and the merged layer's step is woven onto the tops through
/// that matching. Each top merges into nothing else: [`check_merges_articulable`] refused that.
fn articulate_merges(
    graph: &CurveGraph,
    place: &[(usize, usize)],
    positions_of: &mut [RingPositions],
    beneath: &mut [Beneath],
    options: &LatticeOptions,
) -> Result<Vec<Merge>> {
    let mut merges = Vec::new();
    for b in 0..graph.branches.len() {
        let tops = merged_from(graph, b);
        let Some(&merged) = graph.branches[b].curves.first().filter(|_| !tops.is_empty()) else {
            continue;
        };
        let top_pos: Vec<RingPositions> = tops.iter().map(|&t| positions_of[t as usize].clone()).collect();
        let bases = articulation::articulate(&positions_of[merged as usize], &top_pos, options.strut_max);
        let mut under = vec![[u32::MAX; 2]; positions_of[merged as usize].int.len()];
        for (&t, base) in tops.iter().zip(&bases) {
            let (tb, j) = place[t as usize];
            let below = j.checked_sub(1).map(|i| graph.branches[tb].curves[i] as usize);
            blend_onto(
                positions_of,
                t as usize,
                merged as usize,
                &base.columns,
                below,
                options.offset,
            );
            for (k, &m) in base.columns.iter().enumerate() {
                if let Some(slot) = under.get_mut(m as usize) {
                    *slot = [t, k as u32];
                }
            }
        }
        if under.iter().any(|u| u[0] == u32::MAX) {
            return Err(Error::Topology(format!(
                "the tops merging into curve {merged} do not carry one node under each of its nodes"
            )));
        }
        beneath[merged as usize] = Beneath::Merge { under };
        merges.push(Merge {
            child_curve: merged,
            parents: tops.iter().copied().zip(bases).collect(),
        });
    }
    Ok(merges)
}

/// An offset larger than ten times a branch's mean radius puts the external nodes far outside
/// the geometry: almost surely a unit mistake (metres for millimetres), so refuse it.
fn check_offset_scale(layers: &Layers, graph: &CurveGraph, offset: f64) -> Result<()> {
    for (b, branch) in graph.branches.iter().enumerate() {
        let radii: Vec<f64> = branch
            .curves
            .iter()
            .map(|&c| {
                let curve = &layers.curves[c as usize];
                curve.points.iter().map(|p| (p - curve.centre).norm()).sum::<f64>() / curve.points.len() as f64
            })
            .collect();
        let radius = radii.iter().sum::<f64>() / radii.len() as f64;
        if offset > 10.0 * radius {
            return invalid_arg!(
                "offset {offset} mm is more than 10 times the mean radius {radius:.3} mm of branch {b}"
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::StrutKind;
    use std::collections::HashSet;

    fn undirected(l: &Lattice) -> HashSet<(u32, u32)> {
        l.struts.iter().map(|s| (s.a.min(s.b), s.a.max(s.b))).collect()
    }

    fn breaks(l: &Lattice) -> usize {
        l.struts.windows(2).filter(|w| w[0].b != w[1].a).count()
    }

    /// Moves between layers that pass under a strut of the new layer printed before them (on a
    /// straight vertical tube, whose nozzle rises straight up from the tip): their projections
    /// come within 1 mm, and the two share no node.
    fn moves_under_the_new_layer(l: &Lattice) -> usize {
        let flat = |p: &nalgebra::Point3<f64>| nalgebra::Vector2::new(p.x, p.y);
        let to_segment = |p: nalgebra::Vector2<f64>, a: nalgebra::Vector2<f64>, b: nalgebra::Vector2<f64>| {
            let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared().max(1e-12)).clamp(0.0, 1.0);
            (a + (b - a) * t - p).norm()
        };
        let mut count = 0;
        for (i, s) in l.struts.iter().enumerate() {
            let (a, b) = (&l.nodes[s.a as usize], &l.nodes[s.b as usize]);
            if a.path[1] == b.path[1] {
                continue;
            }
            let under = l.struts[..i].iter().filter(|t| {
                let in_plane = matches!(t.kind, StrutKind::Horizontal | StrutKind::HorizontalZigzag);
                let (ta, tb) = (&l.nodes[t.a as usize], &l.nodes[t.b as usize]);
                in_plane
                    && t.curve == s.curve
                    && ![t.a, t.b].iter().any(|n| *n == s.a || *n == s.b)
                    && (0..=50).any(|k| {
                        let p = a.position + (b.position - a.position) * (k as f64 / 50.0);
                        to_segment(flat(&p), flat(&ta.position), flat(&tb.position)) < 1.0
                    })
            });
            count += usize::from(under.count() > 0);
        }
        count
    }

    #[test]
    fn the_full_weave_moves_between_layers_before_the_struts_above_them() {
        let (layers, graph, order) = synthetic::tube(5, 50.0, 20.0, 64);
        let full = Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap();
        assert_eq!(moves_under_the_new_layer(&full), 0);
        // The braced walk reaches its I_U only from the next column's I_L, so the last column's two
        // diagonals (down to the first column's I_L and up from it) pass under the first span:
        // two moves in each of the four layer steps.
        let options = |density| LatticeOptions {
            density,
            ..LatticeOptions::default()
        };
        let braced = Lattice::build(&layers, &graph, &order, &options(WeaveDensity::Braced)).unwrap();
        assert_eq!(moves_under_the_new_layer(&braced), 2 * 4);
        let sparse = Lattice::build(&layers, &graph, &order, &options(WeaveDensity::Sparse)).unwrap();
        assert_eq!(moves_under_the_new_layer(&sparse), 0);
    }

    #[test]
    fn tube_lattice_is_one_walk_with_all_four_types_and_no_repeat() {
        let (layers, graph, order) = synthetic::tube(5, 50.0, 20.0, 64);
        let l = Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap();
        let n = l.branch_nodes[0] as usize;
        assert!(
            l.rings.iter().all(|r| r.int.len() == n && r.ext.len() == n),
            "equal counts per branch"
        );
        assert_eq!(l.nodes.len(), 5 * 2 * n);
        assert_eq!(undirected(&l).len(), l.struts.len(), "no strut twice");
        assert_eq!(breaks(&l), 0, "one continuous walk");
        assert_eq!(l.struts.len(), 4 * n + 4 * (9 * n - 1));
        for kind in [
            StrutKind::HorizontalZigzag,
            StrutKind::Horizontal,
            StrutKind::VerticalZigzag,
            StrutKind::InclinedZigzag,
        ] {
            assert!(l.struts.iter().any(|s| s.kind == kind), "{kind:?} present");
        }
        let touched: HashSet<u32> = l.struts.iter().flat_map(|s| [s.a, s.b]).collect();
        assert_eq!(touched.len(), l.nodes.len(), "every node reached");
        // Paths: external flag and {branch; layer; k}.
        let node = &l.nodes[l.rings[3].ext[2] as usize];
        assert_eq!((node.path, node.external), ([0, 3, 2], true));
        // Vertical struts join consecutive layers, one layer interval apart.
        for s in l.struts.iter().filter(|s| s.kind == StrutKind::VerticalZigzag) {
            let (a, b) = (&l.nodes[s.a as usize], &l.nodes[s.b as usize]);
            assert_eq!(a.path[1].abs_diff(b.path[1]), 1);
            assert_eq!(a.external, b.external);
            assert!(((a.position.z - b.position.z).abs() - 20.0).abs() < 1e-9);
        }
        for s in l.struts.iter().filter(|s| s.kind == StrutKind::InclinedZigzag) {
            let (a, b) = (&l.nodes[s.a as usize], &l.nodes[s.b as usize]);
            let (lower, upper) = if a.path[1] < b.path[1] { (a, b) } else { (b, a) };
            assert!(
                !lower.external && upper.external,
                "inclined: internal lower to external upper"
            );
        }
    }

    #[test]
    fn count_transitions_in_a_cone_keep_one_walk_without_repeat_both_ways() {
        // A cone widening from 30 to 90 mm radius: the count must change within the branch.
        let (mut layers, graph, order) = synthetic::tube(8, 30.0, 20.0, 96);
        for (j, curve) in layers.curves.iter_mut().enumerate() {
            let scale = 1.0 + 0.3 * j as f64;
            let centre = curve.centre;
            for p in &mut curve.points {
                *p = centre + (*p - centre) * scale;
            }
            curve.length *= scale;
        }
        for pattern in WeavePattern::ALL.iter().copied() {
            let options = LatticeOptions {
                weave_pattern: pattern,
                ..Default::default()
            };
            let l = Lattice::build(&layers, &graph, &order, &options).unwrap();
            let counts: Vec<usize> = l.rings.iter().map(|r| r.int.len()).collect();
            assert!(counts.windows(2).any(|w| w[0] != w[1]), "{counts:?}");
            assert!(counts.windows(2).all(|w| node_division::transition_allowed(w[0], w[1])));
            assert_eq!(undirected(&l).len(), l.struts.len(), "no strut twice");
            assert_eq!(breaks(&l), 0, "one continuous walk");
            let touched: HashSet<u32> = l.struts.iter().flat_map(|s| [s.a, s.b]).collect();
            assert_eq!(touched.len(), l.nodes.len(), "every node reached");
            for s in &l.struts {
                let len = l.strut_length(s);
                assert!((10.0..=80.0).contains(&len), "{:?} of {len} mm", s.kind);
            }
            // Every upper node of a step stands on a rung or between two rung nodes of its ring.
            for s in l.struts.iter().filter(|s| s.kind == StrutKind::InclinedZigzag) {
                let (a, b) = (&l.nodes[s.a as usize], &l.nodes[s.b as usize]);
                let (lower, upper) = if a.path[1] < b.path[1] { (a, b) } else { (b, a) };
                assert!(!lower.external && upper.external && upper.path[1] == lower.path[1] + 1);
            }
        }
    }

    #[test]
    fn pattern_one_zero_mirrors_the_zigzag_diagonals() {
        let (layers, graph, order) = synthetic::tube(2, 50.0, 20.0, 64);
        let lean = |pattern| {
            let options = LatticeOptions {
                weave_pattern: pattern,
                ..Default::default()
            };
            let l = Lattice::build(&layers, &graph, &order, &options).unwrap();
            let n = l.branch_nodes[0];
            // The first vertical diagonal: upper internal k to lower internal k +- 1.
            let s = l.struts.iter().find(|s| {
                s.kind == StrutKind::VerticalZigzag && l.nodes[s.a as usize].path[2] != l.nodes[s.b as usize].path[2]
            });
            let s = s.unwrap();
            (
                (l.nodes[s.b as usize].path[2] + n - l.nodes[s.a as usize].path[2]) % n,
                n,
            )
        };
        assert_eq!(lean(WeavePattern::ZeroOne).0, 1);
        let (back, n) = lean(WeavePattern::OneZero);
        assert_eq!(back, n - 1, "pattern {{1;0}} leans back by one column");
    }

    #[test]
    fn y_joint_is_articulated_one_to_one_and_travels_only_at_the_jump() {
        let (layers, graph, order) = synthetic::y_tree(6, 5, 30.0, 20.0);
        let options = LatticeOptions {
            node_interval: 12.0,
            ..Default::default()
        };
        let l = Lattice::build(&layers, &graph, &order, &options).unwrap();
        let nb = &l.branch_nodes;
        let top = *graph.branches[0].curves.last().unwrap() as usize;
        assert_eq!(
            nb[1] as usize + nb[2] as usize,
            l.rings[top].int.len(),
            "children's counts add up to the parent's"
        );
        assert_eq!(l.joints.len(), 1);
        let mut used: Vec<u32> = l.joints[0]
            .children
            .iter()
            .flat_map(|(_, b)| b.columns.clone())
            .collect();
        used.sort();
        assert_eq!(
            used,
            (0..l.rings[top].int.len() as u32).collect::<Vec<_>>(),
            "every parent top node bases one child node"
        );
        assert_eq!(undirected(&l).len(), l.struts.len(), "no strut twice");
        assert_eq!(breaks(&l), order.jumps.len(), "travels only at order jumps");
        let touched: HashSet<u32> = l.struts.iter().flat_map(|s| [s.a, s.b]).collect();
        assert_eq!(touched.len(), l.nodes.len());
        // Joint struts reach from each child's first layer down to the parent's top layer.
        let top = *graph.branches[0].curves.last().unwrap();
        for (first, _) in &l.joints[0].children {
            let down = l.struts.iter().filter(|s| {
                s.curve == *first && s.kind == StrutKind::VerticalZigzag && l.nodes[s.b as usize].curve == top
            });
            assert!(down.count() > 0, "child {first} is woven onto the parent's top layer");
        }
    }

    #[test]
    fn a_merge_is_articulated_one_to_one_and_woven_onto_both_tops() {
        let (layers, graph, order) = synthetic::diamond(4, 40.0, 20.0);
        let l = Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap();
        assert_eq!((l.joints.len(), l.merges.len()), (1, 1));
        let merge = &l.merges[0];
        let tops: Vec<u32> = merge.parents.iter().map(|p| p.0).collect();
        assert_eq!(tops, graph.lower[merge.child_curve as usize]);
        let n = l.rings[merge.child_curve as usize].int.len();
        let carried: usize = tops.iter().map(|&t| l.rings[t as usize].int.len()).sum();
        assert_eq!(n, carried, "the tops' counts add up to the merged layer's");
        let mut over: Vec<u32> = merge.parents.iter().flat_map(|(_, b)| b.columns.clone()).collect();
        over.sort();
        assert_eq!(
            over,
            (0..n as u32).collect::<Vec<_>>(),
            "every merged node over one top node"
        );
        // Each top's columns are a contiguous arc of the merged ring, on its own side.
        for (top, base) in &merge.parents {
            let side = layers.curves[*top as usize].centre.x.signum();
            let x = |m: u32| {
                l.nodes[l.rings[merge.child_curve as usize].int[m as usize] as usize]
                    .position
                    .x
            };
            assert!(base.columns.iter().all(|&m| x(m) * side > -1e-9), "top {top}");
        }
        assert_eq!(undirected(&l).len(), l.struts.len(), "no strut twice");
        assert_eq!(breaks(&l), order.jumps.len(), "travels only at order jumps");
        let touched: HashSet<u32> = l.struts.iter().flat_map(|s| [s.a, s.b]).collect();
        assert_eq!(touched.len(), l.nodes.len(), "every node reached");
        for top in tops {
            let down = l.struts.iter().filter(|s| {
                s.curve == merge.child_curve && [s.a, s.b].iter().any(|&x| l.nodes[x as usize].curve == top)
            });
            assert!(down.count() >= 4, "the merged layer is woven onto top {top}");
        }
        for s in &l.struts {
            let len = l.strut_length(s);
            assert!(
                (10.0..=80.0).contains(&len),
                "{:?} of {len} mm on curve {}",
                s.kind,
                s.curve
            );
        }
        // A top that also goes on elsewhere (merging and splitting in one band) is refused.
        let mut both = graph.clone();
        let (top, above) = (merge.parents[1].0 as usize, graph.branches[3].curves[1]);
        both.upper[top].push(above);
        match Lattice::build(&layers, &both, &order, &LatticeOptions::default()) {
            Err(Error::Topology(m)) => assert!(m.contains("merges and splits at once"), "{m}"),
            other => panic!("{:?}", other.map(|l| l.merges.len())),
        }
    }

    #[test]
    fn bad_options_and_inputs_are_rejected_with_a_message() {
        let (layers, graph, order) = synthetic::tube(3, 50.0, 20.0, 32);
        let bad = [
            LatticeOptions {
                node_interval: f64::NAN,
                ..Default::default()
            },
            LatticeOptions {
                node_interval: -1.0,
                ..Default::default()
            },
            LatticeOptions {
                offset: 0.0,
                ..Default::default()
            },
            LatticeOptions {
                offset: 30_000.0,
                ..Default::default()
            },
            LatticeOptions {
                strut_diameter: 12.0,
                ..Default::default()
            },
            LatticeOptions {
                offset_mode: OffsetMode::SurfaceNormal,
                ..Default::default()
            },
        ];
        for o in bad {
            match Lattice::build(&layers, &graph, &order, &o) {
                Err(Error::InvalidArgument(m)) => assert!(!m.is_empty()),
                other => panic!("{o:?} gave {other:?}"),
            }
        }
        let mut reversed = order.clone();
        reversed.curves.reverse();
        assert!(matches!(
            Lattice::build(&layers, &graph, &reversed, &Default::default()),
            Err(Error::Topology(_))
        ));
        let mut open = layers.clone();
        open.curves[1].closed = false;
        assert!(matches!(
            Lattice::build(&open, &graph, &order, &Default::default()),
            Err(Error::Topology(_))
        ));
        let empty = Layers::default();
        assert!(matches!(
            Lattice::build(&empty, &graph, &order, &Default::default()),
            Err(Error::EmptyResult(_))
        ));
    }
}
