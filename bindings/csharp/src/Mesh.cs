using System;

namespace Appg
{
    /// <summary>A validated, open, oriented triangle mesh (appg_mesh). Immutable; safe to share between threads.</summary>
    public sealed class Mesh : IDisposable
    {
        internal readonly MeshHandle Handle;

        /// <summary>
        /// A mesh from flat arrays: 3 doubles per vertex, the faces' vertex indices, and each face's size
        /// (3 = triangle, 4 = quad, more = polygon). Throws AppgException (InvalidMesh) naming the first bad element.
        /// </summary>
        public Mesh(double[] xyz, uint[] indices, uint[] faceSizes) : this(xyz, indices, faceSizes, MeshOptions.Default) { }

        /// <summary>A mesh in `options.Unit` (e.g. the Rhino document's), with seams welded within `options.WeldTolerance`.
        /// Rhino's triangles (quads A, B, C, C) are triangles.</summary>
        public Mesh(double[] xyz, uint[] indices, uint[] faceSizes, MeshOptions options)
        {
            if (xyz == null) throw new ArgumentNullException(nameof(xyz));
            if (xyz.Length % 3 != 0) throw new ArgumentException("xyz holds " + xyz.Length + " doubles, not a multiple of 3", nameof(xyz));
            IntPtr err;
            int status = Native.appg_mesh_new(xyz, Buffers.Size(xyz.Length / 3), indices, Buffers.Size(indices),
                faceSizes, Buffers.Size(faceSizes), ref options, out Handle, out err);
            Errors.Check(status, err);
        }

        private Mesh(MeshHandle handle) { Handle = handle; }

        /// <summary>The two-branch prototype (paper Fig. 1a), root opening at z = 0.</summary>
        public static Mesh TwoBranch(PrototypeOptions options, Monitor monitor = null) => Build(Appg.Prototype.TwoBranch, options, monitor);

        /// <summary>The multi-branch prototype (paper Fig. 1b; options.BranchCount branches).</summary>
        public static Mesh MultiBranch(PrototypeOptions options, Monitor monitor = null) => Build(Appg.Prototype.MultiBranch, options, monitor);

        /// <summary>The multi-level prototype (paper Fig. 1c).</summary>
        public static Mesh MultiLevel(PrototypeOptions options, Monitor monitor = null) => Build(Appg.Prototype.MultiLevel, options, monitor);

        /// <summary>One of the paper's prototypes; `monitor` (may be null) reports its progress and can cancel it.</summary>
        public static Mesh Build(Prototype preset, PrototypeOptions options, Monitor monitor = null)
        {
            MeshHandle h;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            int status = Native.appg_prototype_build((uint)preset, ref options, ref m, out h, out err);
            Monitor.Check(monitor, status, err);
            return new Mesh(h);
        }

        /// <summary>A tube around a skeleton: node i at xyz[3i..3i+3] with tube radius radii[i] and parent node parents[i]
        /// (before it; the root's is ignored); `links` (may be null) holds (from, to) pairs, each an extra segment closing a
        /// cycle (branches rejoining, a handle).</summary>
        public static Mesh FromSkeleton(double[] xyz, double[] radii, uint[] parents, uint[] links, PrototypeOptions options,
            Monitor monitor = null)
        {
            if (xyz == null) throw new ArgumentNullException(nameof(xyz));
            if (radii == null) throw new ArgumentNullException(nameof(radii));
            if (parents == null) throw new ArgumentNullException(nameof(parents));
            links = links ?? new uint[0];
            if (xyz.Length != 3 * parents.Length || radii.Length != parents.Length || links.Length % 2 != 0)
                throw new ArgumentException(parents.Length + " parents need " + 3 * parents.Length + " coordinates and " + parents.Length
                    + " radii (got " + xyz.Length + ", " + radii.Length + "); links come in pairs (got " + links.Length + " values)");
            MeshHandle h;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            int status = Native.appg_prototype_from_cyclic_skeleton(xyz, radii, parents, (UIntPtr)parents.Length, links,
                (UIntPtr)(links.Length / 2), ref options, ref m, out h, out err);
            Monitor.Check(monitor, status, err);
            return new Mesh(h);
        }

