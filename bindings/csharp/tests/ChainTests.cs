using System;
using System.Collections.Generic;
using System.Linq;

namespace Appg.Tests
{
    // Every stage called one by one from C# agrees with the Rust pipeline on the same prototype.
    internal static class ChainTests
    {
        // Two branches rejoining, built from a skeleton with a link: the lattice's merge is the library's.
        internal static void Cyclic(Reference r)
        {
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.Resolution = new Resolution { Kind = ResolutionKind.SegmentsAroundRoot, Value = r.Double("chain.segments") };
            Func<uint[], Mesh> diamond = links => Mesh.FromSkeleton(r.Doubles("cyclic.xyz"), r.Doubles("cyclic.radii"),
                r.UInts("cyclic.parents"), links, proto);
            Check.Throws(Status.InvalidArgument, "link 3 -> 9 names a node that does not exist",
                () => diamond(new uint[] { 3, 9 }).Dispose(), "a link to a node that does not exist");
            using (Mesh tree = diamond(null))
                Check.Equal(0L, tree.Genus, "no link: a tree");
            using (var c = new Stages(diamond(r.UInts("cyclic.links"))))
            {
                Check.Equal(r.Int("cyclic.n_vertices"), c.Mesh.VertexCount, "diamond vertex count");
                Check.Equal((long)r.Int("cyclic.genus"), c.Mesh.Genus, "diamond genus");
                Check.Equal(r.Int("cyclic.n_cycles"), c.Graph.Cycles().Length, "diamond cycles");
                uint[][] merges = c.Lattice.Merges();
                Check.That(merges.Length > 0, "the diamond has a merge");
                Check.Equal(r.Int("cyclic.n_merges"), merges.Length, "diamond merges");
                Check.Sequence(r.UInts("cyclic.merges"), merges.SelectMany(m => m), "merged and top curves");
                Check.That(c.Path.ReportJson().Contains("\"n_violations\":" + r.Int("cyclic.violations")), "the diamond's path report");
            }
        }

