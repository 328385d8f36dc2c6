// The chain as a Grasshopper component set runs it, one component per stage, each taking the
// wires of the ones before: a console stand-in for the canvas (no Rhino needed), printing what
// each component would output as DataTree paths. Run by tests/hosts.rs under Mono:
//   mono GrasshopperChain.exe <directory of libappg>
using System;
using System.Linq;
using System.Runtime.CompilerServices;

namespace Appg.Examples
{
    internal static class GrasshopperChain
    {
        private static int Main(string[] args)
        {
            Library.Init(args.Length > 0 ? args[0] : AppDomain.CurrentDomain.BaseDirectory);
            return Run();
        }

        // Kept out of Main: Mono resolves the P/Invokes of a method (and what it inlines) when it
        // compiles it, which for Main is before Library.Init has bound the library.
        [MethodImpl(MethodImplOptions.NoInlining)]
        private static int Run()
        {
            Console.WriteLine("appg " + Library.Version + ", ABI " + Library.AbiVersion);

            // "Prototype" component, in a document in metres: a coarse two-branch tube.
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.Resolution = new Resolution { Kind = ResolutionKind.SegmentsAroundRoot, Value = 16 };
            double[] xyz;
            uint[] triangles;
            using (Mesh mm = Mesh.TwoBranch(proto))
            {
                xyz = mm.Positions().Select(c => c / 1000.0).ToArray();
                triangles = mm.Triangles();
            }
            // "Mesh" component: Rhino's triangles are quads A, B, C, C; the document is in metres.
            uint[] quads = Enumerable.Range(0, triangles.Length / 3)
                .SelectMany(t => new[] { triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2], triangles[3 * t + 2] }).ToArray();
            var meshOptions = MeshOptions.Default;
            meshOptions.Unit = LengthUnit.Metre;
            meshOptions.WeldTolerance = 1e-6;
            using (var mesh = new Mesh(xyz, quads, Enumerable.Repeat(4u, triangles.Length / 3).ToArray(), meshOptions))
            using (var ends = new Ends(mesh))
            using (var progress = new Monitor((stage, name, f) => { if (f == 0.0) Console.WriteLine("  [" + name + "]"); }))
            using (var solver = new HeatSolver(mesh, HeatOptions.Default, progress))
            using (LayerField field = solver.Field(ends, FieldOptions.Default, progress))
            using (Layers layers = Layers.Slice(mesh, field, SliceOptions.Default, progress))
            using (var graph = new Graph(mesh, field.Values(), layers))
            {
                Console.WriteLine("Mesh: " + mesh.TriangleCount + " triangles, " + mesh.BoundaryLoopCount + " openings");
                Console.WriteLine("Field: layers every " + field.Interval + " mm");
                TreeBranch<Point3>[] curves = layers.PointTree(graph);
                Console.WriteLine("Slice: " + curves.Length + " curves, {branch;layer} paths " + curves.First().PathText + " .. " +
                    curves.Last().PathText);
                uint[][] branches = graph.Branches();
                Console.WriteLine("Graph: " + branches.Length + " branches, joints at curves " + string.Join(", ", graph.Joints()));

                // "Order" component: the designer swaps the two children, offered only valid choices.
                uint[] next = graph.NextCurves(branches[0]);
                Console.WriteLine("Order: after the trunk, the curves that may come next: " + string.Join(", ", next));
                using (Order order = Order.FromBranches(graph, layers, new uint[] { 0, 2, 1 }, OrderRules.Paper))
                using (Layers adjusted = layers.Adjust(graph, order))
                using (var lattice = new Lattice(adjusted, graph, order, LatticeOptions.Default, null, progress))
                using (var path = new PrintPath(lattice, graph, adjusted, PathOptions.Default, progress))
                using (Export krl = path.Export(ExportFormat.Krl))
                {
                    TreeBranch<Point3>[] nodes = lattice.NodeTree();
                    Point3 first = nodes[0].Items[0];
                    Console.WriteLine("Lattice: " + nodes.Sum(b => b.Items.Length) + " nodes in " + nodes.Length + " branches " +
                        nodes[0].PathText + " .. " + nodes.Last().PathText + ", first node at (" + first.X.ToString("0.000") + ", " +
                        first.Y.ToString("0.000") + ", " + first.Z.ToString("0.000") + ") m");
                    Console.WriteLine("Path: " + path.Visits().Length + " visits");
                    foreach (ExportFile f in krl.Files()) Console.WriteLine("KRL: " + f.Name + " (" + f.Text.Length + " characters)");
                    if (Math.Abs(first.Z) > 1.0) throw new Exception("coordinates did not come back in metres");
                }
            }
            Console.WriteLine("GrasshopperChain: ok");
            return 0;
        }
    }
}
