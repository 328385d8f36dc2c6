"""Tests of the ctypes binding against the reference file tests/hosts.rs writes (`key v1 v2 ...` lines,
what the Rust library computes on the same input).

    APPG_REFERENCE=<reference.txt> APPG_LIBRARY=<path of libappg.so> python3 test_appg.py
(or pytest). Without APPG_REFERENCE the tests are skipped: run them through `cargo test --test hosts`.
"""

import ctypes
import math
import os
import struct
import sys
import tempfile
import threading
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import appg  # noqa: E402
from appg import AppgError, Ends, ExportFormat, Graph, HeatSolver, Lattice, Layers, Mesh, Order, Path, Status, StrutKind  # noqa: E402


def read_reference(path):
    ref = {}
    with open(path) as f:
        for line in f:
            key, *values = line.split()
            ref[key] = values
    return ref


RAW = read_reference(os.environ["APPG_REFERENCE"]) if "APPG_REFERENCE" in os.environ else None
REF = None if RAW is None else {k: [float(v) for v in vs] for k, vs in RAW.items()}


def exact(key):
    """Doubles the reference wrote as their IEEE bits."""
    return [struct.unpack("<d", struct.pack("<Q", int(v)))[0] for v in RAW[key]]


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
        self.assertRaisesAppg(Status.PANIC, "appg_test_panic was called", appg.test_panic)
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


def chain_prototype():
    options = appg.PrototypeOptions.default()
    options.resolution.kind = appg.ResolutionKind.SEGMENTS_AROUND_ROOT
    options.resolution.value = one("chain.segments")
    return Mesh.two_branch(options)


