// Host-neutral geometry and the {branch;layer} grouping a Grasshopper DataTree is filled from:
// `foreach (var b in tree) gh.AddRange(b.Items.Select(p => new Point3d(p.X, p.Y, p.Z)), new GH_Path(b.Path));`
using System;
using System.Collections.Generic;

namespace Appg
{
    public struct Point3 : IEquatable<Point3>
    {
        public double X, Y, Z;

        public Point3(double x, double y, double z)
        {
            X = x;
            Y = y;
            Z = z;
        }

        public bool Equals(Point3 o) => X == o.X && Y == o.Y && Z == o.Z;
        public override bool Equals(object o) => o is Point3 p && Equals(p);
        public override int GetHashCode() => X.GetHashCode() ^ (Y.GetHashCode() * 397) ^ (Z.GetHashCode() * 7919);
        public override string ToString() => "{" + X + ", " + Y + ", " + Z + "}";

        /// <summary>Points from flat x, y, z triples.</summary>
        public static Point3[] FromXyz(double[] xyz, int start = 0, int count = -1)
        {
            if (count < 0) count = (xyz.Length - start) / 3;
            var points = new Point3[count];
            for (int i = 0; i < count; i++)
            {
                int k = start + 3 * i;
                points[i] = new Point3(xyz[k], xyz[k + 1], xyz[k + 2]);
            }
            return points;
        }

        /// <summary>Flat x, y, z triples from points.</summary>
        public static double[] ToXyz(IReadOnlyList<Point3> points)
        {
            var xyz = new double[3 * points.Count];
            for (int i = 0; i < points.Count; i++)
            {
                xyz[3 * i] = points[i].X;
                xyz[3 * i + 1] = points[i].Y;
                xyz[3 * i + 2] = points[i].Z;
            }
            return xyz;
        }
    }

    /// <summary>One branch of a DataTree: its path (e.g. {branch;layer}) and its items.</summary>
    public sealed class TreeBranch<T>
    {
        public int[] Path { get; }
        public T[] Items { get; }

        public TreeBranch(int[] path, T[] items)
        {
            Path = path;
            Items = items;
        }

        /// <summary>The path as Grasshopper prints it, e.g. "{0;3}".</summary>
        public string PathText => "{" + string.Join(";", Path) + "}";
    }

    /// <summary>An export writing flat values and their offsets (see appg_graph_branches).</summary>
    internal delegate int GroupsFn<H>(H handle, uint[] values, UIntPtr vc, out UIntPtr vl, uint[] offsets, UIntPtr oc, out UIntPtr ol,
        out IntPtr err);

    internal static class Groups
    {
        /// <summary>Reads a values + offsets export and splits it into its groups.</summary>
        internal static uint[][] Read<H>(H handle, GroupsFn<H> fn)
        {
            uint[] v, o;
            Buffers.Read((uint[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                fn(handle, a, ac, out al, b, bc, out bl, out e), out v, out o);
            return Split(v, o);
        }

        /// <summary>Splits flat values by offsets (group i is values[offsets[i] .. offsets[i + 1]]).</summary>
        internal static T[][] Split<T>(T[] values, uint[] offsets)
        {
            int n = Math.Max(offsets.Length - 1, 0);
            var groups = new T[n][];
            for (int i = 0; i < n; i++)
            {
                int start = checked((int)offsets[i]);
                int count = checked((int)offsets[i + 1]) - start;
                groups[i] = new T[count];
                Array.Copy(values, start, groups[i], 0, count);
            }
            return groups;
        }
    }
}
