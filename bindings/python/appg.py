"""appg through its C ABI with ctypes only (no compiled extension).

Conventions of the ABI (include/appg.h) as Python sees them:
- a failed call raises AppgError(status, message) with the library's message;
- arrays in: any sequence of numbers (list, tuple, array.array, numpy array);
- arrays out: array.array ('d' doubles, 'I' uint32); hierarchical results as lists of them, or as
  dicts keyed by (branch, layer) the way a Grasshopper DataTree {branch;layer} is filled;
- handles are objects with close() / `with`; they are also freed when garbage-collected.

The library is found by load(path): an explicit path, else $APPG_LIBRARY, else libappg next to
this file, else the system's search (LD_LIBRARY_PATH / PATH / DYLD_LIBRARY_PATH).
"""

import array
import ctypes
import enum
import json
import os
import sys
from ctypes import POINTER, byref, c_char, c_char_p, c_double, c_int32, c_int64, c_size_t, c_uint32, c_void_p

ABI_VERSION = 3


class Status(enum.IntEnum):
    OK = 0
    NULL_ARGUMENT = 1
    INVALID_ARGUMENT = 2
    INVALID_MESH = 3
    IO = 4
    PARSE = 5
    TOPOLOGY = 6
    SOLVER_FAILED = 7
    CANCELLED = 8
    BUFFER_TOO_SMALL = 9
    PANIC = 10
    EMPTY_RESULT = 11


class AppgError(Exception):
    """A failed appg call: `status` (Status or int) and `message`, the library's description."""

    def __init__(self, status, status_name, message):
        super().__init__(f"{status_name}: {message}")
        self.status = Status(status) if status in Status._value2member_map_ else status
        self.status_name = status_name
        self.message = message


class _Error(ctypes.Structure):
    pass


class _Mesh(ctypes.Structure):
    pass


class BoundaryLoop(ctypes.Structure):
    """appg_boundary_loop: the geometry of one open tube end."""

    _fields_ = [
        ("centroid", c_double * 3),
        ("normal", c_double * 3),
        ("perimeter", c_double),
        ("mean_z", c_double),
        ("max_plane_deviation", c_double),
        ("n_vertices", c_size_t),
    ]


class _Options(ctypes.Structure):
    _default = None  # name of the appg_*_options_default function

    @classmethod
    def default(cls):
        return getattr(load(), cls._default)()


class MeshOptions(_Options):
    """appg_mesh_options: the coordinates' LengthUnit (coordinates come back in it; every length
    option and measurement is mm) and a weld tolerance in that unit (0: no weld)."""

    _default = "appg_mesh_options_default"
    _fields_ = [("unit", c_uint32), ("weld_tolerance", c_double)]


class HeatOptions(_Options):
    """appg_heat_options; start from HeatOptions.default()."""

    _default = "appg_heat_options_default"
    _fields_ = [("time_step_factor", c_double), ("boundary", c_uint32), ("intrinsic_delaunay", c_uint32)]


class LayerSpacing(ctypes.Structure):
    """appg_layer_spacing: `kind` a SpacingKind, `value` the interval (mm) or the count."""

    _fields_ = [("kind", c_uint32), ("value", c_double)]


class FieldOptions(_Options):
    """appg_field_options (the layer field owns the layer spacing); start from FieldOptions.default()."""

    _default = "appg_field_options_default"
    _fields_ = [("kind", c_uint32), ("spacing", LayerSpacing)]


class SliceOptions(_Options):
    """appg_slice_options (the interval comes with the layer field); start from SliceOptions.default()."""

    _default = "appg_slice_options_default"
    _fields_ = [
        ("min_loop_length", c_double),
        ("saddle_clearance", c_double),
        ("max_layers", c_size_t),
    ]


class LatticeOptions(_Options):
    """appg_lattice_options (the lattice owns the strut range and diameter); start from LatticeOptions.default()."""

    _default = "appg_lattice_options_default"
    _fields_ = [
        ("node_interval", c_double),
        ("offset", c_double),
        ("offset_mode", c_uint32),
        ("weave_pattern", c_uint32),
        ("strut_min", c_double),
        ("strut_max", c_double),
        ("strut_diameter", c_double),
        ("density", c_uint32),
    ]


class PathOptions(_Options):
    """appg_path_options; start from PathOptions.default(). travel_speed <= 0: the printing speed."""

    _default = "appg_path_options_default"
    _fields_ = [
        ("speed", c_double),
        ("travel_speed", c_double),
        ("max_tilt_deg", c_double),
        ("dwell", c_double),
    ]


class Resolution(ctypes.Structure):
    """appg_resolution: `kind` a ResolutionKind, `value` the segment count or the edge length (mm)."""

    _fields_ = [("kind", c_uint32), ("value", c_double)]


class PrototypeOptions(_Options):
    """appg_prototype_options; start from PrototypeOptions.default()."""

    _default = "appg_prototype_options_default"
    _fields_ = [
        ("height", c_double),
        ("resolution", Resolution),
        ("branch_count", c_uint32),
        ("blend", c_double),
        ("smoothing_rounds", c_uint32),
    ]


class CurveInfo(ctypes.Structure):
    """appg_curve_info: the figures of one iso-curve."""

    _fields_ = [
        ("centre", c_double * 3),
        ("level", c_double),
        ("length", c_double),
        ("level_index", c_uint32),
        ("closed", ctypes.c_bool),
    ]


NO_PARENT = 0xFFFFFFFF


# The ABI's numbered lists (APPG_*), each checked against include/appg.h by tests/binding_lists.rs.
class StrutKind(enum.IntEnum):
    HORIZONTAL_ZIGZAG = 0
    HORIZONTAL = 1
    VERTICAL_ZIGZAG = 2
    INCLINED_ZIGZAG = 3
    TRAVEL = 4


class ExportFormat(enum.IntEnum):
    RAPID = 0
    GCODE = 1
    CSV = 2
    OBJ = 3
    PLY = 4
    KRL = 5


class HeatBoundary(enum.IntEnum):
    NEUMANN = 0
    DIRICHLET = 1
    AVERAGE = 2


class FieldKind(enum.IntEnum):
    GEODESIC = 0
    EQUALISED = 1


class SpacingKind(enum.IntEnum):
    INTERVAL = 0
    COUNT = 1


class OffsetMode(enum.IntEnum):
    CENTRE_VECTOR = 0
    SURFACE_NORMAL = 1
    CURVE_NORMAL = 2