        internal static void Run(Reference r)
        {
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.Resolution = new Resolution { Kind = ResolutionKind.SegmentsAroundRoot, Value = r.Double("chain.segments") };
            using (Mesh mesh = Mesh.TwoBranch(proto))
            using (var ends = new Ends(mesh))
            using (var solver = new HeatSolver(mesh, HeatOptions.Default))
            {
                Check.Equal(r.Int("chain.n_vertices"), mesh.VertexCount, "prototype vertex count");
                Check.Sequence(r.UInts("chain.source"), ends.Source(), "source vertices");
                Check.Equal(r.Int("chain.n_sinks"), ends.Sinks().Length, "sink count");
                Check.That(ends.SourceLoop >= 0, "the source is a boundary loop");
                Check.Equal("", ends.Warnings(), "no findings about the ends");
                SliceOptions slice = SliceOptions.Default;
                FieldOptions fieldOptions = FieldOptions.Default;
                Check.That(fieldOptions.Kind == FieldKind.Equalised && fieldOptions.Spacing.Kind == SpacingKind.Interval, "field defaults");
                using (LayerField f = solver.Field(ends, fieldOptions))
                {
                    Check.Sequence(r.Exact("chain.sink_values"), f.SinkValues(), "sink values");
                    Check.Sequence(r.UInts("chain.sink_layers"), f.SinkLayers(), "sink layers");
                    Check.Equal(fieldOptions.Spacing.Value, f.Interval, "an interval spacing is the field's interval");
                    f.Warnings();
                }
                FieldOptions counted = fieldOptions;
                counted.Spacing = LayerSpacing.Count(r.UInts("count.levels").Single());
                using (LayerField f = solver.Field(ends, counted))
                using (Layers levels = Layers.Slice(mesh, f, slice))
                {
                    Check.Equal(r.Exact("count.interval").Single(), f.Interval, "a count resolves to the library's interval");
                    double[] onLevels = levels.Levels();
                    foreach (double v in f.SinkValues())
                        Check.That(onLevels.Any(l => Math.Abs(l - v) < 1e-9 * onLevels.Max()), "every sink on a slicing level");
                }
                counted.Spacing = LayerSpacing.Count(1);
                Check.Throws(Status.InvalidArgument, "spacing.count must be at least 2", () => solver.Field(ends, counted).Dispose(),
                    "a count of one level");
                LayerField layerField = solver.Field(ends, fieldOptions);
                double[] field = layerField.Values();
                Check.Equal(mesh.VertexCount, field.Length, "one field value per vertex");
                double[] distance = solver.Distance(ends.Source());
                Check.That(distance.Length == mesh.VertexCount && distance.Max() > 500.0, "geodesic distance up the prototype");
                HeatOptions intrinsic = HeatOptions.Default;
                Check.Equal(0u, intrinsic.IntrinsicDelaunay, "intrinsic Delaunay is off by default");
                intrinsic.IntrinsicDelaunay = 1;
                using (var flipped = new HeatSolver(mesh, intrinsic))
                {
                    double[] d = flipped.Distance(ends.Source());
                    double change = d.Zip(distance, (a, b) => Math.Abs(a - b)).Max();
                    Check.That(change < 0.01 * distance.Max(), "intrinsic Delaunay: close on a well-shaped prototype");
                }
                intrinsic.IntrinsicDelaunay = 2;
                Check.Throws(Status.InvalidArgument, "2 is neither 0 nor 1",
                    () => new HeatSolver(mesh, intrinsic).Dispose(), "an intrinsic_delaunay flag out of range");
                using (layerField)
                using (Layers layers = Layers.Slice(mesh, layerField, slice))
                using (var graph = new Graph(mesh, field, layers))
                using (Order order = Order.Dfs(graph, layers))
                using (Layers adjusted = layers.Adjust(graph, order))
                using (var lattice = new Lattice(adjusted, graph, order, LatticeOptions.Default))
                using (var path = new PrintPath(lattice, graph, adjusted, PathOptions.Default))
                {
                    Check.Sequence(Point3.ToXyz(Layers.SliceValues(mesh, field, layerField.Interval, slice).Points().SelectMany(p => p).ToArray()),
                        Point3.ToXyz(layers.Points().SelectMany(p => p).ToArray()), "slicing the values at the field's interval gives the same layers");
                    Check.Equal(r.Int("chain.n_curves"), layers.CurveCount, "curve count");
                    Check.Sequence(r.Exact("chain.levels"), layers.Levels(), "levels");
                    Check.Equal(r.Int("chain.n_curves"), layers.Points().Length, "points per curve");
                    CurveInfo[] infos = layers.Curves();
                    Check.That(infos.Length == layers.CurveCount && infos.All(c => c.IsClosed && c.Length > 0), "curve figures");
                    layers.Warnings();
                    Check.Equal(r.Int("chain.n_curves"), graph.CurveCount, "graph curves");
                    Check.Equal(r.Int("chain.n_edges") * 2, graph.Edges().Length, "graph edges");
                    Check.Sequence(r.UInts("chain.joints"), graph.Joints(), "joints");
                    Check.Equal(r.Int("chain.n_branches"), graph.Branches().Length, "branches");
                    Check.Sequence(r.UInts("chain.branch_parents"), graph.BranchParents(), "branch parents");
                    Check.Equal(r.Int("chain.n_cycles"), graph.Cycles().Length, "cycles");
                    Check.That(graph.ReportJson().Contains("\"n_branches\":" + r.Int("chain.n_branches")), "topology report JSON");
                    graph.Warnings();
                    TreeBranch<Point3>[] tree = layers.PointTree(graph);
                    Check.Equal(r.Int("chain.n_curves"), tree.Length, "one DataTree branch per curve");
                    Check.Equal("{0;0}", tree[0].PathText, "the tree starts at the root's first layer");
                    uint[] curves = order.Curves();
                    Check.Sequence(r.UInts("chain.order"), curves, "DFS order");
                    Check.Sequence(r.UInts("chain.jumps"), order.Jumps(), "jumps");
                    Check.Equal(r.Exact("chain.jump_travel").Single(), order.JumpTravel, "jump travel");
                    using (Order lfs = Order.Lfs(graph, layers))
                        Check.That(lfs.Jumps().Length > order.Jumps().Length, "layer-first jumps more than depth-first");
                    graph.Validate(curves);
                    uint[] edited = (uint[])curves.Clone();
                    edited[0] = curves[1];
                    edited[1] = curves[0];
                    Check.Throws(Status.Topology, "Criteria 2, position 0: curve " + curves[1] + " is printed before curve " + curves[0],
                        () => graph.Validate(edited), "an edited order");
                    using (Order measured = Order.FromCurves(graph, layers, edited))
                    {
                        Check.Sequence(edited, measured.Curves(), "an edited order is measured as given");
                        Check.Throws(Status.Topology, "invalid printing order", () => layers.Adjust(graph, measured).Dispose(), "adjusting along it");
                    }
                    Check.Equal(r.Int("chain.n_curves"), adjusted.CurveCount, "adjusted curve count");
                    Check.Equal(r.Int("chain.n_nodes"), lattice.Nodes().Length, "lattice nodes");
                    Check.Equal(r.Int("chain.n_nodes") * 4, lattice.NodePaths().Length, "node paths");
                    Check.Equal(r.Int("chain.n_nodes"), lattice.NodeTree().Sum(b => b.Items.Length), "every node in the node tree");
                    Check.Equal(r.Int("chain.n_struts") * 2, lattice.Struts().Length, "lattice struts");
                    Check.Sequence(r.UInts("chain.strut_kinds"), lattice.StrutKinds().Select(k => (uint)k), "strut kinds");
                    Check.Equal(r.Int("chain.n_lattice_joints"), lattice.Joints().Length, "lattice joints");
                    Check.Sequence(r.UInts("chain.lattice_joints"), lattice.Joints().SelectMany(j => j), "joint curves");
                    Check.Equal(r.Int("chain.n_merges"), lattice.Merges().Length, "merges");
                    string warnings = lattice.Warnings();
                    Check.Equal(r.Int("chain.n_lattice_warnings"), warnings.Length == 0 ? 0 : warnings.Split('\n').Length, "lattice warnings");
                    Check.Equal(r.Int("chain.n_visits"), path.Visits().Length, "path visits");
                    Check.Sequence(r.Exact("chain.visit_xyz"), Point3.ToXyz(path.Visits()), "visit positions, bit for bit");
                    Check.Sequence(r.Exact("chain.visit_axes"), Point3.ToXyz(path.VisitAxes()), "tool axes, bit for bit");
                    uint[] visitNodes;
                    StrutKind[] visitKinds;
                    path.VisitNodes(out visitNodes, out visitKinds);
                    Check.Sequence(r.UInts("chain.visit_kinds"), visitKinds.Select(k => (uint)k), "visit kinds");
                    Check.Equal(r.Int("chain.n_visits"), visitNodes.Length, "visit nodes");
                    Check.That(path.ReportJson().Contains("\"n_strut\":" + r.Int("chain.n_struts")), "report JSON figures");
                    Exports(r, path);
                    LatticeOptions narrow = LatticeOptions.Default;
                    narrow.StrutMin = r.Double("strut14.min");
                    using (var narrowLattice = new Lattice(adjusted, graph, order, narrow))
                    using (var narrowPath = new PrintPath(narrowLattice, graph, adjusted, PathOptions.Default))
                        Check.That(narrowPath.ReportJson().Contains("\"n_violations\":" + r.Int("strut14.violations")),
                            "the path checks the lattice's own strut range");
                    LatticeOptions sparse = LatticeOptions.Default;
                    sparse.Density = WeaveDensity.Sparse;
                    using (var sparseLattice = new Lattice(adjusted, graph, order, sparse))
                    using (var sparsePath = new PrintPath(sparseLattice, graph, adjusted, PathOptions.Default))
                    {
                        Check.Equal(r.Int("sparse.n_struts"), sparseLattice.StrutKinds().Length, "sparse lattice struts");
                        Check.That(sparsePath.ReportJson().Contains("\"n_violations\":" + r.Int("sparse.violations")),
                            "the sparse weave's path report");
                    }
                }
                int n = mesh.VertexCount;
                Check.Throws(Status.InvalidArgument, "source loop 99 does not exist: the mesh has 3 boundary loops",
                    () => new Ends(mesh, 99), "a bad source loop");
                Check.Throws(Status.InvalidArgument, "the field has " + (n - 1) + " values, but the mesh has " + n + " vertices",
                    () => Layers.SliceValues(mesh, field.Take(n - 1).ToArray(), 20.0, SliceOptions.Default), "a short field");
                Pipeline(r, mesh);
            }
        }