class ChainTest(BindingTest):
    """Every stage called one by one from Python agrees with the Rust pipeline on the same prototype."""

    @classmethod
    def setUpClass(cls):
        if REF is None:
            return
        cls.mesh = chain_prototype()
        cls.ends = Ends(cls.mesh)
        cls.solver = HeatSolver(cls.mesh)
        cls.layer_field = cls.solver.layer_field(cls.ends)
        cls.field = cls.layer_field.values()
        cls.layers = Layers.slice(cls.mesh, cls.layer_field)
        cls.graph = Graph(cls.mesh, cls.field, cls.layers)
        cls.order = Order.dfs(cls.graph, cls.layers)

    def test_prototype_and_ends(self):
        self.assertEqual(self.mesh.n_vertices, one("chain.n_vertices"))
        self.assertEqual(self.mesh.n_triangles, one("chain.n_triangles"))
        self.assertEqual(self.mesh.n_boundary_loops, 3)
        self.assertEqual(list(self.ends.source()), ints("chain.source"))
        self.assertEqual(len(self.ends.sinks()), one("chain.n_sinks"))
        self.assertGreaterEqual(self.ends.source_loop, 0)

    def test_heat_field(self):
        self.assertEqual(len(self.field), self.mesh.n_vertices)
        self.assertTrue(all(self.field[v] == 0.0 for v in ints("chain.source")))
        source_distance = self.solver.distance(ints("chain.source"))
        self.assertEqual(len(source_distance), self.mesh.n_vertices)
        self.assertGreater(max(source_distance), 0.5 * self.mesh_height())
        options = appg.HeatOptions.default()
        self.assertEqual(options.intrinsic_delaunay, 0)
        options.intrinsic_delaunay = 1
        with HeatSolver(self.mesh, options) as flipped:
            change = max(abs(a - b) for a, b in zip(flipped.distance(ints("chain.source")), source_distance))
        self.assertLess(change, 0.01 * max(source_distance))
        options.intrinsic_delaunay = 2
        with self.assertRaisesRegex(AppgError, "2 is neither 0 nor 1"):
            HeatSolver(self.mesh, options)
        field_options = appg.FieldOptions.default()
        self.assertEqual((field_options.kind, field_options.spacing.kind), (appg.FieldKind.EQUALISED, appg.SpacingKind.INTERVAL))
        with self.solver.layer_field(self.ends, field_options) as f:
            self.assertEqual(len(f.sink_layers()), one("chain.n_sinks"))
            self.assertEqual(len(f.sink_values()), one("chain.n_sinks"))
            self.assertEqual(f.interval, field_options.spacing.value)

    def test_a_layer_count_puts_every_sink_on_a_slicing_level(self):
        options = appg.FieldOptions.default()
        options.spacing.kind, options.spacing.value = appg.SpacingKind.COUNT, one("count.levels")
        with self.solver.layer_field(self.ends, options) as f, Layers.slice(self.mesh, f) as layers:
            self.assertEqual(f.interval, exact("count.interval")[0])
            levels = layers.levels()
            for v in f.sink_values():
                self.assertLess(min(abs(level - v) for level in levels), 1e-9 * max(levels))
        options.spacing.value = 1
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "spacing.count must be at least 2", self.solver.layer_field, self.ends, options)

    def mesh_height(self):
        return max(self.mesh.positions()[2::3]) - min(self.mesh.positions()[2::3])

    def test_layers_and_graph(self):
        self.assertEqual(len(self.layers.levels()), one("chain.n_levels"))
        self.assertEqual(self.layers.n_curves, one("chain.n_curves"))
        curves = self.layers.curves()
        self.assertEqual(len(curves), one("chain.n_curves"))
        self.assertEqual(len(self.layers.points()), one("chain.n_curves"))
        self.assertTrue(all(c.closed for c in curves))
        self.assertEqual(self.graph.n_curves, one("chain.n_curves"))
        self.assertEqual(len(self.graph.edges()), one("chain.n_edges"))
        self.assertEqual(list(self.graph.joints()), ints("chain.joints"))
        branches = self.graph.branches()
        self.assertEqual(len(branches), one("chain.n_branches"))
        self.assertEqual(sorted(c for b in branches for c in b), list(range(self.graph.n_curves)))
        self.assertEqual(list(self.graph.branch_parents()).count(appg.NO_PARENT), 1)
        self.assertEqual(self.graph.cycles(), [])
        report = self.graph.report()
        self.assertEqual(report["n_curves"], one("chain.n_curves"))
        self.assertEqual(report["class"], "two_branch")

    def test_order_and_validation(self):
        curves = list(self.order.curves())
        self.assertEqual(curves, ints("chain.order"))
        self.assertEqual(list(self.order.jumps()), ints("chain.jumps"))
        self.assertGreater(self.order.jump_travel, 0.0)
        Order.validate(self.graph, curves)  # the DFS order passes
        edited = list(curves)
        edited[0], edited[1] = edited[1], edited[0]
        self.assertRaisesAppg(Status.TOPOLOGY, f"Criteria 2, position 0: curve {curves[1]} is printed before curve {curves[0]}", Order.validate, self.graph, edited)
        with Order(self.graph, self.layers, edited) as o:  # measured, not judged
            self.assertEqual(list(o.curves()), edited)
        self.assertRaisesAppg(Status.TOPOLOGY, "invalid printing order", self.layers.adjust, self.graph, Order(self.graph, self.layers, edited))

    def test_adjust_lattice_path(self):
        with self.layers.adjust(self.graph, self.order) as adjusted:
            self.assertEqual(adjusted.n_curves, one("chain.n_curves"))
            with Lattice(adjusted, self.graph, self.order) as lattice:
                self.assertEqual(len(lattice.nodes()), one("chain.n_nodes"))
                self.assertEqual(len(lattice.node_paths()), one("chain.n_nodes"))
                self.assertEqual(len(lattice.struts()), one("chain.n_struts"))
                self.assertEqual(len(lattice.strut_kinds()), one("chain.n_struts"))
                joints = lattice.joints()
                self.assertEqual(len(joints), one("chain.n_lattice_joints"))
                self.assertEqual([c for j in joints for c in j], ints("chain.lattice_joints"))
                self.assertEqual(len(lattice.merges()), one("chain.n_merges"))
                warnings = lattice.warnings()
                self.assertEqual(len(warnings.splitlines()), one("chain.n_lattice_warnings"))
                with Path(lattice, self.graph, adjusted) as path:
                    nodes, kinds = path.visits()
                    self.assertEqual(len(nodes), one("chain.n_visits"))
                    self.assertEqual(kinds[0], StrutKind.TRAVEL)
                    self.assertEqual(len(path.visits_xyz()), one("chain.n_visits"))
                    self.assertTrue(all(abs(math.hypot(*a) - 1.0) < 1e-9 for a in path.visit_axes()))
                    figures = path.report()["figures"]
                    self.assertEqual(figures["n_node"], one("chain.n_nodes"))
                    self.assertEqual(figures["n_strut"], one("chain.n_struts"))
            narrow = appg.LatticeOptions.default()
            narrow.strut_min = one("strut14.min")
            with Lattice(adjusted, self.graph, self.order, narrow) as lattice, Path(lattice, self.graph, adjusted) as path:
                # The path checks the lattice's own strut range: nothing to keep equal by hand.
                self.assertEqual(path.report()["figures"]["n_violations"], one("strut14.violations"))
            sparse = appg.LatticeOptions.default()
            sparse.density = appg.WeaveDensity.SPARSE
            with Lattice(adjusted, self.graph, self.order, sparse) as lattice, Path(lattice, self.graph, adjusted) as path:
                figures = path.report()["figures"]
                self.assertEqual(figures["n_strut"], one("sparse.n_struts"))
                self.assertEqual(figures["n_violations"], one("sparse.violations"))
                self.assertEqual(figures["struts_per_type"]["inclined_zigzag"], 0)

    def test_pipeline_with_progress(self):
        stages = []
        with Path.pipeline(self.mesh, progress=lambda i, name: stages.append((i, name))) as path:
            self.assertEqual(len(path.visits()[0]), one("chain.n_visits"))
        self.assertEqual([i for i, _ in stages], list(range(len(stages))))
        self.assertEqual(stages[0][1], "source/sinks")
        self.assertEqual(stages[-1][1], "path")

        def cancel(i, name):
            raise KeyboardInterrupt(name)

        with self.assertRaises(KeyboardInterrupt):  # the callback's exception comes back to the caller
            Path.pipeline(self.mesh, progress=cancel)
        self.assertRaisesAppg(
            Status.INVALID_ARGUMENT, "field.spacing.interval must be a finite number > 0, got -1", Path.pipeline, self.mesh, {"field": {"spacing": {"interval": -1}}}
        )
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "unknown field `layer_interval`", Path.pipeline, self.mesh, {"layer_interval": 20})

    def test_visits_and_exports_match_rust(self):
        with self.layers.adjust(self.graph, self.order) as adjusted, Lattice(adjusted, self.graph, self.order) as lattice:
            with Path(lattice, self.graph, adjusted) as path:
                self.assertEqual([c for p in path.visits_xyz() for c in p], exact("chain.visit_xyz"))
                self.assertEqual([c for p in path.visit_axes() for c in p], exact("chain.visit_axes"))
                text = lambda fmt, settings=None: path.export(fmt, settings).text()  # noqa: E731
                self.assertEqual(len(text(ExportFormat.CSV).encode("utf-8")), one("chain.csv_bytes"))
                self.assertIn("MoveL", text(ExportFormat.RAPID))
                self.assertIn("G1", text(ExportFormat.GCODE))
                self.assertTrue(text(ExportFormat.PLY).startswith("ply"))
                self.assertIn("v ", text(ExportFormat.OBJ))
                self.assertRaisesAppg(Status.INVALID_ARGUMENT, "format 9 is not an export format", path.export, 9)
                with tempfile.TemporaryDirectory() as d:
                    with path.export(ExportFormat.KRL) as krl:
                        krl.write(d)
                        (name, main), *_ = krl.files()
                    with open(os.path.join(d, name)) as src:
                        self.assertEqual(src.read(), main, "KRL text in memory equals the file")
                    path.export(ExportFormat.KRL, {"krl": {"name": "tube", "tool": 3, "extruder_output": 17}}).write(d)
                    with open(os.path.join(d, "tube.src")) as src:
                        content = src.read()
                    self.assertIn("$TOOL = TOOL_DATA[3]", content)
                    self.assertIn("$OUT[17]", content)
                    missing = os.path.join(d, "missing")
                self.assertRaisesAppg(Status.IO, "missing", path.export(ExportFormat.KRL).write, missing)
                rapid = text(ExportFormat.RAPID, '{"rapid": {"tool": "nozzle", "wobj": "table"}}')
                self.assertIn("nozzle \\WObj:=table", rapid)
                self.assertEqual(text(ExportFormat.CSV, {}), text(ExportFormat.CSV))
                self.assertRaisesAppg(
                    Status.INVALID_ARGUMENT, "unknown field `tool_number`", path.export, ExportFormat.RAPID, {"rapid": {"tool_number": 1}}
                )

    def test_mesh_file_round_trip(self):
        with tempfile.TemporaryDirectory() as d:
            name = os.path.join(d, "prototype.obj")
            self.mesh.save(name)
            with Mesh.load(name) as back:
                self.assertEqual((back.n_vertices, back.n_triangles), (self.mesh.n_vertices, self.mesh.n_triangles))
            self.assertRaisesAppg(Status.IO, "nothing.obj", Mesh.load, os.path.join(d, "nothing.obj"))

    def test_cancellation_inside_a_stage(self):
        reports = []
        with Path.pipeline(self.mesh, progress=lambda *r: reports.append(r), fractions=True) as path:
            self.assertEqual(len(path.visits()[0]), one("chain.n_visits"))
        self.assertGreaterEqual(sum(1 for _, _, f in reports if 0 < f < 1), 10)
        self.assertEqual(reports, sorted(reports, key=lambda r: (r[0], r[2])))
        with appg.CancelToken() as token:
            seen = []

            def cancel_in_slicing(stage, name, fraction):
                seen.append((stage, fraction))
                if stage == 3 and fraction > 0:
                    token.cancel()

            self.assertRaisesAppg(Status.CANCELLED, "cancelled", Path.pipeline, self.mesh, None, cancel_in_slicing, token, True)
            stage, fraction = seen[-1]
            self.assertEqual(stage, 3)
            self.assertTrue(0 < fraction < 1)

    def test_cancellation_from_another_thread(self):
        started, cancelled = threading.Event(), threading.Event()
        with appg.CancelToken() as token:

            def canceller():
                started.wait()
                token.cancel()
                cancelled.set()

            def wait_in_heat_method(stage, name):
                if stage == 1:
                    started.set()
                    cancelled.wait()

            t = threading.Thread(target=canceller)
            t.start()
            self.assertRaisesAppg(Status.CANCELLED, "cancelled", Path.pipeline, self.mesh, None, wait_in_heat_method, token)
            t.join()

    def test_bad_input_raises_with_the_native_message(self):
        n = self.mesh.n_vertices
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "source loop 99 does not exist: the mesh has 3 boundary loops", Ends, self.mesh, 99)
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, f"source vertex {n} does not exist: the mesh has {n} vertices", self.solver.distance, [n])
        short = self.field[:-1]
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, f"the field has {n - 1} values, but the mesh has {n} vertices", Layers.slice_values, self.mesh, short, 20.0)
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, f"the field has {n - 1} values, but the mesh has {n} vertices", Graph, self.mesh, short, self.layers)
        with self.assertRaises(ctypes.ArgumentError):  # a Layers where a Graph belongs never reaches the library
            Order.validate(self.layers, list(self.order.curves()))
        closed = Layers.slice(self.mesh, self.layer_field)
        closed.close()
        self.assertRaisesAppg(Status.NULL_ARGUMENT, "is NULL", Graph, self.mesh, self.field, closed)


