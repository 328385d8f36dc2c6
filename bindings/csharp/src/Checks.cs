// The checks after the path: the robot cell simulation (appg_simulation) and the structure check of
// every printed state (appg_structure), with their P/Invoke declarations.
using System;
using System.Linq;
using System.Runtime.InteropServices;

namespace Appg
{
    /// <summary>The ABI's APPG_ROBOT_ISSUE_* values: what a simulated program gets wrong.</summary>
    public enum RobotIssueKind : uint
    {
        OutOfReach = 0,
        JointLimit = 1,
        NearJointLimit = 2,
        WristSingularity = 3,
        ElbowSingularity = 4,
        ShoulderSingularity = 5,
        ConfigurationChange = 6,
        JointSpeed = 7,
        JointStep = 8,
        NozzleCollision = 9,
        ArmCollision = 10,
        PlateCollision = 11,
    }

    /// <summary>The ABI's APPG_LEVEL_* values: a warning runs with less margin, an error does not run.</summary>
    public enum IssueLevel : uint
    {
        Warning = 0,
        Error = 1,
    }

    /// <summary>appg_robot_summary: placement and figures (a worst value that does not exist is NaN, its visit Checks.None).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RobotSummary
    {
        public uint Feasible;
        public uint Automatic;
        /// <summary>BASE_DATA: X, Y, Z (mm), A, B, C (deg).</summary>
        public double BaseX, BaseY, BaseZ, BaseA, BaseB, BaseC;
        public UIntPtr Samples;
        public double ReachableShare;
        public UIntPtr ConfigChangesInRuns;
        public UIntPtr ConfigChangesAtTravels;
        public double WorstWristDeg;
        public uint WorstWristVisit;
        public double WorstLimitMarginDeg;
        public uint WorstLimitVisit;
        public uint WorstLimitJoint;
        public double MaxSpeedRatio;
        public uint MaxSpeedVisit;
        public double MinNozzleClearanceMm;
        public uint MinNozzleVisit;
        public double MinArmClearanceMm;
        public uint MinArmVisit;
        public double MinPlateClearanceMm;
        public uint MinPlateVisit;
        public double TimeS;
        public UIntPtr Errors;
        public UIntPtr Warnings;
    }

    /// <summary>appg_robot_issue: one problem over a stretch of samples of one move.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RobotIssue
    {
        public RobotIssueKind Kind;
        public IssueLevel Level;
        public uint Visit;
        public uint Strut;
        public uint Joint;
        public uint OtherStrut;
        public uint Sample;
        public uint FirstSample;
        public uint LastSample;
        public double Margin;
    }

    /// <summary>appg_structure_figures: the verdict and the worst state of a structure check.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct StructureFigures
    {
        public uint Pass;
        public double Tolerance;
        public UIntPtr States;
        public UIntPtr Unstable;
        public double WorstMm;
        public uint WorstNode;
        public UIntPtr WorstStruts;
        public double Seconds;
    }

    /// <summary>appg_structure_layer: one layer step's largest deflection (NaN: nothing moved) and verdict.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct StructureLayer
    {
        public uint Curve;
        public uint Branch;
        public uint Layer;
        public double MaxDisplacementMm;
        public uint Node;
        public uint Pass;
    }

    public static class Checks
    {
        /// <summary>APPG_NONE: no visit, strut, joint or node.</summary>
        public const uint None = uint.MaxValue;
    }

    /// <summary>The path simulated on a robot cell (appg_simulation).</summary>
    public sealed class Simulation : IDisposable
    {
        internal readonly SimulationHandle Handle;

        /// <summary>`optionsJson`: the robot cell options (docs/options.md; null: the KR6 R900 sixx with automatic placement).</summary>
        public Simulation(Lattice lattice, PrintPath path, string optionsJson = null, Monitor monitor = null)
        {
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            byte[] json = optionsJson == null ? null : Utf8.ToNative(optionsJson);
            Monitor.Check(monitor, Native.appg_robot_simulate(lattice.Handle, path.Handle, json, ref m, out Handle, out err), err);
        }

        public RobotSummary Summary()
        {
            RobotSummary s;
            IntPtr err;
            Errors.Check(Native.appg_simulation_summary(Handle, out s, out err), err);
            return s;
        }