        private static string Text(PrintPath path, ExportFormat format, string settings = null)
        {
            using (Export e = path.Export(format, settings))
                return e.Text();
        }

        private static void Exports(Reference r, PrintPath path)
        {
            string csv = Text(path, ExportFormat.Csv);
            Check.Equal(r.Int("chain.csv_bytes"), System.Text.Encoding.UTF8.GetByteCount(csv), "CSV export size");
            Check.That(Text(path, ExportFormat.Rapid).Contains("MoveL"), "RAPID export");
            Check.That(Text(path, ExportFormat.Gcode).Contains("G1"), "G-code export");
            Check.That(Text(path, ExportFormat.Obj).Contains("v "), "OBJ export");
            Check.That(Text(path, ExportFormat.Ply).StartsWith("ply"), "PLY export");
            Check.Throws(Status.InvalidArgument, "format 9 is not an export format", () => path.Export((ExportFormat)9).Dispose(),
                "an unknown export format");
            Check.That(Text(path, ExportFormat.Rapid, "{\"rapid\": {\"tool\": \"nozzle\", \"wobj\": \"table\"}}").Contains("nozzle \\WObj:=table"),
                "RAPID settings reach the module");
            Check.Throws(Status.InvalidArgument, "unknown field `tool_number`",
                () => path.Export(ExportFormat.Rapid, "{\"rapid\": {\"tool_number\": 1}}").Dispose(), "a misspelt robot setting");
            string dir = System.IO.Path.Combine(System.IO.Path.GetTempPath(), "appg-krl-" + System.Diagnostics.Process.GetCurrentProcess().Id);
            System.IO.Directory.CreateDirectory(dir);
            try
            {
                using (Export krl = path.Export(ExportFormat.Krl))
                {
                    krl.WriteTo(dir);
                    ExportFile[] files = krl.Files();
                    Check.Equal("appg_print.src", files[0].Name, "the KRL main program first");
                    Check.Equal(files[0].Text, System.IO.File.ReadAllText(System.IO.Path.Combine(dir, "appg_print.src")), "KRL in memory = on disk");
                }
                using (Export krl = path.Export(ExportFormat.Krl, "{\"krl\": {\"name\": \"tube\", \"tool\": 3, \"extruder_output\": 17}}"))
                    krl.WriteTo(dir);
                string src = System.IO.File.ReadAllText(System.IO.Path.Combine(dir, "tube.src"));
                Check.That(src.Contains("$TOOL = TOOL_DATA[3]") && src.Contains("$OUT[17]"), "KRL settings reach the program");
            }
            finally
            {
                System.IO.Directory.Delete(dir, true);
            }
            using (Export krl = path.Export(ExportFormat.Krl))
                Check.Throws(Status.Io, "", () => krl.WriteTo(dir), "KRL into a missing directory");
        }

