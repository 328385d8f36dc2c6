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

    public sealed class EndsHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_ends_free(handle);
            return true;
        }
    }

    public sealed class HeatSolverHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_heat_solver_free(handle);
            return true;
        }
    }

    public sealed class LayerFieldHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_layer_field_free(handle);
            return true;
        }
    }

    public sealed class LayersHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_layers_free(handle);
            return true;
        }
    }

    public sealed class GraphHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_graph_free(handle);
            return true;
        }
    }

    public sealed class OrderHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_order_free(handle);
            return true;
        }
    }

    public sealed class LatticeHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_lattice_free(handle);
            return true;
        }
    }

    public sealed class PathHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_path_free(handle);
            return true;
        }
    }

    public sealed class CancelTokenHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_cancel_token_free(handle);
            return true;
        }
    }

    public sealed class ExportHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_export_free(handle);
            return true;
        }
    }
}
