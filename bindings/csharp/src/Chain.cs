// The stages after the mesh, one class per handle type, each owning its SafeHandle. A class keeps the
// objects it was made from referenced, so a host may drop them in any order.
using System;
using System.Text;

namespace Appg
{
    /// <summary>The chosen source and sinks (appg_ends).</summary>
    public sealed class Ends : IDisposable
    {
        internal readonly EndsHandle Handle;

        /// <summary>Source: boundary loop `sourceLoop` (-1: the lowest); sinks: every other loop.</summary>
        public Ends(Mesh mesh, long sourceLoop = -1)
        {
            IntPtr err;
            Errors.Check(Native.appg_ends_select(mesh.Handle, sourceLoop, null, UIntPtr.Zero, null, UIntPtr.Zero, out Handle, out err), err);
        }

        public uint[] Source() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_ends_source(Handle, b, c, out l, out e));

        public uint[][] Sinks()
        {
            uint[] v, o;
            Buffers.Read((uint[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                Native.appg_ends_sinks(Handle, a, ac, out al, b, bc, out bl, out e), out v, out o);
            return Groups.Split(v, o);
        }

        public void Dispose() => Handle.Dispose();
    }

    /// <summary>The heat method factorised once for a mesh (appg_heat_solver).</summary>
    public sealed class HeatSolver : IDisposable
    {
        internal readonly HeatSolverHandle Handle;

        public HeatSolver(Mesh mesh, HeatOptions options)
        {
            IntPtr err;
            Errors.Check(Native.appg_heat_solver_new(mesh.Handle, ref options, out Handle, out err), err);
        }

        /// <summary>The layer field per vertex (mm); kind 0 = geodesic, 1 = equalised (the pipeline's).</summary>
        public double[] LayerField(Ends ends, uint kind, double layerInterval)
        {
            LayerFieldHandle field;
            IntPtr err;
            Errors.Check(Native.appg_heat_solver_layer_field(Handle, ends.Handle, kind, layerInterval, out field, out err), err);
            using (field)
                return Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_layer_field_values(field, b, c, out l, out e));
        }

        public void Dispose() => Handle.Dispose();
    }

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

        public static Layers Slice(Mesh mesh, double[] field, SliceOptions options)
        {
            LayersHandle h;
            IntPtr err;
            Errors.Check(Native.appg_layers_slice(mesh.Handle, field, Buffers.Size(field), ref options, out h, out err), err);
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

    /// <summary>The graph of curves (appg_graph).</summary>
    public sealed class Graph : IDisposable
    {
        internal readonly GraphHandle Handle;
        private readonly Layers layers;

        public Graph(Mesh mesh, double[] field, Layers layers)
        {
            IntPtr err;
            Errors.Check(Native.appg_graph_build(mesh.Handle, field, Buffers.Size(field), layers.Handle, out Handle, out err), err);
            this.layers = layers;
        }

        /// <summary>Edges as flat [lower, upper] curve pairs.</summary>
        public uint[] Edges() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_edges(Handle, b, c, out l, out e));

        public uint[] Joints() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_joints(Handle, b, c, out l, out e));

        /// <summary>Throws AppgException (Topology) naming the position at fault unless `curves` is a valid order.</summary>
        public void Validate(uint[] curves)
        {
            IntPtr err;
            Errors.Check(Native.appg_order_validate(Handle, curves, Buffers.Size(curves), out err), err);
        }

        public void Dispose() => Handle.Dispose();

        internal Layers Layers => layers;
    }

    /// <summary>A printing order of the curves (appg_order).</summary>
    public sealed class Order : IDisposable
    {
        internal readonly OrderHandle Handle;
        private readonly Graph graph;

        private Order(OrderHandle handle, Graph graph)
        {
            Handle = handle;
            this.graph = graph;
        }

        /// <summary>The depth-first order (paper Algorithm 2).</summary>
        public static Order Dfs(Graph graph, Layers layers)
        {
            OrderHandle h;
            IntPtr err;
            Errors.Check(Native.appg_order_dfs(graph.Handle, layers.Handle, out h, out err), err);
            return new Order(h, graph);
        }

        public uint[] Curves() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_order_curves(Handle, b, c, out l, out e));

        public void Dispose() => Handle.Dispose();

        internal Graph Graph => graph;
    }

    /// <summary>The woven lattice (appg_lattice).</summary>
    public sealed class Lattice : IDisposable
    {
        internal readonly LatticeHandle Handle;
        private readonly Layers layers;

        public Lattice(Layers adjusted, Graph graph, Order order, LatticeOptions options)
        {
            IntPtr err;
            Errors.Check(Native.appg_lattice_build(new MeshHandle(), adjusted.Handle, graph.Handle, order.Handle, ref options, out Handle, out err), err);
            layers = adjusted;
        }

        public Point3[] Nodes() =>
            Point3.FromXyz(Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_nodes(Handle, b, c, out l, out e)));

        /// <summary>Struts as flat directed node pairs, in printing order.</summary>
        public uint[] Struts() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_struts(Handle, b, c, out l, out e));

        public void Dispose() => Handle.Dispose();

        internal Layers Layers => layers;
    }

    /// <summary>The printing path (appg_path).</summary>
    public sealed class PrintPath : IDisposable
    {
        internal readonly PathHandle Handle;
        private readonly Lattice lattice;

        public PrintPath(Lattice lattice, Graph graph, Layers adjusted, PathOptions options)
        {
            IntPtr err;
            Errors.Check(Native.appg_path_build(lattice.Handle, graph.Handle, adjusted.Handle, ref options, out Handle, out err), err);
            this.lattice = lattice;
        }

        private PrintPath(PathHandle handle) { Handle = handle; }

        /// <summary>The whole pipeline; `optionsJson` null for defaults; `progress(stage, name)` as each stage starts.</summary>
        public static PrintPath Pipeline(Mesh mesh, string optionsJson, Action<uint, string> progress)
        {
            Exception raised = null;
            ProgressFn fn = (user, stage, name) =>
            {
                if (progress == null || raised != null) return;
                try { progress(stage, Utf8.FromNative(name)); }
                catch (Exception e) { raised = e; } // must not unwind through the library
            };
            byte[] json = optionsJson == null ? null : Encoding.UTF8.GetBytes(optionsJson + "\0");
            PathHandle h;
            IntPtr err;
            int status = Native.appg_pipeline_run(mesh.Handle, json, fn, IntPtr.Zero, out h, out err);
            GC.KeepAlive(fn);
            Errors.Check(status, err);
            var path = new PrintPath(h);
            if (raised != null)
            {
                path.Dispose();
                throw raised;
            }
            return path;
        }

        public Point3[] Visits() =>
            Point3.FromXyz(Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_visits_xyz(Handle, b, c, out l, out e)));

        /// <summary>{"printability": ..., "figures": ...} as JSON text.</summary>
        public string ReportJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_report_json(Handle, b, c, out l, out e)));

        public void Dispose() => Handle.Dispose();

        internal Lattice Lattice => lattice;
    }
}
