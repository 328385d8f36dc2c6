// The lattice (appg_lattice), the printing path (appg_path) with its reports and exports, and the
// whole pipeline in one call with progress and a cancel token (appg_cancel_token).
using System;
using System.Linq;

namespace Appg
{
    /// <summary>The ABI's APPG_STRUT_* values: what a strut (or the move into a visit) is.</summary>
    public enum StrutKind : uint
    {
        HorizontalZigzag = 0,
        Horizontal = 1,
        VerticalZigzag = 2,
        InclinedZigzag = 3,
        Travel = 4,
    }

    /// <summary>The ABI's APPG_EXPORT_* formats of PrintPath.Export.</summary>
    public enum ExportFormat : uint
    {
        Rapid = 0,
        Gcode = 1,
        Csv = 2,
        Obj = 3,
        Ply = 4,
        Krl = 5,
    }

    /// <summary>One file of an export: its name and its text.</summary>
    public struct ExportFile
    {
        public string Name;
        public string Text;
    }

    /// <summary>The files of one export of a path (appg_export), generated once.</summary>
    public sealed class Export : IDisposable
    {
        internal readonly ExportHandle Handle;

        internal Export(ExportHandle handle) { Handle = handle; }

        /// <summary>Every file (one for most formats; the main program and its parts for KRL).</summary>
        public ExportFile[] Files()
        {
            UIntPtr n;
            IntPtr err;
            Errors.Check(Native.appg_export_n_files(Handle, out n, out err), err);
            return Enumerable.Range(0, Buffers.Length(n)).Select(i => new ExportFile
            {
                Name = Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) =>
                    Native.appg_export_file_name(Handle, (UIntPtr)i, b, c, out l, out e))),
                Text = Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) =>
                    Native.appg_export_file_text(Handle, (UIntPtr)i, b, c, out l, out e))),
            }).ToArray();
        }

        /// <summary>The text of a one-file export.</summary>
        public string Text() => Files().Single().Text;

        /// <summary>Writes every file into the existing `directory` (a KRL export removes the stale parts of a longer one).</summary>
        public void WriteTo(string directory)
        {
            if (directory == null) throw new ArgumentNullException(nameof(directory));
            IntPtr err;
            Errors.Check(Native.appg_export_write_dir(Handle, Utf8.ToNative(directory), out err), err);
        }

        public void Dispose() => Handle.Dispose();
    }

    /// <summary>The woven lattice (appg_lattice).</summary>
    public sealed class Lattice : IDisposable
    {
        internal readonly LatticeHandle Handle;
        private readonly Layers layers;

        /// <summary>`mesh` is needed only for the surface-normal offset mode (null otherwise).</summary>
        public Lattice(Layers adjusted, Graph graph, Order order, LatticeOptions options, Mesh mesh = null, Monitor monitor = null)
        {
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor, Native.appg_lattice_build(mesh == null ? new MeshHandle() : mesh.Handle, adjusted.Handle, graph.Handle,
                order.Handle, ref options, ref m, out Handle, out err), err);
            layers = adjusted;
        }

        public Point3[] Nodes() =>
            Point3.FromXyz(Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_nodes(Handle, b, c, out l, out e)));

        /// <summary>Per node (branch, layer, k, external) as flat quadruples.</summary>
        public uint[] NodePaths() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_node_paths(Handle, b, c, out l, out e));

        /// <summary>The nodes as a DataTree {branch;layer}: internal nodes first, then external, each by k.</summary>
        public TreeBranch<Point3>[] NodeTree()
        {
            Point3[] nodes = Nodes();
            uint[] paths = NodePaths();
            return Enumerable.Range(0, nodes.Length)
                .GroupBy(i => new { B = paths[4 * i], L = paths[4 * i + 1] })
                .OrderBy(g => g.Key.B).ThenBy(g => g.Key.L)
                .Select(g => new TreeBranch<Point3>(new[] { (int)g.Key.B, (int)g.Key.L },
                    g.OrderBy(i => paths[4 * i + 3]).ThenBy(i => paths[4 * i + 2]).Select(i => nodes[i]).ToArray()))
                .ToArray();
        }

        /// <summary>Struts as flat directed node pairs, in printing order.</summary>
        public uint[] Struts() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_struts(Handle, b, c, out l, out e));

        public StrutKind[] StrutKinds() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_strut_kinds(Handle, b, c, out l, out e))
                .Select(k => (StrutKind)k).ToArray();

        /// <summary>The joints: per joint the parent curve, then the first curve of each child branch.</summary>
        public uint[][] Joints() => Groups.Read(Handle, Native.appg_lattice_joints);

        /// <summary>The merges (cyclic inputs): per merge the merged curve, then each top curve merging into it.</summary>
        public uint[][] Merges() => Groups.Read(Handle, Native.appg_lattice_merges);

        /// <summary>What the build left out and why, one finding per line (a layer too short for any ring).</summary>
        public string Warnings() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_lattice_warnings(Handle, b, c, out l, out e)));

        public void Dispose() => Handle.Dispose();

        internal Layers Layers => layers;
    }

    /// <summary>A flag that stops a running PrintPath.Pipeline; Cancel() may be called from any thread.</summary>
    public sealed class CancelToken : IDisposable
    {
        internal readonly CancelTokenHandle Handle;

        public CancelToken()
        {
            IntPtr err;
            Errors.Check(Native.appg_cancel_token_new(out Handle, out err), err);
        }

        public void Cancel()
        {
            IntPtr err;
            Errors.Check(Native.appg_cancel_token_cancel(Handle, out err), err);
        }

        public void Dispose() => Handle.Dispose();
    }

    /// <summary>The printing path (appg_path).</summary>
    public sealed class PrintPath : IDisposable
    {
        internal readonly PathHandle Handle;
        private readonly Lattice lattice;

        public PrintPath(Lattice lattice, Graph graph, Layers adjusted, PathOptions options, Monitor monitor = null)
        {
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            Monitor.Check(monitor, Native.appg_path_build(lattice.Handle, graph.Handle, adjusted.Handle, ref options, ref m, out Handle, out err),
                err);
            this.lattice = lattice;
        }

        private PrintPath(PathHandle handle) { Handle = handle; }

        /// <summary>The whole pipeline; `optionsJson` null for defaults; `progress(stage, name)` as each stage starts.</summary>
        public static PrintPath Pipeline(Mesh mesh, string optionsJson, Action<uint, string> progress) =>
            Pipeline(mesh, optionsJson, progress == null ? (Action<uint, string, double>)null : (i, name, f) =>
            {
                if (f == 0.0) progress(i, name);
            }, null);

        /// <summary>
        /// The whole pipeline with within-stage progress `progress(stage, name, fraction)` (fraction 0 as a stage
        /// starts, up to 1 inside the long stages) and an optional cancel token, polled at each report: a cancel
        /// from the callback or another thread throws AppgException (Cancelled) within the running stage.
        /// An exception the callback throws cancels the run and is rethrown here.
        /// </summary>
        public static PrintPath Pipeline(Mesh mesh, string optionsJson, Action<uint, string, double> progress, CancelToken cancel)
        {
            using (var monitor = new Monitor(progress, cancel))
                return Run(mesh, optionsJson, monitor);
        }

        /// <summary>The whole pipeline under `monitor` (may be null).</summary>
        public static PrintPath Run(Mesh mesh, string optionsJson, Monitor monitor)
        {
            byte[] json = optionsJson == null ? null : Utf8.ToNative(optionsJson);
            PathHandle h;
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            int status = Native.appg_pipeline_run(mesh.Handle, json, ref m, out h, out err);
            try
            {
                Monitor.Check(monitor, status, err);
            }
            catch
            {
                h.Dispose();
                throw;
            }
            return new PrintPath(h);
        }

        public Point3[] Visits() =>
            Point3.FromXyz(Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_visits_xyz(Handle, b, c, out l, out e)));

        /// <summary>Per visit the unit tool axis (straight down is 0, 0, -1).</summary>
        public Point3[] VisitAxes() =>
            Point3.FromXyz(Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_visit_axes(Handle, b, c, out l, out e)));

        /// <summary>Per visit its lattice node and the kind of the move into it.</summary>
        public void VisitNodes(out uint[] nodes, out StrutKind[] kinds)
        {
            uint[] k;
            Buffers.Read((uint[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                Native.appg_path_visits(Handle, a, ac, out al, b, bc, out bl, out e), out nodes, out k);
            kinds = k.Select(x => (StrutKind)x).ToArray();
        }

        /// <summary>{"printability": ..., "figures": ...} as JSON text.</summary>
        public string ReportJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_report_json(Handle, b, c, out l, out e)));

        /// <summary>What PrintPath.Run checked after the path when its options had "robot" / "structure":
        /// {"robot": ... | null, "structure": ... | null} as JSON text (both null for a path built by stage).</summary>
        public string ChecksJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_path_checks_json(Handle, b, c, out l, out e)));

        /// <summary>The path exported in `format` with the robot and printer settings `settingsJson`
        /// ({"krl": {...}, "rapid": {...}, "gcode": {...}}, fields missing take their defaults; null: the defaults).</summary>
        public Export Export(ExportFormat format, string settingsJson = null)
        {
            ExportHandle h;
            IntPtr err;
            byte[] settings = settingsJson == null ? null : Utf8.ToNative(settingsJson);
            Errors.Check(Native.appg_path_export(Handle, (uint)format, settings, out h, out err), err);
            return new Export(h);
        }

        public void Dispose() => Handle.Dispose();

        internal Lattice Lattice => lattice;
    }
}