        public RobotIssue[] Issues() =>
            Buffers.Read((RobotIssue[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_simulation_issues(Handle, b, c, out l, out e));

        /// <summary>A1..A6 (deg) of every sample, six per sample.</summary>
        public double[] Joints() =>
            Buffers.Read((double[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_simulation_joints(Handle, b, c, out l, out e));

        /// <summary>Per visit the sample it is reached at.</summary>
        public uint[] VisitSamples() =>
            Buffers.Read((uint[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_simulation_visit_samples(Handle, b, c, out l, out e));

        /// <summary>result.json's robot section as JSON text.</summary>
        public string ReportJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_simulation_report_json(Handle, b, c, out l, out e)));

        /// <summary>The path it simulated in `format` as simulated: KRL and RAPID are the simulated programs
        /// (`settingsJson` as for PrintPath.Export).</summary>
        public Export Export(PrintPath path, ExportFormat format, string settingsJson = null)
        {
            ExportHandle h;
            IntPtr err;
            byte[] settings = settingsJson == null ? null : Utf8.ToNative(settingsJson);
            Errors.Check(Native.appg_simulation_export(Handle, path.Handle, (uint)format, settings, out h, out err), err);
            return new Export(h);
        }

        public void Dispose() => Handle.Dispose();
    }

    /// <summary>The stiffness check of every printed state of a lattice (appg_structure).</summary>
    public sealed class Structure : IDisposable
    {
        internal readonly StructureHandle Handle;

        /// <summary>`optionsJson`: the structure options (docs/options.md; null: PLA, 1.5 mm tolerance).</summary>
        public Structure(Lattice lattice, string optionsJson = null, Monitor monitor = null)
        {
            IntPtr err;
            MonitorStruct m = Monitor.Of(monitor);
            byte[] json = optionsJson == null ? null : Utf8.ToNative(optionsJson);
            Monitor.Check(monitor, Native.appg_structure_analyse(lattice.Handle, json, ref m, out Handle, out err), err);
        }

        public StructureFigures Summary()
        {
            StructureFigures s;
            IntPtr err;
            Errors.Check(Native.appg_structure_summary(Handle, out s, out err), err);
            return s;
        }

        public StructureLayer[] Layers() =>
            Buffers.Read((StructureLayer[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_structure_layers(Handle, b, c, out l, out e));

        /// <summary>The pieces without support in state `state`, each as its nodes.</summary>
        public uint[][] Unsupported(int state)
        {
            uint[] nodes, offsets;
            Buffers.Read((uint[] a, UIntPtr ac, out UIntPtr al, uint[] b, UIntPtr bc, out UIntPtr bl, out IntPtr e) =>
                Native.appg_structure_unsupported(Handle, Buffers.Size(state), a, ac, out al, b, bc, out bl, out e), out nodes, out offsets);
            return Enumerable.Range(0, offsets.Length - 1)
                .Select(i => nodes.Skip((int)offsets[i]).Take((int)(offsets[i + 1] - offsets[i])).ToArray()).ToArray();
        }

        /// <summary>result.json's structure section as JSON text.</summary>
        public string ReportJson() =>
            Utf8.FromBuffer(Buffers.Read((byte[] b, UIntPtr c, out UIntPtr l, out IntPtr e) => Native.appg_structure_report_json(Handle, b, c, out l, out e)));

        public void Dispose() => Handle.Dispose();
    }

    public sealed class SimulationHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_simulation_free(handle);
            return true;
        }
    }

    public sealed class StructureHandle : AppgHandle
    {
        protected override bool ReleaseHandle()
        {
            Native.appg_structure_free(handle);
            return true;
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_path_checks_json(PathHandle path, byte[] json, UIntPtr capacity, out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_robot_simulate(LatticeHandle lattice, PathHandle path, byte[] optionsJson, ref MonitorStruct monitor,
            out SimulationHandle simulation, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_simulation_free(IntPtr simulation);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_summary(SimulationHandle simulation, out RobotSummary summary, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_issues(SimulationHandle simulation, [Out] RobotIssue[] issues, UIntPtr capacity,
            out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_joints(SimulationHandle simulation, double[] joints, UIntPtr capacity, out UIntPtr len,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_visit_samples(SimulationHandle simulation, uint[] samples, UIntPtr capacity,
            out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_report_json(SimulationHandle simulation, byte[] json, UIntPtr capacity, out UIntPtr len,
            out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_simulation_export(SimulationHandle simulation, PathHandle path, uint format, byte[] settingsJson,
            out ExportHandle export, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_structure_analyse(LatticeHandle lattice, byte[] optionsJson, ref MonitorStruct monitor,
            out StructureHandle structure, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)] internal static extern void appg_structure_free(IntPtr structure);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_structure_summary(StructureHandle structure, out StructureFigures figures, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_structure_layers(StructureHandle structure, [Out] StructureLayer[] layers, UIntPtr capacity,
            out UIntPtr len, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_structure_unsupported(StructureHandle structure, UIntPtr state, uint[] nodes, UIntPtr capacity,
            out UIntPtr len, uint[] offsets, UIntPtr offsetsCapacity, out UIntPtr offsetsLen, out IntPtr err);
        [DllImport(Lib, CallingConvention = Cdecl)]
        internal static extern int appg_structure_report_json(StructureHandle structure, byte[] json, UIntPtr capacity, out UIntPtr len,
            out IntPtr err);
    }
}
