// Assertions and the reference file written by tests/hosts.rs: one `key v1 v2 ...` line per value,
// computed by the Rust library on the same input.
using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;

namespace Appg.Tests
{
    internal static class Check
    {
        internal static int Passed;

        internal static void That(bool cond, string what)
        {
            if (!cond) throw new Exception("CHECK failed: " + what);
            Passed++;
        }

        internal static void Equal<T>(T want, T got, string what) =>
            That(EqualityComparer<T>.Default.Equals(want, got), what + ": want " + want + ", got " + got);

        internal static void Near(double want, double got, double tol, string what) =>
            That(Math.Abs(want - got) <= tol, what + ": want " + want.ToString("R") + ", got " + got.ToString("R"));

        internal static void Sequence<T>(IEnumerable<T> want, IEnumerable<T> got, string what) =>
            That(want.SequenceEqual(got), what + ": sequences differ");

        /// <summary>`action` throws an AppgException with `status` whose message contains `needle`.</summary>
        internal static AppgException Throws(Status status, string needle, Action action, string what)
        {
            try
            {
                action();
            }
            catch (AppgException e)
            {
                That(e.Status == status, what + ": want " + status + ", got " + e.Status + " (" + e.Message + ")");
                That(e.Message.Contains(needle), what + ": message \"" + e.Message + "\" lacks \"" + needle + "\"");
                That(e.StatusName == "APPG_STATUS_" + Upper(status.ToString()), what + ": status name " + e.StatusName);
                return e;
            }
            throw new Exception("CHECK failed: " + what + ": no AppgException");
        }

        private static string Upper(string camel) =>
            string.Concat(camel.Select((c, i) => i > 0 && char.IsUpper(c) ? "_" + c : char.ToUpperInvariant(c).ToString()));
    }

    internal sealed class Reference
    {
        private readonly Dictionary<string, string[]> values = new Dictionary<string, string[]>();

        internal Reference(string path)
        {
            foreach (string line in File.ReadAllLines(path))
            {
                string[] parts = line.Split(new[] { ' ' }, StringSplitOptions.RemoveEmptyEntries);
                if (parts.Length == 0) continue;
                values[parts[0]] = parts.Skip(1).ToArray();
            }
        }

        internal bool Has(string key) => values.ContainsKey(key);

        private string[] Words(string key)
        {
            string[] v;
            if (!values.TryGetValue(key, out v)) throw new Exception("reference lacks " + key);
            return v;
        }

        internal double[] Doubles(string key) => Words(key).Select(s => double.Parse(s, CultureInfo.InvariantCulture)).ToArray();

        /// <summary>Doubles written as their IEEE bits (u64), since Mono's double.Parse is not always correctly rounded.</summary>
        internal double[] Exact(string key) =>
            Words(key).Select(s => BitConverter.Int64BitsToDouble(unchecked((long)ulong.Parse(s, CultureInfo.InvariantCulture)))).ToArray();

        internal uint[] UInts(string key) => Doubles(key).Select(d => checked((uint)d)).ToArray();

        internal int Int(string key) => checked((int)Doubles(key).Single());

        internal double Double(string key) => Doubles(key).Single();
    }

    // Every stage's handle on one mesh, with default options, from the ends to the path; disposes
    // them all, the mesh too.
    internal sealed class Stages : IDisposable
    {
        internal readonly Mesh Mesh;
        internal readonly Ends Ends;
        internal readonly HeatSolver Solver;
        internal readonly LayerField Field;
        internal readonly Layers Layers;
        internal readonly Graph Graph;
        internal readonly Order Order;
        internal readonly Layers Adjusted;
        internal readonly Lattice Lattice;
        internal readonly PrintPath Path;

        internal Stages(Mesh mesh)
        {
            Mesh = mesh;
            Ends = new Ends(mesh);
            Solver = new HeatSolver(mesh, HeatOptions.Default);
            Field = Solver.Field(Ends, FieldOptions.Default);
            Layers = Layers.Slice(mesh, Field, SliceOptions.Default);
            Graph = new Graph(mesh, Field.Values(), Layers);
            Order = Order.Dfs(Graph, Layers);
            Adjusted = Layers.Adjust(Graph, Order);
            Lattice = new Lattice(Adjusted, Graph, Order, LatticeOptions.Default);
            Path = new PrintPath(Lattice, Graph, Adjusted, PathOptions.Default);
        }

        public void Dispose()
        {
            Path.Dispose();
            Lattice.Dispose();
            Adjusted.Dispose();
            Order.Dispose();
            Graph.Dispose();
            Layers.Dispose();
            Field.Dispose();
            Solver.Dispose();
            Ends.Dispose();
            Mesh.Dispose();
        }
    }
}