        private static void Pipeline(Reference r, Mesh mesh)
        {
            var stages = new List<KeyValuePair<uint, string>>();
            using (PrintPath path = PrintPath.Pipeline(mesh, null, (i, name) => stages.Add(new KeyValuePair<uint, string>(i, name))))
                Check.Equal(r.Int("chain.n_visits"), path.Visits().Length, "pipeline visits");
            Check.Sequence(Enumerable.Range(0, stages.Count).Select(i => (uint)i), stages.Select(s => s.Key), "stages in order");
            Check.Equal("source/sinks", stages[0].Value, "first stage");
            Check.Equal("path", stages[stages.Count - 1].Value, "last stage");
            bool threw = false;
            try
            {
                PrintPath.Pipeline(mesh, null, (i, name) => { throw new OperationCanceledException(name); });
            }
            catch (OperationCanceledException)
            {
                threw = true;
            }
            Check.That(threw, "the callback's exception comes back to the caller");
            Check.Throws(Status.InvalidArgument, "field.spacing.interval must be a finite number > 0, got -1",
                () => PrintPath.Pipeline(mesh, "{\"field\": {\"spacing\": {\"interval\": -1}}}", null), "bad pipeline options");
            Check.Throws(Status.InvalidArgument, "unknown field `layer_interval`",
                () => PrintPath.Pipeline(mesh, "{\"layer_interval\": 20}", null), "the flat options of ABI 2");
            Cancellation(r, mesh);
        }

