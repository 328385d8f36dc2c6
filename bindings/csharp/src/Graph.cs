// The curve graph (appg_graph) and printing orders over it (appg_order), with the order validator.
using System;

namespace Appg
{
    /// <summary>The graph of curves (appg_graph).</summary>
    public sealed class Graph : IDisposable
    {
        /// <summary>BranchParents() value of a root branch (APPG_NO_PARENT).</summary>
        public const uint NoParent = uint.MaxValue;

        internal readonly GraphHandle Handle;
        private readonly Layers layers;

        public Graph(Mesh mesh, double[] field, Layers layers)
        {
            IntPtr err;
            Errors.Check(Native.appg_graph_build(mesh.Handle, field, Buffers.Size(field), layers.Handle, out Handle, out err), err);
            this.layers = layers;
        }

        public int CurveCount
        {
            get
            {
                UIntPtr n;
                IntPtr err;
                Errors.Check(Native.appg_graph_n_curves(Handle, out n, out err), err);
                return Buffers.Length(n);
            }
        }

        /// <summary>Edges as flat [lower, upper] curve pairs.</summary>
        public uint[] Edges() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_edges(Handle, b, c, out l, out e));

        public uint[] Joints() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_joints(Handle, b, c, out l, out e));

        /// <summary>Per branch its curves, bottom-up.</summary>
        public uint[][] Branches() => Groups.Read(Handle, Native.appg_graph_branches);

        /// <summary>Each branch's parent branch, <see cref="NoParent"/> for a root.</summary>
        public uint[] BranchParents() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_branch_parents(Handle, b, c, out l, out e));

        /// <summary>Per curve its DataTree path as flat (branch, layer) pairs.</summary>
        public uint[] CurvePaths() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_curve_paths(Handle, b, c, out l, out e));

        /// <summary>The independent cycles, each as its curves (empty for a tree).</summary>
        public uint[][] Cycles() => Groups.Read(Handle, Native.appg_graph_cycles);

        /// <summary>The topology report (counts, depth, class) as JSON text.</summary>
        public string ReportJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_report_json(Handle, b, c, out l, out e)));

        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_graph_warnings(Handle, b, c, out l, out e)));

        /// <summary>Throws AppgException (Topology) naming the position at fault unless `curves` is valid by `rules`
        /// (Printable: what every stage requires; Paper: also the paper's Criteria 1).</summary>
        public void Validate(uint[] curves, OrderRules rules = OrderRules.Paper)
        {
            IntPtr err;
            Errors.Check(Native.appg_order_validate(Handle, curves, Buffers.Size(curves), (uint)rules, out err), err);
        }

        /// <summary>The curves that may be printed right after `prefix` by `rules` (for a UI offering only valid choices).</summary>
        public uint[] NextCurves(uint[] prefix, OrderRules rules = OrderRules.Printable) =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) =>
                Native.appg_order_next(Handle, prefix, Buffers.Size(prefix), (uint)rules, b, c, out l, out e));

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
        public static Order Dfs(Graph graph, Layers layers) => Make(Native.appg_order_dfs, graph, layers);

        /// <summary>The layer-first order: by height over all branches.</summary>
        public static Order Lfs(Graph graph, Layers layers) => Make(Native.appg_order_lfs, graph, layers);

        /// <summary>A host-edited order, measured (jumps, travel) but not judged: check it with Graph.Validate.</summary>
        public static Order FromCurves(Graph graph, Layers layers, uint[] curves)
        {
            OrderHandle h;
            IntPtr err;
            Errors.Check(Native.appg_order_new(graph.Handle, layers.Handle, curves, Buffers.Size(curves), out h, out err), err);
            return new Order(h, graph);
        }

        /// <summary>The order printing `branches` (as a designer edits them) one after the other, each bottom-up.</summary>
        public static Order FromBranches(Graph graph, Layers layers, uint[] branches, OrderRules rules = OrderRules.Printable)
        {
            OrderHandle h;
            IntPtr err;
            Errors.Check(Native.appg_order_from_branches(graph.Handle, layers.Handle, branches, Buffers.Size(branches), (uint)rules,
                out h, out err), err);
            return new Order(h, graph);
        }

        public uint[] Curves() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_order_curves(Handle, b, c, out l, out e));

        /// <summary>The positions in Curves() where the nozzle travels instead of continuing.</summary>
        public uint[] Jumps() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_order_jumps(Handle, b, c, out l, out e));

        /// <summary>The total travel length of the jumps (mm).</summary>
        public double JumpTravel
        {
            get
            {
                double travel;
                IntPtr err;
                Errors.Check(Native.appg_order_jump_travel(Handle, out travel, out err), err);
                return travel;
            }
        }

        public void Dispose() => Handle.Dispose();

        internal Graph Graph => graph;

        private delegate int OrderFn(GraphHandle graph, LayersHandle layers, out OrderHandle order, out IntPtr err);

        private static Order Make(OrderFn fn, Graph graph, Layers layers)
        {
            OrderHandle h;
            IntPtr err;
            Errors.Check(fn(graph.Handle, layers.Handle, out h, out err), err);
            return new Order(h, graph);
        }
    }
}
