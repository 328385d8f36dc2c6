#!/usr/bin/env python3
"""The command line's CT against the library's, cold, on the two-branch prototype (issue 14).

    python3 bench/cli_ct.py [--runs 30] [--mesh FILE] [--compare NAME=APPG_BINARY ...]

Builds `appg` and `examples/bench_pipeline.rs` in release mode, writes the 700 mm two-branch
prototype (unless --mesh), then alternates, --runs times, one process each:
  - `appg run MESH --json` (CT: the stages only, the exports are timed apart), and any --compare
    binary the same way (e.g. one built from an earlier commit);
  - `bench_pipeline --mesh MESH --repeat 1`: the library on the same file, in the state the
    command line starts its stages in;
  - `bench_pipeline --repeat 1`: the library after building the prototype in its own process,
    which warms the process (on a 2-core VM 200 ms of busy CPU before the stages removes a 4 ms
    slow mode of the heat precompute).
Prints the median and quartiles of each, and the command line's stage medians. Alternating runs
share the machine's noise; compare within one run of this script, never across runs.
"""
import argparse
import json
import os
import re
import statistics
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WORK = os.path.join(ROOT, "target", "cli-ct")
APPG = os.path.join(ROOT, "target", "release", "appg")
BENCH = os.path.join(ROOT, "target", "release", "examples", "bench_pipeline")
# bench_pipeline's stages that appg's CT counts (it also times the figures, which CT does not).
STAGES = ["source_sinks", "heat_factor", "layer_field", "slice", "graph_gen", "dfs", "curve_adjust", "lattice", "path"]


def cli_ct(binary, mesh, stages):
    out = subprocess.run(
        [binary, "run", mesh, "-o", os.path.join(WORK, "out"), "--json", "-q"], capture_output=True, text=True
    )
    summary = json.loads(out.stdout)
    if stages is not None:
        for t in summary["timings"]:
            stages.setdefault(t["stage"], []).append(t["seconds"] * 1e3)
    return summary["ct_s"] * 1e3


def library_ct(extra):
    out = subprocess.run([BENCH, "--repeat", "1"] + extra, capture_output=True, text=True, check=True).stdout
    total = 0.0
    for line in out.splitlines():
        m = re.match(r"^(\w+)\s+([0-9.]+)", line)
        if m and m.group(1) in STAGES:
            total += float(m.group(2))
    return total


def spread(values):
    v = sorted(values)
    return "median %5.1f ms, quartiles %5.1f-%5.1f, min %5.1f" % (
        statistics.median(v),
        v[len(v) // 4],
        v[(3 * len(v)) // 4],
        v[0],
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--mesh")
    ap.add_argument("--compare", action="append", default=[], help="NAME=APPG_BINARY")
    args = ap.parse_args()
    subprocess.check_call(
        ["cargo", "build", "--release", "--quiet", "--bin", "appg", "--example", "bench_pipeline"], cwd=ROOT
    )
    os.makedirs(WORK, exist_ok=True)
    mesh = args.mesh
    if mesh is None:
        mesh = os.path.join(WORK, "two_branch.obj")
        subprocess.check_call([APPG, "prototype", "two-branch", "-o", mesh, "-q"])
    others = dict(c.split("=", 1) for c in args.compare)
    rows = {"appg run": [], **{name: [] for name in others}, "library, same file": [], "library, warmed": []}
    stages = {}
    for _ in range(args.runs):
        rows["appg run"].append(cli_ct(APPG, mesh, stages))
        for name, binary in others.items():
            rows[name].append(cli_ct(binary, mesh, None))
        rows["library, same file"].append(library_ct(["--mesh", mesh]))
        if args.mesh is None:
            rows["library, warmed"].append(library_ct([]))
    print("%d alternating cold runs on %s" % (args.runs, mesh))
    for name, values in rows.items():
        if values:
            print("%-20s %s" % (name, spread(values)))
    print("appg run, stage medians (ms): " + ", ".join(
        "%s %.2f" % (s, statistics.median(v)) for s, v in stages.items() if statistics.median(v) >= 0.1
    ))


if __name__ == "__main__":
    main()