class CyclicTest(BindingTest):
    """Two branches rejoining, built from a skeleton with a link: the lattice's merge through the ABI
    is the library's."""

    def diamond(self, links):
        options = appg.PrototypeOptions.default()
        options.resolution.kind = appg.ResolutionKind.SEGMENTS_AROUND_ROOT
        options.resolution.value = one("chain.segments")
        return Mesh.from_skeleton(REF["cyclic.xyz"], REF["cyclic.radii"], ints("cyclic.parents"), links, options)

    def test_the_merge_of_two_branches_rejoining(self):
        mesh = self.diamond(ints("cyclic.links"))
        self.assertEqual((mesh.n_vertices, mesh.genus), (one("cyclic.n_vertices"), one("cyclic.genus")))
        with Ends(mesh) as ends, HeatSolver(mesh) as solver, solver.layer_field(ends) as field, Layers.slice(mesh, field) as layers:
            graph = Graph(mesh, field.values(), layers)
            self.assertEqual(len(graph.cycles()), one("cyclic.n_cycles"))
            order = Order.dfs(graph, layers)
            with layers.adjust(graph, order) as adjusted, Lattice(adjusted, graph, order) as lattice, Path(lattice, graph, adjusted) as path:
                merges = lattice.merges()
                self.assertGreater(len(merges), 0)
                self.assertEqual(len(merges), one("cyclic.n_merges"))
                self.assertEqual([c for m in merges for c in m], ints("cyclic.merges"))
                self.assertEqual(path.report()["figures"]["n_violations"], one("cyclic.violations"))

    def test_bad_skeletons_raise(self):
        self.assertEqual(self.diamond([]).genus, 0)
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "link 3 -> 9 names a node that does not exist", self.diamond, [3, 9])
        with self.assertRaises(ValueError):  # an odd link list never reaches the library
            self.diamond([3])


