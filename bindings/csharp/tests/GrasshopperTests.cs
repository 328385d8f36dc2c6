using System;
using System.Linq;

namespace Appg.Tests
{
    // What a Grasshopper component set needs: a monitor on every long stage called alone, wires that
    // must belong together, and a cleared output after a failure.
    internal static class GrasshopperTests
    {
        internal static void Run(Reference r)
        {
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.Resolution = new Resolution { Kind = ResolutionKind.SegmentsAroundRoot, Value = r.Double("chain.segments") };
            CancelledAlone("prototype", m => Mesh.TwoBranch(proto, m).Dispose());
            using (Mesh mesh = Mesh.TwoBranch(proto))
            using (Mesh other = Mesh.TwoBranch(proto))
            using (var ends = new Ends(mesh))
            using (var otherEnds = new Ends(other))
            using (var solver = new HeatSolver(mesh, HeatOptions.Default))
            {
                CancelledAlone("heat method: precompute", m => new HeatSolver(mesh, HeatOptions.Default, m).Dispose());
                CancelledAlone("heat method: layer field", m => solver.Field(ends, FieldOptions.Default, m).Dispose());
                Check.Throws(Status.InvalidArgument, "the ends were chosen on another mesh than the heat solver's",
                    () => solver.Field(otherEnds, FieldOptions.Default).Dispose(), "ends of another mesh");
                using (LayerField field = solver.Field(ends, FieldOptions.Default))
                {
                    CancelledAlone("slicing", m => Layers.Slice(mesh, field, SliceOptions.Default, m).Dispose());
                    Check.Throws(Status.InvalidArgument, "the layer field was solved on another mesh than this one",
                        () => Layers.Slice(other, field, SliceOptions.Default).Dispose(), "a field of another mesh");
                    using (Layers layers = Layers.Slice(mesh, field, SliceOptions.Default))
                    using (var graph = new Graph(mesh, field.Values(), layers))
                    using (Order lfs = Order.Lfs(graph, layers))
                    using (Layers adjusted = layers.Adjust(graph, lfs))
                    {
                        graph.Validate(lfs.Curves(), OrderRules.Printable);
                        Check.Throws(Status.Topology, "Criteria 1", () => graph.Validate(lfs.Curves(), OrderRules.Paper),
                            "layer-first is printable, not the paper's order");
                        Check.Throws(Status.InvalidArgument, "the layers were not adjusted along this graph and order",
                            () => new Lattice(layers, graph, lfs, LatticeOptions.Default).Dispose(), "unadjusted layers");
                        CancelledAlone("lattice", m => new Lattice(adjusted, graph, lfs, LatticeOptions.Default, null, m).Dispose());
                        using (var lattice = new Lattice(adjusted, graph, lfs, LatticeOptions.Default))
                        {
                            CancelledAlone("path", m => new PrintPath(lattice, graph, adjusted, PathOptions.Default, m).Dispose());
                            Check.Throws(Status.InvalidArgument, "the lattice was built from other layers than this path's",
                                () => new PrintPath(lattice, graph, layers, PathOptions.Default).Dispose(), "unadjusted layers for the path");
                        }
                        Check.Sequence(graph.Branches()[0].Take(1), graph.NextCurves(new uint[0]), "only the plate layer may start");
                    }
                }
            }
        }

        // The call reports (stage 0, its name), and a cancel at its first within-stage report stops it there.
        private static void CancelledAlone(string name, Action<Monitor> call)
        {
            double last = -1;
            Monitor monitor = null;
            monitor = new Monitor((stage, got, f) =>
            {
                Check.That(stage == 0 && got == name && f > last, name + ": reports in order");
                last = f;
                if (f > 0) monitor.Cancel();
            });
            using (monitor)
                Check.Throws(Status.Cancelled, "cancelled", () => call(monitor), name + " cancelled alone");
            Check.That(last > 0 && last < 1, name + " stopped within the stage");
        }
    }
}
