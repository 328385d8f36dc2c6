// The heat method: a solver factorised once per mesh (appg_heat_solver) and the layer fields it
// solves (appg_layer_field).
using System;

namespace Appg
{
    /// <summary>The heat method factorised once for a mesh (appg_heat_solver). Safe to share between threads.</summary>
    public sealed class HeatSolver : IDisposable
    {
        internal readonly HeatSolverHandle Handle;
        private readonly int vertexCount;

        public HeatSolver(Mesh mesh, HeatOptions options, Monitor monitor = null)
        {
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor, Native.appg_heat_solver_new(mesh.Handle, ref options, ref m, out Handle, out err), err);
            vertexCount = mesh.VertexCount;
        }

        /// <summary>Geodesic distance (mm) from the vertex set `sources` to every vertex.</summary>
        public double[] Distance(uint[] sources)
        {
            var d = new double[vertexCount];
            UIntPtr len;
            IntPtr err;
            Errors.Check(Native.appg_heat_solver_distance(Handle, sources, Buffers.Size(sources), d, Buffers.Size(d), out len, out err), err);
            return d;
        }

        /// <summary>The layer field from `ends` (FieldOptions.Default: equalised, 20 mm layers, the pipeline's).</summary>
        public LayerField Field(Ends ends, FieldOptions options, Monitor monitor = null)
        {
            LayerFieldHandle field;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor, Native.appg_heat_solver_layer_field(Handle, ends.Handle, ref options, ref m, out field, out err), err);
            return new LayerField(field);
        }

        public void Dispose() => Handle.Dispose();
    }

    /// <summary>A layer field (appg_layer_field): one value per vertex (mm, 0 on the source) and per-sink figures.</summary>
    public sealed class LayerField : IDisposable
    {
        internal readonly LayerFieldHandle Handle;

        internal LayerField(LayerFieldHandle handle) { Handle = handle; }

        public double[] Values() =>
            Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layer_field_values(Handle, b, c, out l, out e));

        /// <summary>The field value each sink's isoline takes (mm).</summary>
        public double[] SinkValues() =>
            Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layer_field_sink_values(Handle, b, c, out l, out e));

        /// <summary>The layer count up to each sink.</summary>
        public uint[] SinkLayers() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layer_field_sink_layers(Handle, b, c, out l, out e));

        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layer_field_warnings(Handle, b, c, out l, out e)));

        /// <summary>The distance between layers (mm) the spacing resolved to: the sinks sit on its multiples.</summary>
        public double Interval
        {
            get
            {
                double v;
                IntPtr err;
                Errors.Check(Native.appg_layer_field_interval(Handle, out v, out err), err);
                return v;
            }
        }

        public void Dispose() => Handle.Dispose();
    }
}
