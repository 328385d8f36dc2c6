// Printing layers (appg_layers): slicing a field, the curves' points and figures, curve adjustment.
using System;
using System.Linq;

namespace Appg
{
    /// <summary>Printing layers (appg_layers): iso-curves of a field.</summary>
    public sealed class Layers : IDisposable
    {
        internal readonly LayersHandle Handle;
        private readonly object[] keep;

        private Layers(LayersHandle handle, params object[] keep)
        {
            Handle = handle;
            this.keep = keep;
        }

        /// <summary>The layers of a layer field, at the interval it resolved.</summary>
        public static Layers Slice(Mesh mesh, LayerField field, SliceOptions options, Monitor monitor = null)
        {
            LayersHandle h;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor, Native.appg_layers_slice(mesh.Handle, field.Handle, ref options, ref m, out h, out err), err);
            return new Layers(h, mesh, field);
        }

        /// <summary>The layers of any per-vertex field `values` (e.g. an edited LayerField.Values()) every `interval`.</summary>
        public static Layers SliceValues(Mesh mesh, double[] values, double interval, SliceOptions options, Monitor monitor = null)
        {
            LayersHandle h;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor,
                Native.appg_layers_slice_values(mesh.Handle, values, Buffers.Size(values), interval, ref options, ref m, out h, out err), err);
            return new Layers(h, mesh);
        }

        public int CurveCount
        {
            get
            {
                UIntPtr n;
                IntPtr err;
                Errors.Check(Native.appg_layers_n_curves(Handle, out n, out err), err);
                return Buffers.Length(n);
            }
        }

        /// <summary>The field value of each level, ascending.</summary>
        public double[] Levels() =>
            Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layers_levels(Handle, b, c, out l, out e));

        /// <summary>Per curve its points; [0] is the seam.</summary>
        public Point3[][] Points()
        {
            double[] xyz;
            uint[] offsets;
            Buffers.Read((double[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                Native.appg_layers_points(Handle, a, ac, out al, b, bc, out bl, out e), out xyz, out offsets);
            return Enumerable.Range(0, Math.Max(offsets.Length - 1, 0))
                .Select(i => Point3.FromXyz(xyz, 3 * (int)offsets[i], (int)(offsets[i + 1] - offsets[i])))
                .ToArray();
        }

        /// <summary>The curves' points as a DataTree {branch;layer}, in branch order, layers bottom-up.</summary>
        public TreeBranch<Point3>[] PointTree(Graph graph)
        {
            Point3[][] points = Points();
            uint[] paths = graph.CurvePaths();
            return Enumerable.Range(0, points.Length)
                .OrderBy(c => paths[2 * c]).ThenBy(c => paths[2 * c + 1])
                .Select(c => new TreeBranch<Point3>(new[] { (int)paths[2 * c], (int)paths[2 * c + 1] }, points[c]))
                .ToArray();
        }

        public CurveInfo[] Curves() =>
            Buffers.Read((CurveInfo[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layers_curves(Handle, b, c, out l, out e));

        /// <summary>Findings of slicing (levels moved off saddles, open curves, ...), one per line.</summary>
        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layers_warnings(Handle, b, c, out l, out e)));

        /// <summary>New layers with seams aligned and orientations agreed along `order` (Algorithm 3).</summary>
        public Layers Adjust(Graph graph, Order order)
        {
            LayersHandle h;
            IntPtr err;
            Errors.Check(Native.appg_layers_adjust(Handle, graph.Handle, order.Handle, out h, out err), err);
            return new Layers(h, this, graph, order);
        }

        public void Dispose() => Handle.Dispose();

        internal object[] Keep => keep;
    }
}