class GrasshopperTest(BindingTest):
    """What a Grasshopper component set needs: a monitor on every long stage, wires that must
    belong together, one meaning of a valid order, and Rhino's meshes and units."""

    @classmethod
    def setUpClass(cls):
        if REF is None:
            return
        cls.mesh = chain_prototype()
        cls.other = chain_prototype()
        cls.ends, cls.other_ends = Ends(cls.mesh), Ends(cls.other)
        cls.solver = HeatSolver(cls.mesh)
        cls.field = cls.solver.layer_field(cls.ends)
        cls.layers = Layers.slice(cls.mesh, cls.field)
        cls.graph = Graph(cls.mesh, cls.field.values(), cls.layers)

    @classmethod
    def tearDownClass(cls):
        # Closed here, not left to interpreter shutdown, which need not run __del__.
        for name in ("graph", "layers", "field", "solver", "other_ends", "ends", "other", "mesh"):
            handle = cls.__dict__.get(name)
            if handle is not None:
                handle.close()

    def test_every_long_stage_alone_reports_and_cancels(self):
        def cancelling(name):
            token = appg.CancelToken()
            seen = []

            def report(stage, got, fraction):
                self.assertEqual((stage, got), (0, name))
                seen.append(fraction)
                if fraction > 0:
                    token.cancel()

            return appg.Monitor(report, token), seen

        options = appg.PrototypeOptions.default()
        options.resolution.value = one("chain.segments")
        calls = [
            ("prototype", lambda m: Mesh.two_branch(options, monitor=m)),
            ("heat method: precompute", lambda m: HeatSolver(self.mesh, monitor=m)),
            ("heat method: layer field", lambda m: self.solver.layer_field(self.ends, monitor=m)),
            ("slicing", lambda m: Layers.slice(self.mesh, self.field, monitor=m)),
        ]
        for name, call in calls:
            monitor, seen = cancelling(name)
            self.assertRaisesAppg(Status.CANCELLED, "cancelled", call, monitor)
            self.assertTrue(seen[0] == 0.0 and 0 < seen[-1] < 1, (name, seen))

    def test_wires_from_another_chain_are_refused_by_name(self):
        self.assertRaisesAppg(
            Status.INVALID_ARGUMENT, "the ends were chosen on another mesh than the heat solver's", self.solver.layer_field, self.other_ends
        )
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "the layer field was solved on another mesh", Layers.slice, self.other, self.field)
        order = Order.lfs(self.graph, self.layers)
        # One meaning of valid: printable for every stage, not the paper's order.
        Order.validate(self.graph, list(order.curves()), appg.OrderRules.PRINTABLE)
        self.assertRaisesAppg(Status.TOPOLOGY, "Criteria 1", Order.validate, self.graph, list(order.curves()), appg.OrderRules.PAPER)
        with self.layers.adjust(self.graph, order) as adjusted, Lattice(adjusted, self.graph, order) as lattice:
            self.assertRaisesAppg(
                Status.INVALID_ARGUMENT, "the lattice was built from other layers than this path's", Path, lattice, self.graph, self.layers
            )
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "the layers were not adjusted", Lattice, self.layers, self.graph, order)
        swapped = Order.from_branches(self.graph, self.layers, [0, 2, 1], appg.OrderRules.PAPER)
        self.assertEqual(len(swapped.curves()), self.graph.n_curves)
        self.assertEqual(list(Order.next_curves(self.graph, [])), [list(swapped.curves())[0]])

    def test_a_mesh_in_metres_with_rhino_triangles_and_a_seam(self):
        positions = self.mesh.positions()
        triangles = self.mesh.triangles()
        metres = [c / 1000.0 for c in positions]
        quads = [v for t in range(0, len(triangles), 3) for v in (triangles[t], triangles[t + 1], triangles[t + 2], triangles[t + 2])]
        options = appg.MeshOptions.default()
        options.unit = appg.LengthUnit.METRE
        with Mesh(metres, quads, [4] * (len(triangles) // 3), options) as m:
            self.assertEqual(m.n_triangles, self.mesh.n_triangles)
            self.assertLess(max(abs(a - b) for a, b in zip(m.positions(), metres)), 1e-12)
            with Path.pipeline(m) as a, Path.pipeline(self.mesh) as b:
                xa, xb = a.visits_xyz(), b.visits_xyz()
                self.assertEqual(len(xa), len(xb))
                self.assertLess(max(abs(p * 1000.0 - q) for pa, pb in zip(xa, xb) for p, q in zip(pa, pb)), 1e-6)


class ChecksTest(BindingTest):
    """The checks after the path: the robot cell simulation and the structure check, by stage and
    from the one-call pipeline."""

    ROBOT = {
        "sampling": {"max_step_mm": 5, "max_step_deg": 5},
        "placement": {"base": {"x": 780, "y": 0, "z": 0, "a": -90, "b": 0, "c": 0}},
    }

    @classmethod
    def setUpClass(cls):
        options = appg.PrototypeOptions.default()
        options.height = 250
        options.resolution.kind = appg.ResolutionKind.SEGMENTS_AROUND_ROOT
        options.resolution.value = 16
        cls.mesh = Mesh.two_branch(options)
        ends = Ends(cls.mesh)
        with HeatSolver(cls.mesh) as solver, solver.layer_field(ends) as field:
            cls.layers = Layers.slice(cls.mesh, field)
            cls.graph = Graph(cls.mesh, field.values(), cls.layers)
        ends.close()
        cls.order = Order.dfs(cls.graph, cls.layers)
        cls.adjusted = cls.layers.adjust(cls.graph, cls.order)
        cls.lattice = Lattice(cls.adjusted, cls.graph, cls.order)
        cls.path = Path(cls.lattice, cls.graph, cls.adjusted)

    @classmethod
    def tearDownClass(cls):
        for name in ("path", "lattice", "adjusted", "order", "graph", "layers", "mesh"):
            cls.__dict__[name].close()

    def test_the_robot_cell_figures_agree_with_its_issues_and_samples(self):
        with appg.Simulation(self.lattice, self.path, self.ROBOT) as sim:
            s = sim.summary()
            self.assertEqual((s.automatic, s.feasible, tuple(s.base)[:4]), (0, 1, (780.0, 0.0, 0.0, -90.0)))
            issues = sim.issues()
            self.assertEqual(s.errors, sum(i.level == appg.IssueLevel.ERROR for i in issues))
            self.assertEqual(s.warnings, sum(i.level == appg.IssueLevel.WARNING for i in issues))
            self.assertTrue(all(appg.RobotIssueKind(i.kind) is not None and i.last_sample < s.samples for i in issues))
            joints = sim.joints()
            self.assertEqual(len(joints), s.samples)
            at = sim.visit_samples()
            self.assertEqual(len(at), len(self.path.visits_xyz()))
            self.assertTrue(all(a < b for a, b in zip(at, at[1:])))
            self.assertEqual(sim.report()["summary"]["errors"], s.errors)
            with sim.export(self.path, appg.ExportFormat.KRL) as krl:
                self.assertIn("PTP APPG_START", krl.files()[0][1])
            with sim.export(self.path, appg.ExportFormat.RAPID) as rapid:
                self.assertIn("MoveAbsJ appg_start", rapid.files()[0][1])
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "tool.length", appg.Simulation, self.lattice, self.path, {"tool": {"length": -1}})

    def test_the_structure_check_has_one_state_per_layer_step_in_order(self):
        with appg.Structure(self.lattice) as st:
            s = st.summary()
            layers = st.layers()
            self.assertEqual([l.curve for l in layers], list(self.order.curves()))
            self.assertEqual((s.states, s.pass_, s.unstable), (len(layers), 1, 0))
            # NaN: a layer step where nothing moves (on the plate).
            self.assertEqual(max(l.max_displacement_mm for l in layers if not math.isnan(l.max_displacement_mm)), s.worst_mm)
            self.assertEqual(st.unsupported(0), [])
            self.assertEqual(len(st.report()["states"]), s.states)
        self.assertRaisesAppg(Status.INVALID_ARGUMENT, "tolerance", appg.Structure, self.lattice, {"tolerance": 0})

    def test_the_pipeline_returns_the_checks_it_was_asked_for(self):
        with Path.pipeline(self.mesh, {"structure": {"tolerance": 2.0}}) as path:
            checks = path.checks()
        self.assertIsNone(checks["robot"])
        self.assertEqual(checks["structure"]["tolerance"], 2.0)
        self.assertEqual(self.path.checks(), {"robot": None, "structure": None})


if __name__ == "__main__":
    unittest.main(verbosity=1)
