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
import os
import sys
from ctypes import POINTER, byref, c_char, c_char_p, c_double, c_int32, c_int64, c_size_t, c_uint32, c_void_p

ABI_VERSION = 1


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


_ERR = POINTER(POINTER(_Error))
_MESH = POINTER(_Mesh)
_D, _U = POINTER(c_double), POINTER(c_uint32)
_SZ = POINTER(c_size_t)

# name: (restype, argtypes) for every function the binding calls.
_SIGNATURES = {
    "appg_error_status": (c_int32, [POINTER(_Error)]),
    "appg_error_message": (c_char_p, [POINTER(_Error)]),
    "appg_error_free": (None, [POINTER(_Error)]),
    "appg_debug_panic": (c_int32, [_ERR]),
    "appg_status_str": (c_char_p, [c_int32]),
    "appg_version": (c_char_p, []),
    "appg_abi_version": (c_uint32, []),
    "appg_mesh_new": (c_int32, [_D, c_size_t, _U, c_size_t, _U, c_size_t, POINTER(_MESH), _ERR]),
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


def debug_panic():
    """For tests of the panic boundary: raises the AppgError (PANIC) an internal bug gives."""
    _call("appg_debug_panic")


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


def _read(name, handle, typecode, ctype):
    """The two-call buffer pattern: ask for the length, then fill an array of exactly that length."""
    lib = load()
    n = c_size_t()
    err = POINTER(_Error)()
    status = getattr(lib, name)(handle, None, 0, byref(n), byref(err))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        raise _take(status, err)
    lib.appg_error_free(err)
    data, buf = _out(typecode, ctype, n.value)
    _call(name, handle, buf, n.value, byref(n))
    return data


def _read_groups(name, handle, typecode, ctype):
    """A values + offsets result as a list of arrays (group i = values[offsets[i]:offsets[i + 1]])."""
    lib = load()
    nv, no = c_size_t(), c_size_t()
    err = POINTER(_Error)()
    status = getattr(lib, name)(handle, None, 0, byref(nv), None, 0, byref(no), byref(err))
    if status not in (Status.OK, Status.BUFFER_TOO_SMALL):
        raise _take(status, err)
    lib.appg_error_free(err)
    values, vbuf = _out(typecode, ctype, nv.value)
    offsets, obuf = _out(_UINT32, c_uint32, no.value)
    _call(name, handle, vbuf, nv.value, byref(nv), obuf, no.value, byref(no))
    return [values[offsets[i] : offsets[i + 1]] for i in range(len(offsets) - 1)]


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

    def __init__(self, xyz, indices, face_sizes):
        """3 doubles per vertex, the faces' vertex indices and each face's size (3, 4 or more)."""
        x, nx = _doubles(xyz)
        if nx % 3:
            raise ValueError(f"xyz holds {nx} numbers, not a multiple of 3")
        i, ni = _uints(indices)
        s, ns = _uints(face_sizes)
        out = _MESH()
        _call("appg_mesh_new", x, nx // 3, i, ni, s, ns, byref(out))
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
        text = _read("appg_mesh_warnings", self, "b", c_char)
        return text.tobytes().rstrip(b"\0").decode("utf-8")
