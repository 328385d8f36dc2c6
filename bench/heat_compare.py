#!/usr/bin/env python3
"""Heat-method benchmark: appg against potpourri3d (geometry-central) and libigl, same meshes, same run.

    python3 bench/heat_compare.py [--sizes 5000,50000,300000] [--repeat 3] [--meshes regular,irregular] [--million]

Creates ./bench-venv (gitignored) and installs numpy, potpourri3d and libigl from PyPI into it on
first use, builds `examples/bench_heat.rs` in release mode, and for each size and mesh kind: runs our
solver (it builds a 20 mm x 160 mm open tube and writes the mesh: `regular`, the analytic
triangulation, or `irregular`, the same tube straight from marching tetrahedra), then potpourri3d
and libigl on the same mesh,
each in its own process so peak memory (ru_maxrss) is per library. Every timing is the minimum over
--repeat runs (the machine is shared). Our solver also runs on the intrinsic Delaunay triangulation
(`appg, intrinsic`: what potpourri3d does by default), alternating with the plain runs. Prints one
table: times, ours/theirs ratios (for `appg, intrinsic`: over appg's plain run), the mean difference
to ours and each library's mean relative error against the exact distance (z).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, "bench-venv")
PYTHON = os.path.join(VENV, "bin", "python")
WORK = os.path.join(ROOT, "target", "heat-bench")
PACKAGES = ["numpy", "potpourri3d", "libigl"]


def ensure_venv():
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if not os.path.exists(PYTHON):
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
        subprocess.check_call([PYTHON, "-m", "pip", "install", "-q"] + PACKAGES)
    os.execv(PYTHON, [PYTHON] + sys.argv)


def load_mesh(d):
    import numpy as np

    V = np.fromfile(os.path.join(d, "V.f64"), dtype="<f8").reshape(-1, 3)
    F = np.fromfile(os.path.join(d, "F.u32"), dtype="<u4").reshape(-1, 3).astype(np.int64)
    src = np.fromfile(os.path.join(d, "source.u32"), dtype="<u4").astype(np.int64)
    exact = np.fromfile(os.path.join(d, "exact.f64"), dtype="<f8")
    ours = np.fromfile(os.path.join(d, "ours.f64"), dtype="<f8")
    return V, F, src, exact, ours


def mean_relative_error(d, exact):
    import numpy as np

    m = exact > 0
    return float(np.mean(np.abs(d[m] - exact[m]) / exact[m]))


def worker(lib, d):
    """Times one library on the mesh in directory d; prints one JSON line."""
    import numpy as np

    V, F, src, exact, ours = load_mesh(d)
    top = np.where(V[:, 2] > V[:, 2].max() - 1e-9)[0]
    if lib == "potpourri3d":
        import potpourri3d as pp3d

        t0 = time.perf_counter()
        solver = pp3d.MeshHeatMethodDistanceSolver(V, F)
        t1 = time.perf_counter()
        dist = solver.compute_distance_multisource(list(src))
        t2 = time.perf_counter()
        solver.compute_distance_multisource(list(top))
        t3 = time.perf_counter()
    else:
        import igl

        t0 = time.perf_counter()
        data = igl.HeatGeodesicsData()
        igl.heat_geodesics_precompute(V, F, data)
        t1 = time.perf_counter()
        dist = igl.heat_geodesics_solve(data, src)
        t2 = time.perf_counter()
        igl.heat_geodesics_solve(data, top)
        t3 = time.perf_counter()
    dist = np.asarray(dist, dtype=float)
    dist = dist - dist[src].mean()
    print(
        json.dumps(
            {
                "precompute_s": t1 - t0,
                "solve_s": t2 - t1,
                "resolve_s": t3 - t2,
                "finite": bool(np.all(np.isfinite(dist))),
                "mean_relative_error": mean_relative_error(dist, exact),
                "mean_abs_diff_to_ours_mm": float(np.mean(np.abs(dist - ours))),
                "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            }
        )
    )


def best_of(runs):
    """Minimum of every timing and memory figure over the runs; the rest from the first run."""
    out = dict(runs[0])
    for key in out:
        if key.endswith("_s") or key.endswith("_mb"):
            out[key] = min(r[key] for r in runs)
    return out


def run_json(cmd):
    res = subprocess.run(["nice"] + cmd, capture_output=True, text=True)
    if res.returncode != 0:
        return {"error": (res.stderr or res.stdout).strip().splitlines()[-1:]}
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="5000,50000,300000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--meshes", default="regular,irregular")
    ap.add_argument("--million", action="store_true", help="also run ours alone at 1M vertices")
    ap.add_argument("--worker", nargs=2, metavar=("LIB", "DIR"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(*args.worker)
        return
    subprocess.check_call(["cargo", "build", "--release", "--quiet", "--example", "bench_heat"], cwd=ROOT)
    exe = os.path.join(ROOT, "target", "release", "examples", "bench_heat")
    sizes = [int(s) for s in args.sizes.split(",")]
    rows = []
    for n in sizes:
        for kind in args.meshes.split(","):
            flag = ["--irregular"] if kind == "irregular" else []
            d = os.path.join(WORK, f"{kind}-{n}")
            plain, intrinsic = [], []
            for _ in range(args.repeat):
                plain.append(run_json([exe, str(n), d] + flag))
                intrinsic.append(run_json([exe, str(n), d + "-intrinsic", "--intrinsic-delaunay"] + flag))
            ours = best_of(plain)
            ours["intrinsic"] = best_of(intrinsic)
            theirs = {}
            for lib in ["potpourri3d", "libigl"]:
                runs = [run_json([PYTHON, os.path.abspath(__file__), "--worker", lib, d]) for _ in range(args.repeat)]
                ok = [r for r in runs if "error" not in r]
                theirs[lib] = best_of(ok) if ok else runs[0]
            rows.append((n, kind, ours, theirs))
            print(json.dumps({"size": n, "mesh": kind, "ours": ours, "theirs": theirs}), file=sys.stderr)
    if args.million:
        d = os.path.join(WORK, "1000000")
        rows.append((1000000, "regular", run_json([exe, "1000000", d]), {}))

    def fmt(x, spec):
        return format(x, spec) if isinstance(x, (int, float)) else "-"

    print()
    print("| vertices | mesh | lib | precompute s | solve s | re-solve ms | total ours/theirs | peak MB | "
          "mean rel. error vs exact | mean abs diff to ours mm |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, kind, ours, theirs in rows:
        total_ours = ours.get("precompute_s", float("nan")) + ours.get("solve_s", float("nan"))
        print(f"| {ours.get('n_vertices', n)} | {kind} | appg | {fmt(ours.get('precompute_s'), '.3f')} | "
              f"{fmt(ours.get('solve_s'), '.4f')} | {fmt(1e3 * ours.get('resolve_median_s', float('nan')), '.1f')} | "
              f"1 | {fmt(ours.get('peak_rss_mb'), '.0f')} | {fmt(100 * ours.get('mean_relative_error', float('nan')), '.4f')}% | 0 |")
        flipped = ours.get("intrinsic")
        if flipped and "error" not in flipped:
            total = flipped["precompute_s"] + flipped["solve_s"]
            print(f"| {flipped['n_vertices']} | {kind} | appg, intrinsic ({flipped['intrinsic_flips']} flips) | "
                  f"{flipped['precompute_s']:.3f} | {flipped['solve_s']:.4f} | {1e3 * flipped['resolve_median_s']:.1f} | "
                  f"{total / total_ours:.3f} | {flipped['peak_rss_mb']:.0f} | "
                  f"{100 * flipped['mean_relative_error']:.4f}% | - |")
        for lib, r in theirs.items():
            if "error" in r:
                print(f"| {n} | {kind} | {lib} | failed: {r['error']} | | | | | | |")
                continue
            total = r["precompute_s"] + r["solve_s"]
            print(f"| {ours.get('n_vertices', n)} | {kind} | {lib} | {r['precompute_s']:.3f} | {r['solve_s']:.4f} | "
                  f"{1e3 * r['resolve_s']:.1f} | {total_ours / total:.3f} | {r['peak_rss_mb']:.0f} | "
                  f"{100 * r['mean_relative_error']:.4f}% | {r['mean_abs_diff_to_ours_mm']:.4f} |")


if __name__ == "__main__":
    ensure_venv()
    main()
