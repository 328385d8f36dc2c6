using System;
using System.Linq;

namespace Appg.Tests
{
    // The checks after the path: the robot cell simulation (a given base frame, so it runs in seconds
    // under valgrind) and the structure check of every printed state, by stage and from the pipeline.
    internal static class ChecksTests
    {
        private const string Robot = "{\"sampling\": {\"max_step_mm\": 5, \"max_step_deg\": 5}, " +
            "\"placement\": {\"base\": {\"x\": 780, \"y\": 0, \"z\": 0, \"a\": -90, \"b\": 0, \"c\": 0}}}";

        internal static void Run()
        {
            PrototypeOptions proto = PrototypeOptions.Default;
            proto.Height = 250;
            proto.Resolution = new Resolution { Kind = ResolutionKind.SegmentsAroundRoot, Value = 16 };
            using (var c = new Stages(Mesh.TwoBranch(proto)))
            {
                RobotCell(c.Lattice, c.Path);
                StructureCheck(c.Lattice, c.Order);
                Check.Equal("{\"robot\":null,\"structure\":null}", c.Path.ChecksJson(), "a path built by stage has no checks");
                using (PrintPath run = PrintPath.Run(c.Mesh, "{\"structure\": {}}", null))
                    Check.That(run.ChecksJson().Contains("\"structure\":{"), "the pipeline returns the structure check");
            }
        }

        private static void RobotCell(Lattice lattice, PrintPath path)
        {
            using (var sim = new Simulation(lattice, path, Robot))
            {
                RobotSummary s = sim.Summary();
                Check.That(s.Automatic == 0 && s.BaseX == 780 && s.BaseA == -90, "the given base frame");
                Check.That(s.Feasible == 1 && s.ReachableShare == 1.0, "every visit reachable");
                RobotIssue[] issues = sim.Issues();
                Check.Equal((int)s.Errors.ToUInt64(), issues.Count(i => i.Level == IssueLevel.Error), "errors counted by their issues");
                Check.That(issues.All(i => i.LastSample < s.Samples.ToUInt64() && i.FirstSample <= i.Sample), "issue samples");
                Check.Equal((int)(6 * s.Samples.ToUInt64()), sim.Joints().Length, "six axis values per sample");
                uint[] at = sim.VisitSamples();
                Check.Equal(path.Visits().Length, at.Length, "a sample per visit");
                Check.That(sim.ReportJson().Contains("\"placement\""), "the report has the placement");
                using (Export krl = sim.Export(path, ExportFormat.Krl))
                    Check.That(krl.Files()[0].Text.Contains("PTP APPG_START"), "the KRL starts at the simulated pose");
                using (Export rapid = sim.Export(path, ExportFormat.Rapid))
                    Check.That(rapid.Files()[0].Text.Contains("MoveAbsJ appg_start"), "the RAPID starts at the simulated pose");
            }
            Check.Throws(Status.InvalidArgument, "tool.length",
                () => new Simulation(lattice, path, "{\"tool\": {\"length\": -1}}").Dispose(), "a negative nozzle length");
        }

        private static void StructureCheck(Lattice lattice, Order order)
        {
            using (var st = new Structure(lattice))
            {
                StructureFigures s = st.Summary();
                StructureLayer[] layers = st.Layers();
                Check.Sequence(order.Curves(), layers.Select(l => l.Curve), "one layer step per curve, in printing order");
                Check.That(s.Pass == 1 && s.Unstable.ToUInt64() == 0 && s.WorstMm < s.Tolerance, "the prototype stands");
                Check.Equal(s.WorstMm, layers.Where(l => !double.IsNaN(l.MaxDisplacementMm)).Max(l => l.MaxDisplacementMm),
                    "the worst state is the worst layer's");
                Check.Equal(0, st.Unsupported(0).Length, "the first state is supported");
                Check.That(st.ReportJson().Contains("\"states\""), "the report has the states");
            }
            Check.Throws(Status.InvalidArgument, "tolerance", () => new Structure(lattice, "{\"tolerance\": 0}").Dispose(), "a zero tolerance");
        }
    }
}
