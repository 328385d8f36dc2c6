"""Tests of the ctypes binding against the reference file tests/hosts.rs writes (`key v1 v2 ...` lines,
what the Rust library computes on the same input).

    APPG_REFERENCE=<reference.txt> APPG_LIBRARY=<path of libappg.so> python3 test_appg.py
(or pytest). Without APPG_REFERENCE the tests are skipped: run them through `cargo test --test hosts`.
"""

import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import appg  # noqa: E402
from appg import AppgError, Mesh, Status  # noqa: E402


def read_reference(path):
    ref = {}
    with open(path) as f:
        for line in f:
            key, *values = line.split()
            ref[key] = [float(v) for v in values]
    return ref


REF = read_reference(os.environ["APPG_REFERENCE"]) if "APPG_REFERENCE" in os.environ else None


def ints(key):
    return [int(v) for v in REF[key]]


def one(key):
    (v,) = REF[key]
    return v


def make_mesh():
    return Mesh(REF["mesh.xyz"], ints("mesh.indices"), ints("mesh.face_sizes"))


@unittest.skipIf(REF is None, "APPG_REFERENCE is not set (run through cargo test --test hosts)")
class BindingTest(unittest.TestCase):
    def assertRaisesAppg(self, status, needle, fn, *args):
        with self.assertRaises(AppgError) as cm:
            fn(*args)
        e = cm.exception
        self.assertEqual(e.status, status, e.message)
        self.assertIn(needle, e.message)
        self.assertEqual(e.status_name, "APPG_STATUS_" + status.name)
        return e


class Core(BindingTest):
    def test_versions(self):
        self.assertEqual(appg.abi_version(), one("abi_version"))
        self.assertRegex(appg.version(), r"^\d+\.\d+\.\d+")
        self.assertEqual(appg.status_name(Status.TOPOLOGY), "APPG_STATUS_TOPOLOGY")

    def test_panic_comes_back_as_status(self):
        self.assertRaisesAppg(Status.PANIC, "appg_debug_panic was called", appg.debug_panic)
        self.assertEqual(appg.version(), appg.version())  # the process goes on


class MeshTest(BindingTest):
    def test_counts_and_arrays_match_rust(self):
        with make_mesh() as m:
            self.assertEqual(m.n_vertices, one("mesh.n_vertices"))
            self.assertEqual(m.n_triangles, one("mesh.n_triangles"))
            self.assertEqual(m.n_faces, one("mesh.n_faces"))
            self.assertEqual(m.n_boundary_loops, one("mesh.n_boundary_loops"))
            self.assertEqual(m.genus, 0)
            self.assertEqual(list(m.positions()), REF["mesh.xyz"])  # bit-exact round trip
            self.assertEqual(list(m.triangles()), ints("mesh.triangles"))
            self.assertEqual(list(m.triangle_faces()), ints("mesh.triangle_faces"))
            self.assertEqual(len(appg.points(m.positions())), m.n_vertices)
            self.assertEqual(m.warnings(), "")

    def test_boundary_loops_match_rust(self):
        with make_mesh() as m:
            loops = m.boundary_loops()
            self.assertEqual([v for loop in loops for v in loop], ints("mesh.loop_vertices"))
            offsets = ints("mesh.loop_offsets")
            self.assertEqual([len(loop) for loop in loops], [b - a for a, b in zip(offsets, offsets[1:])])
            for i, loop in enumerate(loops):
                info = m.boundary_loop(i)
                self.assertEqual(info.perimeter, REF["mesh.loop_perimeters"][i])
                self.assertEqual(info.n_vertices, len(loop))
                self.assertAlmostEqual(abs(info.normal[2]), 1.0, places=9)
            self.assertRaisesAppg(Status.INVALID_ARGUMENT, f"boundary loop {len(loops)} does not exist", m.boundary_loop, len(loops))

    def test_malformed_meshes_raise_with_the_native_message(self):
        xyz, idx, sizes = REF["mesh.xyz"], ints("mesh.indices"), ints("mesh.face_sizes")
        bad = list(idx)
        bad[17] = 9001
        self.assertRaisesAppg(Status.INVALID_MESH, f"face 4 uses vertex 9001, but the mesh has {len(xyz) // 3} vertices", Mesh, xyz, bad, sizes)
        nan = list(xyz)
        nan[3 * 5 + 1] = math.nan
        self.assertRaisesAppg(Status.INVALID_MESH, "vertex 5 has a non-finite", Mesh, nan, idx, sizes)
        self.assertRaisesAppg(Status.INVALID_MESH, f"add up to {len(idx)} indices, but {len(idx) - 1}", Mesh, xyz, idx[:-1], sizes)
        self.assertRaisesAppg(Status.INVALID_MESH, "no vertices", Mesh, [], idx, sizes)
        tet = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
        self.assertRaisesAppg(Status.INVALID_MESH, "closed", Mesh.from_triangles, tet, [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2])
        fan = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1]
        self.assertRaisesAppg(Status.INVALID_MESH, "non-manifold edge (0, 1)", Mesh.from_triangles, fan, [0, 1, 2, 1, 0, 3, 0, 1, 4])
        with self.assertRaises(OverflowError):  # ctypes refuses a negative index before the library sees it
            Mesh(xyz, [-1] + idx[1:], sizes)
        with self.assertRaises(ValueError):
            Mesh(xyz[:-1], idx, sizes)

    def test_unreferenced_vertex_is_a_warning(self):
        with Mesh(REF["mesh.xyz"] + [9.0, 9.0, 9.0], ints("mesh.indices"), ints("mesh.face_sizes")) as m:
            self.assertIn(f"used by no face (first: vertex {m.n_vertices - 1})", m.warnings())

    def test_closed_handle_is_refused(self):
        m = make_mesh()
        m.close()
        m.close()  # idempotent
        self.assertRaisesAppg(Status.NULL_ARGUMENT, "`mesh` is NULL", lambda: m.n_vertices)


if __name__ == "__main__":
    unittest.main(verbosity=1)
