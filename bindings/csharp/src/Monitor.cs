// Progress and cancellation of the long calls (appg_monitor): the prototype builders, the heat
// method, slicing, the lattice, the path and the whole pipeline each take an optional Monitor, so
// a GH_TaskCapableComponent can report progress and stop any stage.
using System;
using System.Runtime.InteropServices;

namespace Appg
{
    /// <summary>
    /// Progress reports `progress(stage, name, fraction)` (fraction 0 as a stage starts, up to 1 within it; on the
    /// calling thread) and a cancel token for one long call at a time. Cancel() may be called from any thread or
    /// from the callback: the call then throws AppgException (Cancelled) within its current stage. An exception the
    /// callback throws also stops the call, and the call rethrows it.
    /// </summary>
    public sealed class Monitor : IDisposable
    {
        private readonly Action<uint, string, double> progress;
        private readonly CancelToken token;
        private readonly bool ownsToken;
        private readonly ProgressFn fn; // kept alive as long as the monitor
        private Exception raised;

        public Monitor(Action<uint, string, double> progress, CancelToken cancel = null)
        {
            this.progress = progress;
            ownsToken = cancel == null;
            token = cancel ?? new CancelToken();
            fn = Report;
        }

        public void Cancel() => token.Cancel();

        private void Report(IntPtr userdata, uint stage, IntPtr name, double fraction)
        {
            if (progress == null || raised != null) return;
            try { progress(stage, Utf8.FromNative(name), fraction); }
            catch (Exception e)
            {
                raised = e; // must not unwind through the library; stop the call instead
                token.Cancel();
            }
        }

        /// <summary>The appg_monitor of `monitor` (all zero for null: no progress, no cancel).</summary>
        internal static MonitorStruct Of(Monitor monitor) => monitor == null ? default(MonitorStruct) : new MonitorStruct
        {
            Progress = Marshal.GetFunctionPointerForDelegate(monitor.fn),
            Userdata = IntPtr.Zero,
            Cancel = monitor.token.Handle.DangerousGetHandle(),
        };

        /// <summary>Errors.Check of a monitored call, rethrowing what its callback threw.</summary>
        internal static void Check(Monitor monitor, int status, IntPtr err)
        {
            GC.KeepAlive(monitor);
            if (monitor != null && monitor.raised != null)
            {
                Exception e = monitor.raised;
                monitor.raised = null;
                Native.appg_error_free(err);
                throw e;
            }
            Errors.Check(status, err);
        }

        public void Dispose()
        {
            if (ownsToken) token.Dispose();
        }
    }
}