        private static void Cancellation(Reference r, Mesh mesh)
        {
            var reports = new List<KeyValuePair<uint, double>>();
            using (PrintPath path = PrintPath.Pipeline(mesh, "{\"field\": {\"spacing\": {\"interval\": 20}}}", (i, name, f) => reports.Add(new KeyValuePair<uint, double>(i, f)), null))
                Check.Equal(r.Int("chain.n_visits"), path.Visits().Length, "monitored pipeline visits");
            Check.That(reports.Count(p => p.Value > 0 && p.Value < 1) >= 10, "within-stage fractions");
            Check.That(reports.Zip(reports.Skip(1), (a, b) => a.Key < b.Key || (a.Key == b.Key && a.Value < b.Value)).All(x => x), "reports in order");

            // cancelled from the callback at the first report inside slicing (stage 3)
            using (var token = new CancelToken())
            {
                KeyValuePair<uint, double> last = default(KeyValuePair<uint, double>);
                Check.Throws(Status.Cancelled, "cancelled", () => PrintPath.Pipeline(mesh, null, (i, name, f) =>
                {
                    last = new KeyValuePair<uint, double>(i, f);
                    if (i == 3 && f > 0) token.Cancel();
                }, token), "a cancel inside a stage");
                Check.That(last.Key == 3 && last.Value > 0 && last.Value < 1, "the run stopped inside slicing");
            }

            // cancelled from another thread as the heat method starts
            using (var token = new CancelToken())
            using (var started = new System.Threading.ManualResetEventSlim())
            using (var cancelled = new System.Threading.ManualResetEventSlim())
            {
                var canceller = new System.Threading.Thread(() =>
                {
                    started.Wait();
                    token.Cancel();
                    cancelled.Set();
                });
                canceller.Start();
                uint lastStage = 0;
                Check.Throws(Status.Cancelled, "cancelled", () => PrintPath.Pipeline(mesh, null, (i, name, f) =>
                {
                    lastStage = i;
                    if (i != 1 || f != 0) return;
                    started.Set();
                    cancelled.Wait();
                }, token), "a cancel from another thread");
                canceller.Join();
                Check.Equal(1u, lastStage, "the run stopped in the heat method");
            }
        }
    }
}