class WeavePattern(enum.IntEnum):
    ZERO_ONE = 0
    ONE_ZERO = 1


class WeaveDensity(enum.IntEnum):
    FULL = 0
    BRACED = 1
    SPARSE = 2


class ResolutionKind(enum.IntEnum):
    SEGMENTS_AROUND_ROOT = 0
    EDGE_LENGTH = 1


class Prototype(enum.IntEnum):
    TWO_BRANCH = 0
    MULTI_BRANCH = 1
    MULTI_LEVEL = 2


class LengthUnit(enum.IntEnum):
    MILLIMETRE = 0
    CENTIMETRE = 1
    METRE = 2
    INCH = 3
    FOOT = 4


class OrderRules(enum.IntEnum):
    PRINTABLE = 0
    PAPER = 1


class RobotIssueKind(enum.IntEnum):
    OUT_OF_REACH = 0
    JOINT_LIMIT = 1
    NEAR_JOINT_LIMIT = 2
    WRIST_SINGULARITY = 3
    ELBOW_SINGULARITY = 4
    SHOULDER_SINGULARITY = 5
    CONFIGURATION_CHANGE = 6
    JOINT_SPEED = 7
    JOINT_STEP = 8
    NOZZLE_COLLISION = 9
    ARM_COLLISION = 10
    PLATE_COLLISION = 11


class IssueLevel(enum.IntEnum):
    WARNING = 0
    ERROR = 1


NONE = 0xFFFFFFFF  # APPG_NONE: no visit, strut, joint or node


class RobotSummary(ctypes.Structure):
    """appg_robot_summary: the placement and figures of a simulation (NaN: no such worst value)."""

    _fields_ = [
        ("feasible", c_uint32),
        ("automatic", c_uint32),
        ("base", c_double * 6),
        ("samples", c_size_t),
        ("reachable_share", c_double),
        ("config_changes_in_runs", c_size_t),
        ("config_changes_at_travels", c_size_t),
        ("worst_wrist_deg", c_double),
        ("worst_wrist_visit", c_uint32),
        ("worst_limit_margin_deg", c_double),
        ("worst_limit_visit", c_uint32),
        ("worst_limit_joint", c_uint32),
        ("max_speed_ratio", c_double),
        ("max_speed_visit", c_uint32),
        ("min_nozzle_clearance_mm", c_double),
        ("min_nozzle_visit", c_uint32),
        ("min_arm_clearance_mm", c_double),
        ("min_arm_visit", c_uint32),
        ("min_plate_clearance_mm", c_double),
        ("min_plate_visit", c_uint32),
        ("time_s", c_double),
        ("errors", c_size_t),
        ("warnings", c_size_t),
    ]


class RobotIssue(ctypes.Structure):
    """appg_robot_issue: one problem over a stretch of samples (kind: RobotIssueKind, level: IssueLevel)."""

    _fields_ = [
        ("kind", c_uint32),
        ("level", c_uint32),
        ("visit", c_uint32),
        ("strut", c_uint32),
        ("joint", c_uint32),
        ("other_strut", c_uint32),
        ("sample", c_uint32),
        ("first_sample", c_uint32),
        ("last_sample", c_uint32),
        ("margin", c_double),
    ]


class StructureFigures(ctypes.Structure):
    """appg_structure_figures: the verdict and the worst state of a structure check."""

    _fields_ = [
        ("pass_", c_uint32),
        ("tolerance", c_double),
        ("states", c_size_t),
        ("unstable", c_size_t),
        ("worst_mm", c_double),
        ("worst_node", c_uint32),
        ("worst_struts", c_size_t),
        ("seconds", c_double),
    ]


class StructureLayer(ctypes.Structure):
    """appg_structure_layer: one layer step's largest deflection and verdict."""

    _fields_ = [
        ("curve", c_uint32),
        ("branch", c_uint32),
        ("layer", c_uint32),
        ("max_displacement_mm", c_double),
        ("node", c_uint32),
        ("pass_", c_uint32),
    ]


_ERR = POINTER(POINTER(_Error))
_MESH = POINTER(_Mesh)
_D, _U = POINTER(c_double), POINTER(c_uint32)
_SZ = POINTER(c_size_t)


def _handle_type(name):
    """A distinct pointer type per handle type: ctypes refuses a handle passed where another belongs."""
    return POINTER(type(name, (ctypes.Structure,), {}))


_ENDS, _SOLVER, _FIELD, _LAYERS = (_handle_type(n) for n in ("_Ends", "_Solver", "_Field", "_Layers"))
_GRAPH, _ORDER, _LATTICE, _PATH = (_handle_type(n) for n in ("_Graph", "_Order", "_Lattice", "_Path"))
_TOKEN, _EXPORT = _handle_type("_CancelToken"), _handle_type("_Export")
_SIMULATION, _STRUCTURE = _handle_type("_Simulation"), _handle_type("_Structure")
_TEXT = POINTER(c_char)
PROGRESS_FN = ctypes.CFUNCTYPE(None, c_void_p, c_uint32, c_char_p, c_double)


class _Monitor(ctypes.Structure):
    """appg_monitor: the progress callback and cancel token of a long call."""

    _fields_ = [("progress", PROGRESS_FN), ("userdata", c_void_p), ("cancel", _TOKEN)]