        /// <summary>A mesh read from an .obj, .ply or .stl file.</summary>
        public static Mesh Load(string path) => Load(path, MeshOptions.Default);

        /// <summary>A mesh read from a file whose coordinates are in `options.Unit`, welded within `options.WeldTolerance`.</summary>
        public static Mesh Load(string path, MeshOptions options)
        {
            if (path == null) throw new ArgumentNullException(nameof(path));
            MeshHandle h;
            IntPtr err;
            Errors.Check(Native.appg_mesh_load(Utf8.ToNative(path), ref options, out h, out err), err);
            return new Mesh(h);
        }

        /// <summary>Writes the mesh as .obj, .ply or .stl, by the extension of `path`.</summary>
        public void Save(string path)
        {
            if (path == null) throw new ArgumentNullException(nameof(path));
            IntPtr err;
            Errors.Check(Native.appg_mesh_save(Handle, Utf8.ToNative(path), out err), err);
        }


        /// <summary>A triangle mesh: 3 indices per triangle.</summary>
        public static Mesh FromTriangles(double[] xyz, uint[] triangles)
        {
            if (triangles == null) throw new ArgumentNullException(nameof(triangles));
            var sizes = new uint[triangles.Length / 3];
            for (int i = 0; i < sizes.Length; i++) sizes[i] = 3;
            return new Mesh(xyz, triangles, sizes);
        }

        public int VertexCount => Count(Native.appg_mesh_n_vertices);
        public int TriangleCount => Count(Native.appg_mesh_n_triangles);
        public int FaceCount => Count(Native.appg_mesh_n_faces);
        public int BoundaryLoopCount => Count(Native.appg_mesh_n_boundary_loops);

        public long Genus
        {
            get
            {
                long genus;
                IntPtr err;
                Errors.Check(Native.appg_mesh_genus(Handle, out genus, out err), err);
                return genus;
            }
        }

        /// <summary>Vertex positions as x, y, z triples.</summary>
        public double[] Positions() =>
            Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_mesh_positions(Handle, b, c, out l, out e));

        public Point3[] Points() => Point3.FromXyz(Positions());

        /// <summary>3 vertex indices per triangle, consistently oriented.</summary>
        public uint[] Triangles() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_mesh_triangles(Handle, b, c, out l, out e));

        /// <summary>For each triangle, the input face it came from.</summary>
        public uint[] TriangleFaces() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_mesh_triangle_faces(Handle, b, c, out l, out e));

        /// <summary>The vertex indices of each boundary loop, in the faces' orientation.</summary>
        public uint[][] BoundaryLoops()
        {
            uint[] vertices, offsets;
            Buffers.Read((uint[] v, UIntPtr vc, out UIntPtr vl, uint[] o, UIntPtr oc, out UIntPtr ol, out IntPtr e) =>
                Native.appg_mesh_boundary_loops(Handle, v, vc, out vl, o, oc, out ol, out e), out vertices, out offsets);
            return Groups.Split(vertices, offsets);
        }

        public BoundaryLoopInfo BoundaryLoop(int index)
        {
            if (index < 0) throw new ArgumentOutOfRangeException(nameof(index));
            BoundaryLoopInfo info;
            IntPtr err;
            Errors.Check(Native.appg_mesh_boundary_loop(Handle, Buffers.Size(index), out info, out err), err);
            return info;
        }

        /// <summary>Warnings about the input (e.g. unreferenced vertices), one per line; "" when none.</summary>
        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_mesh_warnings(Handle, b, c, out l, out e)));

        public void Dispose() => Handle.Dispose();

        private delegate int CountFn(MeshHandle mesh, out UIntPtr n, out IntPtr err);

        private int Count(CountFn fn)
        {
            UIntPtr n;
            IntPtr err;
            Errors.Check(fn(Handle, out n, out err), err);
            return Buffers.Length(n);
        }
    }
}
