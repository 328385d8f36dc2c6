// The source and sinks of a mesh (appg_ends). Like every stage class, it keeps the objects it was
// made from referenced, so a host may drop them in any order.
using System;

namespace Appg
{
    /// <summary>The chosen source and sinks (appg_ends).</summary>
    public sealed class Ends : IDisposable
    {
        internal readonly EndsHandle Handle;

        /// <summary>
        /// Source: the vertex set `sourceVertices` when given (then `sourceLoop` must be -1), else boundary loop
        /// `sourceLoop`, else (-1) the lowest loop. Sinks: the vertex set `sinkVertices` (split by loop) when given,
        /// else every other boundary loop.
        /// </summary>
        public Ends(Mesh mesh, long sourceLoop = -1, uint[] sourceVertices = null, uint[] sinkVertices = null)
        {
            IntPtr err;
            Errors.Check(Native.appg_ends_select(mesh.Handle, sourceLoop, sourceVertices, Buffers.Size(sourceVertices), sinkVertices,
                Buffers.Size(sinkVertices), out Handle, out err), err);
        }

        public uint[] Source() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_ends_source(Handle, b, c, out l, out e));

        /// <summary>The boundary loop the source is, or -1 for a vertex set on no single loop.</summary>
        public long SourceLoop
        {
            get
            {
                long loop;
                IntPtr err;
                Errors.Check(Native.appg_ends_source_loop(Handle, out loop, out err), err);
                return loop;
            }
        }

        public uint[][] Sinks()
        {
            uint[] v, o;
            Buffers.Read((uint[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                Native.appg_ends_sinks(Handle, a, ac, out al, b, bc, out bl, out e), out v, out o);
            return Groups.Split(v, o);
        }

        /// <summary>Findings about the ends (a source not facing down, ...), one per line; "" when none.</summary>
        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_ends_warnings(Handle, b, c, out l, out e)));

        public void Dispose() => Handle.Dispose();
    }
}
