// P/Invoke declarations (include/appg.h) of the stages' other outputs and reports, the exports, the
// other prototypes and the cancellable pipeline with its token; NativeChain.cs has the chain itself.
using System;
using System.Runtime.InteropServices;

namespace Appg
{
    /// <summary>appg_curve_info: per-curve figures of the layers. `Closed` is the C bool (1 byte).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct CurveInfo
    {
        public double CentreX, CentreY, CentreZ;
        public double Level;
        public double Length;
        public uint LevelIndex;
        public byte Closed;

        public Point3 Centre => new Point3(CentreX, CentreY, CentreZ);
        public bool IsClosed => Closed != 0;
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_load(byte[] path, ref MeshOptions options, out MeshHandle mesh, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_save(MeshHandle mesh, byte[] path, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_ends_source_loop(EndsHandle ends, out long loop, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_ends_warnings(EndsHandle ends, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_heat_solver_distance(HeatSolverHandle solver, uint[] sources, UIntPtr nSources, double[] distance,
            UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layer_field_sink_values(LayerFieldHandle field, double[] v, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layer_field_sink_layers(LayerFieldHandle field, uint[] v, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layer_field_warnings(LayerFieldHandle field, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_levels(LayersHandle layers, double[] levels, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_points(LayersHandle layers, double[] xyz, UIntPtr xc, out UIntPtr xl, uint[] offsets, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_curves(LayersHandle layers, [Out] CurveInfo[] curves, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_warnings(LayersHandle layers, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_graph_n_curves(GraphHandle graph, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_branches(GraphHandle graph, uint[] curves, UIntPtr cc, out UIntPtr cl, uint[] offsets, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_branch_parents(GraphHandle graph, uint[] parents, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_curve_paths(GraphHandle graph, uint[] paths, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_cycles(GraphHandle graph, uint[] curves, UIntPtr cc, out UIntPtr cl, uint[] offsets, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_report_json(GraphHandle graph, byte[] json, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_warnings(GraphHandle graph, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_lfs(GraphHandle graph, LayersHandle layers, out OrderHandle order, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_new(GraphHandle graph, LayersHandle layers, uint[] curves, UIntPtr nCurves, out OrderHandle order,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_jumps(OrderHandle order, uint[] positions, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_jump_travel(OrderHandle order, out double travel, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_node_paths(LatticeHandle lattice, uint[] paths, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_strut_kinds(LatticeHandle lattice, uint[] kinds, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_joints(LatticeHandle lattice, uint[] curves, UIntPtr cc, out UIntPtr cl, uint[] offsets, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_merges(LatticeHandle lattice, uint[] curves, UIntPtr cc, out UIntPtr cl, uint[] offsets, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_warnings(LatticeHandle lattice, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_visit_axes(PathHandle path, double[] xyz, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_visits(PathHandle path, uint[] nodes, UIntPtr nc, out UIntPtr nl, uint[] kinds, UIntPtr kc,
            out UIntPtr kl, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_export(PathHandle path, uint format, byte[] settingsJson, out ExportHandle export, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_export_free(IntPtr export);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_export_n_files(ExportHandle export, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_export_file_name(ExportHandle export, UIntPtr index, byte[] name, UIntPtr capacity, out UIntPtr len,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_export_file_text(ExportHandle export, UIntPtr index, byte[] text, UIntPtr capacity, out UIntPtr len,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_export_write_dir(ExportHandle export, byte[] dir, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_cancel_token_new(out CancelTokenHandle token, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_cancel_token_cancel(CancelTokenHandle token, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_cancel_token_free(IntPtr token);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_pipeline_run(MeshHandle mesh, byte[] optionsJson, ref MonitorStruct monitor, out PathHandle path,
            out IntPtr err);
    }
}
