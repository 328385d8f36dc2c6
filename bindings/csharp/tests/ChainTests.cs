using System;
using System.Collections.Generic;
using System.Linq;

namespace Appg.Tests
{
    // Every stage called one by one from C# agrees with the Rust pipeline on the same prototype.
    internal static class ChainTests
    {
        internal static void Run(Reference r)
        {
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.ResolutionKind = 0; // APPG_RESOLUTION_SEGMENTS_AROUND_ROOT
            proto.Resolution = r.Double("chain.segments");
            using (Mesh mesh = Mesh.TwoBranch(proto))
            using (var ends = new Ends(mesh))
            using (var solver = new HeatSolver(mesh, HeatOptions.Default))
            {
                Check.Equal(r.Int("chain.n_vertices"), mesh.VertexCount, "prototype vertex count");
                Check.Sequence(r.UInts("chain.source"), ends.Source(), "source vertices");
                Check.Equal(r.Int("chain.n_sinks"), ends.Sinks().Length, "sink count");
                SliceOptions slice = SliceOptions.Default;
                double[] field = solver.LayerField(ends, 1, slice.LayerInterval);
                Check.Equal(mesh.VertexCount, field.Length, "one field value per vertex");
                using (Layers layers = Layers.Slice(mesh, field, slice))
                using (var graph = new Graph(mesh, field, layers))
                using (Order order = Order.Dfs(graph, layers))
                using (Layers adjusted = layers.Adjust(graph, order))
                using (var lattice = new Lattice(adjusted, graph, order, LatticeOptions.Default))
                using (var path = new PrintPath(lattice, graph, adjusted, PathOptions.Default))
                {
                    Check.Equal(r.Int("chain.n_curves"), layers.CurveCount, "curve count");
                    Check.Equal(r.Int("chain.n_edges") * 2, graph.Edges().Length, "graph edges");
                    Check.Sequence(r.UInts("chain.joints"), graph.Joints(), "joints");
                    uint[] curves = order.Curves();
                    Check.Sequence(r.UInts("chain.order"), curves, "DFS order");
                    graph.Validate(curves);
                    uint[] edited = (uint[])curves.Clone();
                    edited[0] = curves[1];
                    edited[1] = curves[0];
                    Check.Throws(Status.Topology, "Criteria 2, position 0: curve " + curves[1] + " is printed before curve " + curves[0],
                        () => graph.Validate(edited), "an edited order");
                    Check.Equal(r.Int("chain.n_curves"), adjusted.CurveCount, "adjusted curve count");
                    Check.Equal(r.Int("chain.n_nodes"), lattice.Nodes().Length, "lattice nodes");
                    Check.Equal(r.Int("chain.n_struts") * 2, lattice.Struts().Length, "lattice struts");
                    Check.Equal(r.Int("chain.n_visits"), path.Visits().Length, "path visits");
                    Check.That(path.ReportJson().Contains("\"n_strut\":" + r.Int("chain.n_struts")), "report JSON figures");
                }
                int n = mesh.VertexCount;
                Check.Throws(Status.InvalidArgument, "source loop 99 does not exist: the mesh has 3 boundary loops",
                    () => new Ends(mesh, 99), "a bad source loop");
                Check.Throws(Status.InvalidArgument, "the field has " + (n - 1) + " values, but the mesh has " + n + " vertices",
                    () => Layers.Slice(mesh, field.Take(n - 1).ToArray(), SliceOptions.Default), "a short field");
                Pipeline(r, mesh);
            }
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
            Check.Throws(Status.InvalidArgument, "layer_interval must be a finite number > 0, got -1",
                () => PrintPath.Pipeline(mesh, "{\"layer_interval\": -1}", null), "bad pipeline options");
        }
    }
}
