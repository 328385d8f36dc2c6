// P/Invoke declarations and option structs of the stages after the mesh (include/appg.h), in pipeline order.
using System;
using System.Runtime.InteropServices;

namespace Appg
{
    // The ABI's numbered lists of the options (APPG_*), each checked against include/appg.h by
    // tests/binding_lists.rs.
    public enum HeatBoundary : uint
    {
        Neumann = 0,
        Dirichlet = 1,
        Average = 2,
    }

    public enum FieldKind : uint
    {
        Geodesic = 0,
        Equalised = 1,
    }

    public enum SpacingKind : uint
    {
        Interval = 0,
        Count = 1,
    }

    public enum OffsetMode : uint
    {
        CentreVector = 0,
        SurfaceNormal = 1,
        CurveNormal = 2,
    }

    public enum WeavePattern : uint
    {
        ZeroOne = 0,
        OneZero = 1,
    }

    public enum WeaveDensity : uint
    {
        Full = 0,
        Braced = 1,
        Sparse = 2,
    }

    public enum ResolutionKind : uint
    {
        SegmentsAroundRoot = 0,
        EdgeLength = 1,
    }

    /// <summary>appg_resolution: how fine a prototype is, one value of the kind.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Resolution
    {
        public ResolutionKind Kind;
        public double Value;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct PrototypeOptions
    {
        public double Height;
        public Resolution Resolution;
        public uint BranchCount;
        public double Blend;
        public uint SmoothingRounds;

        public static PrototypeOptions Default => Native.appg_prototype_options_default();
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct HeatOptions
    {
        public double TimeStepFactor;
        public HeatBoundary Boundary;
        /// <summary>1: solve on the intrinsic Delaunay triangulation; 0: on the mesh's triangles.</summary>
        public uint IntrinsicDelaunay;

        public static HeatOptions Default => Native.appg_heat_options_default();
    }

    /// <summary>appg_layer_spacing: the distance between layers (mm) or the number of levels.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct LayerSpacing
    {
        public SpacingKind Kind;
        public double Value;

        public static LayerSpacing Interval(double mm) => new LayerSpacing { Kind = SpacingKind.Interval, Value = mm };
        public static LayerSpacing Count(uint levels) => new LayerSpacing { Kind = SpacingKind.Count, Value = levels };
    }

    /// <summary>appg_field_options: the layer field owns the layer spacing; the layers sliced from it take its interval.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FieldOptions
    {
        public FieldKind Kind;
        public LayerSpacing Spacing;

        public static FieldOptions Default => Native.appg_field_options_default();
    }

    /// <summary>appg_slice_options: the interval is not one of them, it comes with the layer field.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SliceOptions
    {
        public double MinLoopLength;
        public double SaddleClearance;
        public UIntPtr MaxLayers;

        public static SliceOptions Default => Native.appg_slice_options_default();
    }

    /// <summary>appg_lattice_options: the lattice owns the strut range and diameter the path and exports read.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct LatticeOptions
    {
        public double NodeInterval;
        public double Offset;
        public OffsetMode OffsetMode;
        public WeavePattern WeavePattern;
        public double StrutMin;
        public double StrutMax;
        public double StrutDiameter;
        public WeaveDensity Density;

        public static LatticeOptions Default => Native.appg_lattice_options_default();
    }

    /// <summary>appg_path_options: TravelSpeed <= 0 is the printing speed.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct PathOptions
    {
        public double Speed;
        public double TravelSpeed;
        public double MaxTiltDeg;
        public double Dwell;

        public static PathOptions Default => Native.appg_path_options_default();
    }

    public enum Prototype : uint
    {
        TwoBranch = 0,
        MultiBranch = 1,
        MultiLevel = 2,
    }

    public enum LengthUnit : uint
    {
        Millimetre = 0,
        Centimetre = 1,
        Metre = 2,
        Inch = 3,
        Foot = 4,
    }

    public enum OrderRules : uint
    {
        Printable = 0,
        Paper = 1,
    }

    /// <summary>appg_mesh_options: the coordinates' unit (coordinates come back in it; every length option and
    /// measurement is mm) and a weld tolerance in that unit (0: no weld).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct MeshOptions
    {
        public LengthUnit Unit;
        public double WeldTolerance;

        public static MeshOptions Default => Native.appg_mesh_options_default();
    }

    /// <summary>appg_progress_fn: stage starts (fraction 0) and within-stage fractions; `name` is NUL-terminated UTF-8.</summary>
    [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
    internal delegate void ProgressFn(IntPtr userdata, uint stage, IntPtr name, double fraction);

    /// <summary>appg_monitor: function pointer, userdata, cancel token; every field may be zero.</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct MonitorStruct
    {
        public IntPtr Progress;
        public IntPtr Userdata;
        public IntPtr Cancel;
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern PrototypeOptions appg_prototype_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_prototype_build(uint preset, ref PrototypeOptions options, ref MonitorStruct monitor,
            out MeshHandle mesh, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_prototype_from_cyclic_skeleton(double[] xyz, double[] radii, uint[] parents, UIntPtr nNodes,
            uint[] links, UIntPtr nLinks, ref PrototypeOptions options, ref MonitorStruct monitor, out MeshHandle mesh, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern MeshOptions appg_mesh_options_default();

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_ends_select(MeshHandle mesh, long sourceLoop, uint[] sourceVertices, UIntPtr nSource,
            uint[] sinkVertices, UIntPtr nSink, out EndsHandle ends, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_ends_free(IntPtr ends);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_ends_source(EndsHandle ends, uint[] v, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_ends_sinks(EndsHandle ends, uint[] v, UIntPtr vc, out UIntPtr vl, uint[] o, UIntPtr oc,
            out UIntPtr ol, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern HeatOptions appg_heat_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_heat_solver_new(MeshHandle mesh, ref HeatOptions options, ref MonitorStruct monitor,
            out HeatSolverHandle solver, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_heat_solver_free(IntPtr solver);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern FieldOptions appg_field_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_heat_solver_layer_field(HeatSolverHandle solver, EndsHandle ends, ref FieldOptions options,
            ref MonitorStruct monitor, out LayerFieldHandle field, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layer_field_interval(LayerFieldHandle field, out double interval, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_layer_field_free(IntPtr field);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layer_field_values(LayerFieldHandle field, double[] v, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern SliceOptions appg_slice_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_slice(MeshHandle mesh, LayerFieldHandle field, ref SliceOptions options,
            ref MonitorStruct monitor, out LayersHandle layers, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_slice_values(MeshHandle mesh, double[] values, UIntPtr nValues, double interval,
            ref SliceOptions options, ref MonitorStruct monitor, out LayersHandle layers, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_layers_free(IntPtr layers);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_layers_n_curves(LayersHandle layers, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_layers_adjust(LayersHandle layers, GraphHandle graph, OrderHandle order, out LayersHandle adjusted,
            out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_build(MeshHandle mesh, double[] field, UIntPtr nField, LayersHandle layers, out GraphHandle graph,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_graph_free(IntPtr graph);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_edges(GraphHandle graph, uint[] pairs, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_graph_joints(GraphHandle graph, uint[] curves, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_dfs(GraphHandle graph, LayersHandle layers, out OrderHandle order, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_validate(GraphHandle graph, uint[] curves, UIntPtr nCurves, uint rules, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_from_branches(GraphHandle graph, LayersHandle layers, uint[] branches, UIntPtr nBranches,
            uint rules, out OrderHandle order, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_next(GraphHandle graph, uint[] prefix, UIntPtr nPrefix, uint rules, uint[] curves,
            UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_order_free(IntPtr order);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_order_curves(OrderHandle order, uint[] curves, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern LatticeOptions appg_lattice_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_build(MeshHandle mesh, LayersHandle layers, GraphHandle graph, OrderHandle order,
            ref LatticeOptions options, ref MonitorStruct monitor, out LatticeHandle lattice, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_lattice_free(IntPtr lattice);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_nodes(LatticeHandle lattice, double[] xyz, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_lattice_struts(LatticeHandle lattice, uint[] pairs, UIntPtr capacity, out UIntPtr len, out IntPtr err);

        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern PathOptions appg_path_options_default();
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_build(LatticeHandle lattice, GraphHandle graph, LayersHandle layers, ref PathOptions options,
            ref MonitorStruct monitor, out PathHandle path, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_path_free(IntPtr path);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_visits_xyz(PathHandle path, double[] xyz, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_report_json(PathHandle path, byte[] json, UIntPtr capacity, out UIntPtr len, out IntPtr err);
    }
}