# name: (restype, argtypes) for every function the binding calls.
_SIGNATURES = {
    "appg_error_status": (c_int32, [POINTER(_Error)]),
    "appg_error_message": (c_char_p, [POINTER(_Error)]),
    "appg_error_free": (None, [POINTER(_Error)]),
    "appg_test_panic": (c_int32, [_ERR]),
    "appg_status_str": (c_char_p, [c_int32]),
    "appg_version": (c_char_p, []),
    "appg_abi_version": (c_uint32, []),
    "appg_mesh_options_default": (MeshOptions, []),
    "appg_mesh_new": (c_int32, [_D, c_size_t, _U, c_size_t, _U, c_size_t, POINTER(MeshOptions), POINTER(_MESH), _ERR]),
    "appg_mesh_free": (None, [_MESH]),
    "appg_mesh_n_vertices": (c_int32, [_MESH, _SZ, _ERR]),
    "appg_mesh_n_triangles": (c_int32, [_MESH, _SZ, _ERR]),
    "appg_mesh_n_faces": (c_int32, [_MESH, _SZ, _ERR]),
    "appg_mesh_n_boundary_loops": (c_int32, [_MESH, _SZ, _ERR]),
    "appg_mesh_genus": (c_int32, [_MESH, POINTER(c_int64), _ERR]),
    "appg_mesh_positions": (c_int32, [_MESH, _D, c_size_t, _SZ, _ERR]),
    "appg_mesh_triangles": (c_int32, [_MESH, _U, c_size_t, _SZ, _ERR]),
    "appg_mesh_triangle_faces": (c_int32, [_MESH, _U, c_size_t, _SZ, _ERR]),
    "appg_mesh_boundary_loops": (c_int32, [_MESH, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_mesh_boundary_loop": (c_int32, [_MESH, c_size_t, POINTER(BoundaryLoop), _ERR]),
    "appg_mesh_warnings": (c_int32, [_MESH, POINTER(c_char), c_size_t, _SZ, _ERR]),
    "appg_mesh_load": (c_int32, [c_char_p, POINTER(MeshOptions), POINTER(_MESH), _ERR]),
    "appg_mesh_save": (c_int32, [_MESH, c_char_p, _ERR]),
    "appg_prototype_options_default": (PrototypeOptions, []),
    "appg_prototype_build": (c_int32, [c_uint32, POINTER(PrototypeOptions), POINTER(_Monitor), POINTER(_MESH), _ERR]),
    "appg_prototype_from_cyclic_skeleton": (c_int32, [_D, _D, _U, c_size_t, _U, c_size_t, POINTER(PrototypeOptions), POINTER(_Monitor), POINTER(_MESH), _ERR]),
    "appg_ends_select": (c_int32, [_MESH, c_int64, _U, c_size_t, _U, c_size_t, POINTER(_ENDS), _ERR]),
    "appg_ends_free": (None, [_ENDS]),
    "appg_ends_source": (c_int32, [_ENDS, _U, c_size_t, _SZ, _ERR]),
    "appg_ends_source_loop": (c_int32, [_ENDS, POINTER(c_int64), _ERR]),
    "appg_ends_sinks": (c_int32, [_ENDS, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_ends_warnings": (c_int32, [_ENDS, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_heat_options_default": (HeatOptions, []),
    "appg_heat_solver_new": (c_int32, [_MESH, POINTER(HeatOptions), POINTER(_Monitor), POINTER(_SOLVER), _ERR]),
    "appg_heat_solver_free": (None, [_SOLVER]),
    "appg_heat_solver_distance": (c_int32, [_SOLVER, _U, c_size_t, _D, c_size_t, _SZ, _ERR]),
    "appg_field_options_default": (FieldOptions, []),
    "appg_heat_solver_layer_field": (c_int32, [_SOLVER, _ENDS, POINTER(FieldOptions), POINTER(_Monitor), POINTER(_FIELD), _ERR]),
    "appg_layer_field_interval": (c_int32, [_FIELD, POINTER(c_double), _ERR]),
    "appg_layer_field_free": (None, [_FIELD]),
    "appg_layer_field_values": (c_int32, [_FIELD, _D, c_size_t, _SZ, _ERR]),
    "appg_layer_field_sink_values": (c_int32, [_FIELD, _D, c_size_t, _SZ, _ERR]),
    "appg_layer_field_sink_layers": (c_int32, [_FIELD, _U, c_size_t, _SZ, _ERR]),
    "appg_layer_field_warnings": (c_int32, [_FIELD, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_slice_options_default": (SliceOptions, []),
    "appg_layers_slice": (c_int32, [_MESH, _FIELD, POINTER(SliceOptions), POINTER(_Monitor), POINTER(_LAYERS), _ERR]),
    "appg_layers_slice_values": (
        c_int32,
        [_MESH, _D, c_size_t, c_double, POINTER(SliceOptions), POINTER(_Monitor), POINTER(_LAYERS), _ERR],
    ),
    "appg_layers_free": (None, [_LAYERS]),
    "appg_layers_n_curves": (c_int32, [_LAYERS, _SZ, _ERR]),
    "appg_layers_levels": (c_int32, [_LAYERS, _D, c_size_t, _SZ, _ERR]),
    "appg_layers_points": (c_int32, [_LAYERS, _D, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_layers_curves": (c_int32, [_LAYERS, POINTER(CurveInfo), c_size_t, _SZ, _ERR]),
    "appg_layers_warnings": (c_int32, [_LAYERS, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_layers_adjust": (c_int32, [_LAYERS, _GRAPH, _ORDER, POINTER(_LAYERS), _ERR]),
    "appg_graph_build": (c_int32, [_MESH, _D, c_size_t, _LAYERS, POINTER(_GRAPH), _ERR]),
    "appg_graph_free": (None, [_GRAPH]),
    "appg_graph_n_curves": (c_int32, [_GRAPH, _SZ, _ERR]),
    "appg_graph_edges": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_joints": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_branches": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_branch_parents": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_curve_paths": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_cycles": (c_int32, [_GRAPH, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_graph_report_json": (c_int32, [_GRAPH, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_graph_warnings": (c_int32, [_GRAPH, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_order_dfs": (c_int32, [_GRAPH, _LAYERS, POINTER(_ORDER), _ERR]),
    "appg_order_lfs": (c_int32, [_GRAPH, _LAYERS, POINTER(_ORDER), _ERR]),
    "appg_order_new": (c_int32, [_GRAPH, _LAYERS, _U, c_size_t, POINTER(_ORDER), _ERR]),
    "appg_order_validate": (c_int32, [_GRAPH, _U, c_size_t, c_uint32, _ERR]),
    "appg_order_from_branches": (c_int32, [_GRAPH, _LAYERS, _U, c_size_t, c_uint32, POINTER(_ORDER), _ERR]),
    "appg_order_next": (c_int32, [_GRAPH, _U, c_size_t, c_uint32, _U, c_size_t, _SZ, _ERR]),
    "appg_order_free": (None, [_ORDER]),
    "appg_order_curves": (c_int32, [_ORDER, _U, c_size_t, _SZ, _ERR]),
    "appg_order_jumps": (c_int32, [_ORDER, _U, c_size_t, _SZ, _ERR]),
    "appg_order_jump_travel": (c_int32, [_ORDER, POINTER(c_double), _ERR]),
    "appg_lattice_options_default": (LatticeOptions, []),
    "appg_lattice_build": (
        c_int32,
        [_MESH, _LAYERS, _GRAPH, _ORDER, POINTER(LatticeOptions), POINTER(_Monitor), POINTER(_LATTICE), _ERR],
    ),
    "appg_lattice_free": (None, [_LATTICE]),
    "appg_lattice_nodes": (c_int32, [_LATTICE, _D, c_size_t, _SZ, _ERR]),
    "appg_lattice_node_paths": (c_int32, [_LATTICE, _U, c_size_t, _SZ, _ERR]),
    "appg_lattice_struts": (c_int32, [_LATTICE, _U, c_size_t, _SZ, _ERR]),
    "appg_lattice_strut_kinds": (c_int32, [_LATTICE, _U, c_size_t, _SZ, _ERR]),
    "appg_lattice_joints": (c_int32, [_LATTICE, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_lattice_merges": (c_int32, [_LATTICE, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_lattice_warnings": (c_int32, [_LATTICE, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_path_options_default": (PathOptions, []),
    "appg_path_build": (c_int32, [_LATTICE, _GRAPH, _LAYERS, POINTER(PathOptions), POINTER(_Monitor), POINTER(_PATH), _ERR]),
    "appg_path_free": (None, [_PATH]),
    "appg_path_visits_xyz": (c_int32, [_PATH, _D, c_size_t, _SZ, _ERR]),
    "appg_path_visit_axes": (c_int32, [_PATH, _D, c_size_t, _SZ, _ERR]),
    "appg_path_visits": (c_int32, [_PATH, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_path_report_json": (c_int32, [_PATH, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_path_export": (c_int32, [_PATH, c_uint32, c_char_p, POINTER(_EXPORT), _ERR]),
    "appg_export_free": (None, [_EXPORT]),
    "appg_export_n_files": (c_int32, [_EXPORT, _SZ, _ERR]),
    "appg_export_file_name": (c_int32, [_EXPORT, c_size_t, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_export_file_text": (c_int32, [_EXPORT, c_size_t, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_export_write_dir": (c_int32, [_EXPORT, c_char_p, _ERR]),
    "appg_pipeline_run": (c_int32, [_MESH, c_char_p, POINTER(_Monitor), POINTER(_PATH), _ERR]),
    "appg_path_checks_json": (c_int32, [_PATH, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_robot_simulate": (c_int32, [_LATTICE, _PATH, c_char_p, POINTER(_Monitor), POINTER(_SIMULATION), _ERR]),
    "appg_simulation_free": (None, [_SIMULATION]),
    "appg_simulation_summary": (c_int32, [_SIMULATION, POINTER(RobotSummary), _ERR]),
    "appg_simulation_issues": (c_int32, [_SIMULATION, POINTER(RobotIssue), c_size_t, _SZ, _ERR]),
    "appg_simulation_joints": (c_int32, [_SIMULATION, _D, c_size_t, _SZ, _ERR]),
    "appg_simulation_visit_samples": (c_int32, [_SIMULATION, _U, c_size_t, _SZ, _ERR]),
    "appg_simulation_report_json": (c_int32, [_SIMULATION, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_simulation_export": (c_int32, [_SIMULATION, _PATH, c_uint32, c_char_p, POINTER(_EXPORT), _ERR]),
    "appg_structure_analyse": (c_int32, [_LATTICE, c_char_p, POINTER(_Monitor), POINTER(_STRUCTURE), _ERR]),
    "appg_structure_free": (None, [_STRUCTURE]),
    "appg_structure_summary": (c_int32, [_STRUCTURE, POINTER(StructureFigures), _ERR]),
    "appg_structure_layers": (c_int32, [_STRUCTURE, POINTER(StructureLayer), c_size_t, _SZ, _ERR]),
    "appg_structure_unsupported": (c_int32, [_STRUCTURE, c_size_t, _U, c_size_t, _SZ, _U, c_size_t, _SZ, _ERR]),
    "appg_structure_report_json": (c_int32, [_STRUCTURE, _TEXT, c_size_t, _SZ, _ERR]),
    "appg_cancel_token_new": (c_int32, [POINTER(_TOKEN), _ERR]),
    "appg_cancel_token_cancel": (c_int32, [_TOKEN, _ERR]),
    "appg_cancel_token_free": (None, [_TOKEN]),
}

_lib = None


def _library_name():
    if sys.platform == "win32":
        return "appg.dll"
    return "libappg.dylib" if sys.platform == "darwin" else "libappg.so"


def load(path=None):
    """Loads the native library (once) and checks its ABI generation; returns the ctypes.CDLL."""
    global _lib
    if _lib is not None:
        return _lib
    candidates = [path, os.environ.get("APPG_LIBRARY"), os.path.join(os.path.dirname(os.path.abspath(__file__)), _library_name())]
    chosen = next((c for c in candidates if c and os.path.isfile(c)), _library_name())
    lib = ctypes.CDLL(chosen)
    for name, (restype, argtypes) in _SIGNATURES.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    if lib.appg_abi_version() != ABI_VERSION:
        raise RuntimeError(f"{chosen} has ABI {lib.appg_abi_version()}, this binding needs {ABI_VERSION}")
    _lib = lib
    return lib


def _call(name, *args):
    """Calls `name(*args, &err)`; raises AppgError with the native message on failure."""
    lib = load()
    err = POINTER(_Error)()
    status = getattr(lib, name)(*args, byref(err))
    if status != Status.OK:
        raise _take(status, err)
    lib.appg_error_free(err)


def _take(status, err):
    lib = load()
    try:
        message = lib.appg_error_message(err).decode("utf-8") if err else "(no message)"
        return AppgError(status, lib.appg_status_str(status).decode("utf-8"), message)
    finally:
        lib.appg_error_free(err)


def version():
    return load().appg_version().decode("utf-8")


def abi_version():
    return load().appg_abi_version()


def status_name(status):
    return load().appg_status_str(int(status)).decode("utf-8")


def test_panic():
    """For tests of the panic boundary: raises the AppgError (PANIC) an internal bug gives."""
    _call("appg_test_panic")


# ---- arrays -------------------------------------------------------------------------------------

_UINT32 = "I" if array.array("I").itemsize == 4 else "L"


def _in(values, typecode, ctype):
    """(pointer, length) of a copy of `values` as a C array; NULL and 0 for None or empty."""
    if values is None:
        return None, 0
    try:
        data = array.array(typecode, values)
    except TypeError:  # e.g. a numpy array of another dtype: go element by element
        data = array.array(typecode, (v for v in values))
    if not data:
        return None, 0
    return (ctype * len(data)).from_buffer(data), len(data)


def _doubles(values):
    return _in(values, "d", c_double)


def _uints(values):
    return _in(values, _UINT32, c_uint32)


def _out(typecode, ctype, n):
    data = array.array(typecode, bytes(n * array.array(typecode).itemsize))
    return data, ((ctype * n).from_buffer(data) if n else None)


def _needed(name, handle, *inputs):
    """The length a buffer result needs (the first call of the two-call buffer pattern)."""
    lib = load()
    n = c_size_t()
    err = POINTER(_Error)()
    status = getattr(lib, name)(handle, *inputs, None, 0, byref(n), byref(err))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        raise _take(status, err)
    lib.appg_error_free(err)
    return n.value


def _read(name, handle, typecode, ctype, *inputs):
    """The two-call buffer pattern: ask for the length, then fill an array of exactly that length.
    `inputs`: arguments between the handle and the buffer."""
    n = _needed(name, handle, *inputs)
    data, buf = _out(typecode, ctype, n)
    _call(name, handle, *inputs, buf, n, byref(c_size_t()))
    return data


def _read_structs(name, handle, ctype):
    """An array of C structs through the two-call buffer pattern."""
    n = _needed(name, handle)
    data = (ctype * n)()
    _call(name, handle, data, n, byref(c_size_t()))
    return list(data)


def _read_groups(name, handle, typecode, ctype):
    """A values + offsets result as a list of arrays (group i = values[offsets[i]:offsets[i + 1]])."""
    values, offsets = _read_pair(name, handle, typecode, ctype, _UINT32, c_uint32)
    return [values[offsets[i] : offsets[i + 1]] for i in range(len(offsets) - 1)]


def _read_pair(name, handle, typecode, ctype, typecode2, ctype2, *inputs):
    """A result in two buffers written together (values + offsets, or two parallel arrays).
    `inputs`: arguments between the handle and the buffers."""
    lib = load()
    nv, no = c_size_t(), c_size_t()
    err = POINTER(_Error)()
    status = getattr(lib, name)(handle, *inputs, None, 0, byref(nv), None, 0, byref(no), byref(err))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        raise _take(status, err)
    lib.appg_error_free(err)
    values, vbuf = _out(typecode, ctype, nv.value)
    second, sbuf = _out(typecode2, ctype2, no.value)
    _call(name, handle, *inputs, vbuf, nv.value, byref(nv), sbuf, no.value, byref(no))
    return values, second


def _text(name, handle, *inputs):
    """A NUL-terminated UTF-8 result as str."""
    return _read(name, handle, "b", c_char, *inputs).tobytes().rstrip(b"\0").decode("utf-8")


def _settings_json(settings):
    """Export settings as NUL-terminated UTF-8 JSON, from a dict or from JSON text."""
    return (settings if isinstance(settings, str) else json.dumps(settings)).encode("utf-8")


def points(xyz):
    """(x, y, z) tuples from flat triples."""
    return [tuple(xyz[i : i + 3]) for i in range(0, len(xyz), 3)]


# ---- handles ------------------------------------------------------------------------------------


class _Handle:
    _free = None  # name of the appg_*_free function
    _ptr = None  # stays None when construction failed

    def __init__(self, ptr):
        self._ptr = ptr
        self._lib = load()  # kept so that a late __del__ can still free

    def close(self):
        if self._ptr:
            getattr(self._lib, self._free)(self._ptr)
            self._ptr = type(self._ptr)()  # NULL of the same pointer type

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()

    @property
    def _as_parameter_(self):
        # A closed handle goes as NULL: the library refuses it with NULL_ARGUMENT.
        return self._ptr


class Mesh(_Handle):
    """A validated, open, oriented triangle mesh (appg_mesh); immutable and thread-safe."""

    _free = "appg_mesh_free"

    def __init__(self, xyz, indices, face_sizes, options=None):
        """3 doubles per vertex, the faces' vertex indices and each face's size (3, 4 or more;
        Rhino's triangles A, B, C, C are triangles); `options` a MeshOptions (unit, weld)."""
        x, nx = _doubles(xyz)
        if nx % 3:
            raise ValueError(f"xyz holds {nx} numbers, not a multiple of 3")
        i, ni = _uints(indices)
        s, ns = _uints(face_sizes)
        out = _MESH()
        _call("appg_mesh_new", x, nx // 3, i, ni, s, ns, _ref(options), byref(out))
        super().__init__(out)

    @classmethod
    def from_triangles(cls, xyz, triangles):
        triangles = list(triangles)
        return cls(xyz, triangles, [3] * (len(triangles) // 3))

    def _count(self, name, ctype=c_size_t):
        n = ctype()
        _call(name, self, byref(n))
        return n.value

    @property
    def n_vertices(self):
        return self._count("appg_mesh_n_vertices")

    @property
    def n_triangles(self):
        return self._count("appg_mesh_n_triangles")

    @property
    def n_faces(self):
        return self._count("appg_mesh_n_faces")

    @property
    def n_boundary_loops(self):
        return self._count("appg_mesh_n_boundary_loops")

    @property
    def genus(self):
        return self._count("appg_mesh_genus", c_int64)

    def positions(self):
        return _read("appg_mesh_positions", self, "d", c_double)

    def triangles(self):
        return _read("appg_mesh_triangles", self, _UINT32, c_uint32)

    def triangle_faces(self):
        return _read("appg_mesh_triangle_faces", self, _UINT32, c_uint32)

    def boundary_loops(self):
        return _read_groups("appg_mesh_boundary_loops", self, _UINT32, c_uint32)

    def boundary_loop(self, index):
        info = BoundaryLoop()
        _call("appg_mesh_boundary_loop", self, index, byref(info))
        return info

    def warnings(self):
        return _text("appg_mesh_warnings", self)

    @classmethod
    def prototype(cls, preset, options=None, monitor=None):
        """One of the paper's prototypes (a Prototype); `options` a PrototypeOptions (None: the
        defaults), `monitor` a Monitor for progress and cancel."""
        options = options or PrototypeOptions.default()
        return _make(cls, _MESH, "appg_prototype_build", int(preset), byref(options), _monitor(monitor))

    @classmethod
    def two_branch(cls, options=None, monitor=None):
        """The two-branch prototype (paper Fig. 1a)."""
        return cls.prototype(Prototype.TWO_BRANCH, options, monitor)

    @classmethod
    def multi_branch(cls, options=None, monitor=None):
        return cls.prototype(Prototype.MULTI_BRANCH, options, monitor)

    @classmethod
    def multi_level(cls, options=None, monitor=None):
        return cls.prototype(Prototype.MULTI_LEVEL, options, monitor)

    @classmethod
    def from_skeleton(cls, xyz, radii, parents, links=(), options=None, monitor=None):
        """A tube around a skeleton: node i at xyz[3i:3i+3] with tube radius radii[i] and parent
        node parents[i] (before it; the root's is ignored); `links` pairs (from, to) flattened,
        each an extra segment closing a cycle (branches rejoining, a handle)."""
        x, nx = _doubles(xyz)
        r, nr = _doubles(radii)
        p, n_nodes = _uints(parents)
        k, nk = _uints(links)
        if nx != 3 * n_nodes or nr != n_nodes or nk % 2:
            raise ValueError(f"{n_nodes} parents need {3 * n_nodes} coordinates and {n_nodes} radii (got {nx}, {nr}); links come in pairs (got {nk} values)")
        options = options or PrototypeOptions.default()
        return _make(cls, _MESH, "appg_prototype_from_cyclic_skeleton", x, r, p, n_nodes, k, nk // 2, byref(options), _monitor(monitor))

    @classmethod
    def load(cls, path, options=None):
        """A mesh read from an .obj, .ply or .stl file; `options` a MeshOptions (unit, weld)."""
        return _make(cls, _MESH, "appg_mesh_load", os.fsencode(path), _ref(options))

    def save(self, path):
        """Writes the mesh as .obj, .ply or .stl, by the extension of `path`."""
        _call("appg_mesh_save", self, os.fsencode(path))



def _ref(options):
    """A pointer to an options struct, or NULL for the library's defaults."""
    return None if options is None else byref(options)


class Monitor:
    """Progress and cancel for one long call: `progress(stage, name, fraction)` (fraction 0 as a
    stage starts, up to 1 within it) and a CancelToken; pass it as `monitor=`. An exception the
    callback raises cancels the call, and `check()` re-raises it after the call."""

    def __init__(self, progress=None, cancel=None):
        self.progress, self.cancel, self.raised = progress, cancel, []
        self._callback = PROGRESS_FN(self._report)  # kept alive as long as the monitor
        self.struct = _Monitor(self._callback, None, cancel._ptr if cancel is not None else None)

    def _report(self, _userdata, stage, name, fraction):
        if self.progress is None or self.raised:
            return
        try:
            self.progress(stage, name.decode("utf-8"), fraction)
        except BaseException as e:  # noqa: B036 -- must not unwind through the library
            self.raised.append(e)
            if self.cancel is not None:
                self.cancel.cancel()

    def check(self):
        if self.raised:
            raise self.raised[0]


def _monitor(monitor):
    return None if monitor is None else byref(monitor.struct)


def _make(cls, ptr_type, name, *args, keep=()):
    """Calls `name(*args, &out, &err)` and wraps `out` in a `cls`; `keep`: handles it depends on."""
    out = ptr_type()
    _call(name, *args, byref(out))
    obj = cls.__new__(cls)
    _Handle.__init__(obj, out)
    obj._keep = keep
    return obj


class Ends(_Handle):
    """The chosen source and sinks (appg_ends). Source: `source_vertices` if given, else boundary loop
    `source_loop`, else (-1) the lowest loop; sinks: `sink_vertices` if given, else the other loops."""

    _free = "appg_ends_free"

    def __init__(self, mesh, source_loop=-1, source_vertices=None, sink_vertices=None):
        sv, nsv = _uints(source_vertices)
        kv, nkv = _uints(sink_vertices)
        out = _ENDS()
        _call("appg_ends_select", mesh, source_loop, sv, nsv, kv, nkv, byref(out))
        super().__init__(out)

    def source(self):
        return _read("appg_ends_source", self, _UINT32, c_uint32)

    @property
    def source_loop(self):
        n = c_int64()
        _call("appg_ends_source_loop", self, byref(n))
        return n.value

    def sinks(self):
        return _read_groups("appg_ends_sinks", self, _UINT32, c_uint32)

    def warnings(self):
        return _text("appg_ends_warnings", self)


class HeatSolver(_Handle):
    """The heat method factorised once for a mesh (appg_heat_solver); solve any number of times."""

    _free = "appg_heat_solver_free"

    def __init__(self, mesh, options=None, monitor=None):
        options = options or HeatOptions.default()
        out = _SOLVER()
        _call("appg_heat_solver_new", mesh, byref(options), _monitor(monitor), byref(out))
        super().__init__(out)
        self._n = mesh.n_vertices

    def distance(self, sources):
        s, ns = _uints(sources)
        data, buf = _out("d", c_double, self._n)
        n = c_size_t()
        _call("appg_heat_solver_distance", self, s, ns, buf, self._n, byref(n))
        return data[: n.value]

    def layer_field(self, ends, options=None, monitor=None):
        """The field from `ends`' source to its sinks (FieldOptions; default: equalised, 20 mm
        layers, as the pipeline)."""
        options = options or FieldOptions.default()
        return _make(LayerField, _FIELD, "appg_heat_solver_layer_field", self, ends, byref(options), _monitor(monitor), keep=(ends,))


class LayerField(_Handle):
    """One value per vertex (mm, 0 on the source) with per-sink figures (appg_layer_field)."""

    _free = "appg_layer_field_free"

    def values(self):
        return _read("appg_layer_field_values", self, "d", c_double)

    def sink_values(self):
        return _read("appg_layer_field_sink_values", self, "d", c_double)

    def sink_layers(self):
        return _read("appg_layer_field_sink_layers", self, _UINT32, c_uint32)

    def warnings(self):
        return _text("appg_layer_field_warnings", self)

    @property
    def interval(self):
        """The distance between layers (mm) the spacing resolved to: the sinks sit on its multiples."""
        v = c_double()
        _call("appg_layer_field_interval", self, byref(v))
        return v.value


class Layers(_Handle):
    """Printing layers, iso-curves of a field (appg_layers). Layers.slice(mesh, field) makes them."""

    _free = "appg_layers_free"

    @classmethod
    def slice(cls, mesh, field, options=None, monitor=None):
        """The layers of a LayerField, at the interval it resolved."""
        options = options or SliceOptions.default()
        return _make(cls, _LAYERS, "appg_layers_slice", mesh, field, byref(options), _monitor(monitor), keep=(mesh, field))

    @classmethod
    def slice_values(cls, mesh, values, interval, options=None, monitor=None):
        """The layers of any per-vertex field `values` (e.g. an edited LayerField.values()) every `interval`."""
        options = options or SliceOptions.default()
        f, nf = _doubles(values)
        return _make(cls, _LAYERS, "appg_layers_slice_values", mesh, f, nf, interval, byref(options), _monitor(monitor), keep=(mesh,))

    @property
    def n_curves(self):
        n = c_size_t()
        _call("appg_layers_n_curves", self, byref(n))
        return n.value

    def levels(self):
        return _read("appg_layers_levels", self, "d", c_double)

    def points(self):
        """Per curve, its (x, y, z) points; points[0] is the seam."""
        xyz, offsets = _read_pair("appg_layers_points", self, "d", c_double, _UINT32, c_uint32)
        return [points(xyz[3 * offsets[i] : 3 * offsets[i + 1]]) for i in range(len(offsets) - 1)]

    def curves(self):
        n = self.n_curves
        infos = (CurveInfo * n)()
        got = c_size_t()
        _call("appg_layers_curves", self, infos, n, byref(got))
        return list(infos[: got.value])

    def warnings(self):
        return _text("appg_layers_warnings", self)

    def adjust(self, graph, order):
        """New layers with seams aligned and orientations agreed along `order` (Algorithm 3)."""
        return _make(Layers, _LAYERS, "appg_layers_adjust", self, graph, order, keep=(self, graph, order))


class Graph(_Handle):
    """The graph of curves (appg_graph) of layers sliced from `field` on `mesh`."""

    _free = "appg_graph_free"

    def __init__(self, mesh, field, layers):
        f, nf = _doubles(field)
        out = _GRAPH()
        _call("appg_graph_build", mesh, f, nf, layers, byref(out))
        super().__init__(out)
        self._keep = (layers,)

    @property
    def n_curves(self):
        n = c_size_t()
        _call("appg_graph_n_curves", self, byref(n))
        return n.value

    def edges(self):
        flat = _read("appg_graph_edges", self, _UINT32, c_uint32)
        return [tuple(flat[i : i + 2]) for i in range(0, len(flat), 2)]

    def joints(self):
        return _read("appg_graph_joints", self, _UINT32, c_uint32)

    def branches(self):
        return _read_groups("appg_graph_branches", self, _UINT32, c_uint32)

    def branch_parents(self):
        return _read("appg_graph_branch_parents", self, _UINT32, c_uint32)

    def curve_paths(self):
        """For each curve its DataTree path (branch, layer)."""
        flat = _read("appg_graph_curve_paths", self, _UINT32, c_uint32)
        return [tuple(flat[i : i + 2]) for i in range(0, len(flat), 2)]

    def cycles(self):
        return _read_groups("appg_graph_cycles", self, _UINT32, c_uint32)

    def report(self):
        return json.loads(_text("appg_graph_report_json", self))

    def warnings(self):
        return _text("appg_graph_warnings", self)


class Order(_Handle):
    """A printing order of the curves (appg_order): Order.dfs / Order.lfs, or Order(graph, layers,
    curves) from an edited sequence (check it with Order.validate)."""

    _free = "appg_order_free"

    def __init__(self, graph, layers, curves):
        c, nc = _uints(curves)
        out = _ORDER()
        _call("appg_order_new", graph, layers, c, nc, byref(out))
        super().__init__(out)
        self._keep = (graph, layers)

    @classmethod
    def dfs(cls, graph, layers):
        return _make(cls, _ORDER, "appg_order_dfs", graph, layers, keep=(graph, layers))

    @classmethod
    def lfs(cls, graph, layers):
        return _make(cls, _ORDER, "appg_order_lfs", graph, layers, keep=(graph, layers))

    @classmethod
    def from_branches(cls, graph, layers, branches, rules=None):
        """The order printing `branches` (branch indices, as a designer edits them) one after the
        other, each bottom-up; refused (TOPOLOGY) when not valid by `rules` (OrderRules)."""
        b, nb = _uints(branches)
        rules = OrderRules.PRINTABLE if rules is None else rules
        return _make(cls, _ORDER, "appg_order_from_branches", graph, layers, b, nb, int(rules), keep=(graph, layers))

    @staticmethod
    def validate(graph, curves, rules=None):
        """Raises AppgError (TOPOLOGY) naming the position at fault unless `curves` is valid by
        `rules` (OrderRules.PRINTABLE, what every stage requires, or PAPER; default PAPER)."""
        c, nc = _uints(curves)
        _call("appg_order_validate", graph, c, nc, int(OrderRules.PAPER if rules is None else rules))

    @staticmethod
    def next_curves(graph, prefix, rules=None):
        """The curves that may be printed right after `prefix` by `rules` (default PRINTABLE)."""
        c, nc = _uints(prefix)
        rules = OrderRules.PRINTABLE if rules is None else rules
        return _read("appg_order_next", graph, _UINT32, c_uint32, c, nc, int(rules))

    def curves(self):
        return _read("appg_order_curves", self, _UINT32, c_uint32)

    def jumps(self):
        return _read("appg_order_jumps", self, _UINT32, c_uint32)

    @property
    def jump_travel(self):
        v = c_double()
        _call("appg_order_jump_travel", self, byref(v))
        return v.value


class Lattice(_Handle):
    """The woven lattice (appg_lattice) over adjusted layers; `mesh` only for the surface-normal offset."""

    _free = "appg_lattice_free"

    def __init__(self, layers, graph, order, options=None, mesh=None, monitor=None):
        options = options or LatticeOptions.default()
        out = _LATTICE()
        _call("appg_lattice_build", mesh, layers, graph, order, byref(options), _monitor(monitor), byref(out))
        super().__init__(out)
        self._keep = (layers, graph, order)

    def nodes(self):
        return points(_read("appg_lattice_nodes", self, "d", c_double))

    def node_paths(self):
        """Per node (branch, layer, k, external)."""
        flat = _read("appg_lattice_node_paths", self, _UINT32, c_uint32)
        return [tuple(flat[i : i + 4]) for i in range(0, len(flat), 4)]

    def struts(self):
        flat = _read("appg_lattice_struts", self, _UINT32, c_uint32)
        return [tuple(flat[i : i + 2]) for i in range(0, len(flat), 2)]

    def strut_kinds(self):
        return [StrutKind(k) for k in _read("appg_lattice_strut_kinds", self, _UINT32, c_uint32)]

    def joints(self):
        """Per joint: the parent curve, then the first curve of each child branch."""
        return _read_groups("appg_lattice_joints", self, _UINT32, c_uint32)

    def merges(self):
        """Per merge (cyclic inputs): the merged curve, then each top curve merging into it."""
        return _read_groups("appg_lattice_merges", self, _UINT32, c_uint32)

    def warnings(self):
        """What the build left out and why, one finding per line (a layer too short for any ring)."""
        return _text("appg_lattice_warnings", self)


class Path(_Handle):
    """The printing path (appg_path): node visits with tool axes, and its printability report."""

    _free = "appg_path_free"

    def __init__(self, lattice, graph, layers, options=None, monitor=None):
        options = options or PathOptions.default()
        out = _PATH()
        _call("appg_path_build", lattice, graph, layers, byref(options), _monitor(monitor), byref(out))
        super().__init__(out)
        self._keep = (lattice, graph, layers)

    @classmethod
    def pipeline(cls, mesh, options=None, progress=None, cancel=None, fractions=False):
        """The whole pipeline in one call. `options`: a dict of pipeline options (missing: defaults);
        `progress(stage, name)` is called as each stage starts, or with `fractions=True`
        `progress(stage, name, fraction)` also inside the long stages (fraction up to 1). `cancel`
        (a CancelToken) is polled at each report: once set, from the callback or another thread,
        the run raises AppgError(CANCELLED) within the running stage. An exception the callback
        raises stops the run the same way and is re-raised."""
        token = cancel if cancel is not None else CancelToken()

        def report(stage, name, fraction):
            if progress is not None and (fractions or fraction == 0.0):
                progress(stage, name, *((fraction,) if fractions else ()))

        monitor = Monitor(report, token)
        text = None if options is None else json.dumps(options).encode("utf-8")
        try:
            path = _make(cls, _PATH, "appg_pipeline_run", mesh, text, _monitor(monitor))
        except AppgError:
            monitor.check()
            raise
        finally:
            if cancel is None:
                token.close()
        if monitor.raised:
            path.close()
            monitor.check()
        return path

    def export(self, fmt, settings=None):
        """The path exported in an ExportFormat, as an Export (its files: name and text). `settings`:
        the robot and printer settings, a dict or JSON text {"krl": {...}, "rapid": {...}, "gcode":
        {...}}; None for the defaults."""
        text = None if settings is None else _settings_json(settings)
        return _make(Export, _EXPORT, "appg_path_export", self, int(fmt), text)

    def visits_xyz(self):
        return points(_read("appg_path_visits_xyz", self, "d", c_double))

    def visit_axes(self):
        return points(_read("appg_path_visit_axes", self, "d", c_double))

    def visits(self):
        """(nodes, kinds): per visit the lattice node and the StrutKind of the move into it."""
        nodes, kinds = _read_pair("appg_path_visits", self, _UINT32, c_uint32, _UINT32, c_uint32)
        return nodes, [StrutKind(k) for k in kinds]

    def report(self):
        """{"printability": ..., "figures": ...}"""
        return json.loads(_text("appg_path_report_json", self))

    def checks(self):
        """{"robot": ..., "structure": ...}: what Path.pipeline checked after the path when its
        options had "robot" / "structure" (None where not asked, and for a Path built by stage)."""
        return json.loads(_text("appg_path_checks_json", self))


def _options_json(options):
    """Stage options as NUL-terminated UTF-8 JSON from a dict or JSON text; None for the defaults."""
    return None if options is None else _settings_json(options)


class Simulation(_Handle):
    """The path simulated on a robot cell (appg_simulation). `options`: the robot cell options as
    a dict or JSON text (docs/options.md, "Robot cell options"; None: the KR6 R900 sixx with
    automatic placement)."""

    _free = "appg_simulation_free"

    def __init__(self, lattice, path, options=None, monitor=None):
        out = _SIMULATION()
        _call("appg_robot_simulate", lattice, path, _options_json(options), _monitor(monitor), byref(out))
        super().__init__(out)

    def summary(self):
        s = RobotSummary()
        _call("appg_simulation_summary", self, byref(s))
        return s

    def issues(self):
        return _read_structs("appg_simulation_issues", self, RobotIssue)

    def joints(self):
        """A1..A6 (deg) per sample, as 6-tuples."""
        q = _read("appg_simulation_joints", self, "d", c_double)
        return [tuple(q[i : i + 6]) for i in range(0, len(q), 6)]

    def visit_samples(self):
        return _read("appg_simulation_visit_samples", self, _UINT32, c_uint32)

    def report(self):
        return json.loads(_text("appg_simulation_report_json", self))

    def export(self, path, format, settings=None):
        """The path it simulated in `format` as simulated (KRL and RAPID: the simulated programs), as an Export."""
        text = None if settings is None else _settings_json(settings)
        return _make(Export, _EXPORT, "appg_simulation_export", self, path, int(format), text)


class Structure(_Handle):
    """The stiffness check of every printed state of a lattice (appg_structure). `options`: the
    structure options as a dict or JSON text (docs/options.md, "Structure options"; None: PLA,
    1.5 mm)."""

    _free = "appg_structure_free"

    def __init__(self, lattice, options=None, monitor=None):
        out = _STRUCTURE()
        _call("appg_structure_analyse", lattice, _options_json(options), _monitor(monitor), byref(out))
        super().__init__(out)

    def summary(self):
        s = StructureFigures()
        _call("appg_structure_summary", self, byref(s))
        return s

    def layers(self):
        return _read_structs("appg_structure_layers", self, StructureLayer)

    def unsupported(self, state):
        """The pieces without support in state `state`, each a list of nodes."""
        values, offsets = _read_pair("appg_structure_unsupported", self, _UINT32, c_uint32, _UINT32, c_uint32, state)
        return [list(values[offsets[i] : offsets[i + 1]]) for i in range(len(offsets) - 1)]

    def report(self):
        return json.loads(_text("appg_structure_report_json", self))



class Export(_Handle):
    """The files of one export (appg_export), generated once: files() gives (name, text) pairs,
    write(directory) writes them (a KRL export removes the stale part files of a longer one)."""

    _free = "appg_export_free"

    def files(self):
        n = c_size_t()
        _call("appg_export_n_files", self, byref(n))
        return [(_text("appg_export_file_name", self, i), _text("appg_export_file_text", self, i)) for i in range(n.value)]

    def text(self):
        """The text of a one-file export."""
        (_, text), = self.files()
        return text

    def write(self, directory):
        _call("appg_export_write_dir", self, os.fsencode(directory))


class CancelToken(_Handle):
    """A flag that stops a Path.pipeline run (appg_cancel_token); cancel() may be called from any thread."""

    _free = "appg_cancel_token_free"

    def __init__(self):
        out = _TOKEN()
        _call("appg_cancel_token_new", byref(out))
        super().__init__(out)

    def cancel(self):
        _call("appg_cancel_token_cancel", self)
