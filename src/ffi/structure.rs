//! The structure check through the ABI: a linear frame analysis of every partially printed state
//! of a lattice, per layer step its largest deflection against the tolerance.

use super::args::{self, fill, fill_json, input, output, put_handle, Buffer, Cleared};
use super::error::{appg_error, free_handle, guard};
use super::lattice::appg_lattice;
use super::monitor::{appg_monitor, stage};
use super::robot::APPG_NONE;
use super::status::appg_status;
use crate::options;
use crate::structure::{StructureOptions, StructureReport, Verdict};
use libc::c_char;

/// The structure check of every printed state of a lattice. Immutable; shareable between threads.
pub struct appg_structure {
    pub(crate) report: StructureReport,
}

/// The verdict of a structure check (`appg_structure_summary`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct appg_structure_figures {
    /// Every state supported, solved and within the tolerance.
    pub pass: u32,
    /// The pass criterion (mm).
    pub tolerance: f64,
    pub states: usize,
    /// States with a piece of printed struts without support, or a singular stiffness.
    pub unstable: usize,
    /// The largest node displacement of all states (mm; NaN when none moved), its node
    /// (`APPG_NONE`) and the state's strut count (the first `worst_struts` struts printed).
    pub worst_mm: f64,
    pub worst_node: u32,
    pub worst_struts: usize,
    /// Wall time of the check (s).
    pub seconds: f64,
}

impl Cleared for appg_structure_figures {
    const CLEARED: Self = appg_structure_figures {
        pass: 0,
        tolerance: 0.0,
        states: 0,
        unstable: 0,
        worst_mm: 0.0,
        worst_node: 0,
        worst_struts: 0,
        seconds: 0.0,
    };
}

/// One layer step of the print (`appg_structure_layers`), in printing order.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct appg_structure_layer {
    /// The curve printed, and its `{branch; layer}` path.
    pub curve: u32,
    pub branch: u32,
    pub layer: u32,
    /// The largest translation over the layer's states (mm; NaN when nothing moved) and its
    /// node (`APPG_NONE`).
    pub max_displacement_mm: f64,
    pub node: u32,
    /// Every state of the layer supported, solved and within the tolerance.
    pub pass: u32,
}

/// Analyses every partially printed state of `lattice` (after each layer step; after each strut
/// with `"strut_states": true`) as a 3D Euler-Bernoulli frame fixed at the build plate, under
/// self-weight and an optional nozzle force. `options_json` is a JSON object of the structure
/// options as docs/options.md's "Structure options" lists them (PLA, 1.5 mm tolerance by
/// default), or NULL for all defaults; the strut section is the lattice's `strut_diameter`. A
/// piece with no support is reported in its state, not as a failure. `monitor` (may be NULL)
/// reports after each state and can cancel.
///
/// Nullability: `options_json`, `monitor` and `err` may be NULL. Ownership: on success `*out` is
/// new; free it with `appg_structure_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_analyse(
    lattice: *const appg_lattice,
    options_json: *const c_char,
    monitor: *const appg_monitor,
    out: *mut *mut appg_structure,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let lattice = input(lattice, "lattice")?;
        let options: StructureOptions = match options_json.is_null() {
            true => StructureOptions::default(),
            false => options::from_json("structure options", args::string(options_json, "options_json")?)?,
        };
        let report = stage(monitor, "structure", |m| {
            StructureReport::analyse(&lattice.lattice, &options, m)
        })?;
        put_handle(out, appg_structure { report });
        Ok(())
    })
}

/// Frees a structure check. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_free(structure: *mut appg_structure) {
    free_handle(structure)
}

/// The verdict and the worst state. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_summary(
    structure: *const appg_structure,
    out: *mut appg_structure_figures,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let r = &input(structure, "structure")?.report;
        let worst = r.worst.first().map(|&i| &r.states[i]);
        let peak = worst.and_then(|s| s.max_displacement);
        out.write(appg_structure_figures {
            pass: u32::from(r.pass),
            tolerance: r.tolerance,
            states: r.states.len(),
            unstable: r.unstable.len(),
            worst_mm: peak.map_or(f64::NAN, |p| p.value),
            worst_node: peak.map_or(APPG_NONE, |p| p.node),
            worst_struts: worst.map_or(0, |s| s.struts),
            seconds: r.seconds,
        });
        Ok(())
    })
}

/// Per layer step in printing order: its largest deflection and verdict; `*len` receives the
/// number of layer steps. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_layers(
    structure: *const appg_structure,
    layers: *mut appg_structure_layer,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(layers, capacity, len, "layers")?;
        let r = &input(structure, "structure")?.report;
        let rows: Vec<appg_structure_layer> = r
            .layers
            .iter()
            .map(|l| appg_structure_layer {
                curve: l.curve,
                branch: l.path[0],
                layer: l.path[1],
                max_displacement_mm: l.max_displacement.map_or(f64::NAN, |p| p.value),
                node: l.max_displacement.map_or(APPG_NONE, |p| p.node),
                pass: u32::from(l.pass),
            })
            .collect();
        fill(out, &rows)
    })
}

/// The nodes of every piece without support in state `state` (0-based, printing order; the
/// state count is `appg_structure_summary`'s `states`), as flat node lists with `n_pieces + 1`
/// offsets (`*len` / `*offsets_len` receive the needed counts: 0 nodes and 1 offset for a
/// supported state). Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_unsupported(
    structure: *const appg_structure,
    state: usize,
    nodes: *mut u32,
    capacity: usize,
    len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let nodes_out = Buffer::new(nodes, capacity, len, "nodes")?;
        let offsets_out = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let r = &input(structure, "structure")?.report;
        let s = r.states.get(state).ok_or_else(|| {
            super::error::Failure::new(
                appg_status::InvalidArgument,
                format!("state {state} does not exist: the check has {} states", r.states.len()),
            )
        })?;
        let pieces: &[Vec<u32>] = match &s.verdict {
            Verdict::Mechanism { pieces } => pieces,
            _ => &[],
        };
        let (flat, starts) = args::flatten(pieces)?;
        args::fill2(nodes_out, &flat, offsets_out, &starts)
    })
}

/// The check as result.json's `structure` section (every state, per layer, the worst states,
/// the solver's figures), NUL-terminated UTF-8; `*len` receives the bytes with the NUL.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_structure_report_json(
    structure: *const appg_structure,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(text, capacity, len, "text")?;
        fill_json(out, &input(structure, "structure")?.report)
    })
}
