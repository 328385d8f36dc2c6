// One SafeHandle per opaque handle type: ReleaseHandle calls the matching appg_*_free, so a
// handle is freed exactly once, by Dispose or by the finalizer, never while a call is using it.
using System;
using System.Runtime.InteropServices;

namespace Appg
{
    public abstract class AppgHandle : SafeHandle
    {
        protected AppgHandle() : base(IntPtr.Zero, true) { }

        public override bool IsInvalid => handle == IntPtr.Zero;
    }

    public sealed class MeshHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_mesh_free(handle);
            return true;
        }
    }
}
