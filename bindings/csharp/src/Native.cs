// P/Invoke declarations of the appg C ABI (include/appg.h), one per exported function.
// Only blittable types cross: double[], uint[], byte[] (UTF-8 text), IntPtr, UIntPtr (size_t),
// out/ref primitives and [StructLayout(Sequential)] structs of primitives; handles go as SafeHandles
// (the marshaller keeps them alive and ref-counted during the call). Every fallible function
// returns a status (int) and hands its error object out as `out IntPtr err`, which Errors.Check
// turns into an AppgException and frees.
using System;
using System.Runtime.InteropServices;

namespace Appg
{
    /// <summary>appg_boundary_loop: the geometry of one open tube end.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct BoundaryLoopInfo
    {
        public double CentroidX, CentroidY, CentroidZ;
        public double NormalX, NormalY, NormalZ;
        public double Perimeter;
        public double MeanZ;
        public double MaxPlaneDeviation;
        public UIntPtr NVertices;

        public Point3 Centroid => new Point3(CentroidX, CentroidY, CentroidZ);
        public Point3 Normal => new Point3(NormalX, NormalY, NormalZ);
    }

    internal static partial class Native
    {
        internal const string Lib = "appg";
        private const CallingConvention Cdecl = CallingConvention.Cdecl;

        /// <summary>The APPG_ABI_VERSION this binding was written against.</summary>
        internal const uint AbiVersion = 3;

        // errors, status, version
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_error_status(IntPtr error);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern IntPtr appg_error_message(IntPtr error);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_error_free(IntPtr error);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_test_panic(out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern IntPtr appg_status_str(int status);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern IntPtr appg_version();
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern uint appg_abi_version();

        // mesh
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_new(double[] xyz, UIntPtr nVertices, uint[] indices, UIntPtr nIndices,
            uint[] faceSizes, UIntPtr nFaces, ref MeshOptions options, out MeshHandle mesh, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_mesh_free(IntPtr mesh);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_mesh_n_vertices(MeshHandle mesh, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_mesh_n_triangles(MeshHandle mesh, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_mesh_n_faces(MeshHandle mesh, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_mesh_n_boundary_loops(MeshHandle mesh, out UIntPtr n, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern int appg_mesh_genus(MeshHandle mesh, out long genus, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_positions(MeshHandle mesh, double[] xyz, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_triangles(MeshHandle mesh, uint[] indices, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_triangle_faces(MeshHandle mesh, uint[] faces, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_boundary_loops(MeshHandle mesh, uint[] vertices, UIntPtr verticesCapacity,
            out UIntPtr verticesLen, uint[] offsets, UIntPtr offsetsCapacity, out UIntPtr offsetsLen, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_boundary_loop(MeshHandle mesh, UIntPtr index, out BoundaryLoopInfo info, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_mesh_warnings(MeshHandle mesh, byte[] text, UIntPtr capacity, out UIntPtr len, out IntPtr err);
    }
}
