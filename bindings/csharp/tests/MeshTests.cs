using System;
using System.Linq;

namespace Appg.Tests
{
    internal static class MeshTests
    {
        internal static Mesh Make(Reference r) => new Mesh(r.Doubles("mesh.xyz"), r.UInts("mesh.indices"), r.UInts("mesh.face_sizes"));

        internal static void Run(Reference r)
        {
            using (Mesh m = Make(r))
            {
                Check.Equal(r.Int("mesh.n_vertices"), m.VertexCount, "vertex count");
                Check.Equal(r.Int("mesh.n_triangles"), m.TriangleCount, "triangle count");
                Check.Equal(r.Int("mesh.n_faces"), m.FaceCount, "face count");
                Check.Equal(r.Int("mesh.n_boundary_loops"), m.BoundaryLoopCount, "boundary loop count");
                Check.Equal(0L, m.Genus, "genus");
                Check.Sequence(r.Doubles("mesh.xyz"), m.Positions(), "positions round-trip bit-exactly");
                Check.Sequence(r.UInts("mesh.triangles"), m.Triangles(), "triangles as Rust triangulated them");
                Check.Sequence(r.UInts("mesh.triangle_faces"), m.TriangleFaces(), "triangle faces");
                Check.Equal(m.VertexCount, m.Points().Length, "one point per vertex");

                uint[][] loops = m.BoundaryLoops();
                Check.Sequence(r.UInts("mesh.loop_vertices"), loops.SelectMany(l => l), "loop vertices");
                Check.Sequence(r.UInts("mesh.loop_offsets").Skip(1).Select(o => (int)o),
                    loops.Select((l, i) => loops.Take(i + 1).Sum(x => x.Length)), "loop offsets");
                double[] perimeters = r.Doubles("mesh.loop_perimeters");
                for (int i = 0; i < loops.Length; i++)
                {
                    BoundaryLoopInfo info = m.BoundaryLoop(i);
                    Check.Near(perimeters[i], info.Perimeter, 0, "perimeter of loop " + i);
                    Check.Equal(loops[i].Length, (int)info.NVertices.ToUInt64(), "loop " + i + " size");
                    Check.Near(1.0, Math.Abs(info.Normal.Z), 1e-9, "loop " + i + " normal along the axis");
                }
                Check.Throws(Status.InvalidArgument, "boundary loop " + loops.Length + " does not exist",
                    () => m.BoundaryLoop(loops.Length), "loop index out of range");
                Check.Equal("", m.Warnings(), "no warnings");
            }
            Malformed(r);
            Warnings(r);
        }

        private static void Malformed(Reference r)
        {
            double[] xyz = r.Doubles("mesh.xyz");
            uint[] idx = r.UInts("mesh.indices"), sizes = r.UInts("mesh.face_sizes");
            int nv = xyz.Length / 3;

            uint[] bad = (uint[])idx.Clone();
            bad[17] = 9001;
            Check.Throws(Status.InvalidMesh, "face 4 uses vertex 9001, but the mesh has " + nv + " vertices",
                () => new Mesh(xyz, bad, sizes), "index out of range");
            double[] nan = (double[])xyz.Clone();
            nan[3 * 5 + 1] = double.NaN;
            Check.Throws(Status.InvalidMesh, "vertex 5 has a non-finite", () => new Mesh(nan, idx, sizes), "NaN coordinate");
            Check.Throws(Status.InvalidMesh, "add up to " + idx.Length + " indices, but " + (idx.Length - 1),
                () => new Mesh(xyz, idx.Take(idx.Length - 1).ToArray(), sizes), "face sizes vs indices");
            Check.Throws(Status.InvalidMesh, "no faces", () => new Mesh(xyz, new uint[0], new uint[0]), "no faces");
            Check.Throws(Status.InvalidMesh, "closed",
                () => Mesh.FromTriangles(new double[] { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 },
                    new uint[] { 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2 }), "closed tetrahedron");
            Check.Throws(Status.InvalidMesh, "non-manifold edge (0, 1)",
                () => Mesh.FromTriangles(new double[] { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1 },
                    new uint[] { 0, 1, 2, 1, 0, 3, 0, 1, 4 }), "non-manifold edge");
            Check.Throws(Status.InvalidMesh, "2 connected components",
                () => Mesh.FromTriangles(new double[] { 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0 },
                    new uint[] { 0, 1, 2, 3, 4, 5 }), "two components");
            // Arrays go as (pointer, length), so a null array is an empty one to the library.
            Check.Throws(Status.InvalidMesh, "add up to " + idx.Length + " indices, but 0 indices were given",
                () => new Mesh(xyz, null, sizes), "null indices");
        }

        private static void Warnings(Reference r)
        {
            double[] more = r.Doubles("mesh.xyz").Concat(new[] { 9.0, 9.0, 9.0 }).ToArray();
            using (var m = new Mesh(more, r.UInts("mesh.indices"), r.UInts("mesh.face_sizes")))
            {
                string w = m.Warnings();
                Check.That(w.Contains("used by no face (first: vertex " + (more.Length / 3 - 1) + ")"), "unreferenced vertex warning: " + w);
            }
        }
    }
}
