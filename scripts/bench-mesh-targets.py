#!/usr/bin/env python3
"""Mesh-target benchmark (issue 14): BiGraspRRT on each bundled mesh or point-cloud target and on its exact primitive
twin, runs interleaved (A, B, A, B, ...) so that the machine's drift hits both alike. Prints success within the time
limit and the median plan time of each, and the mesh/primitive ratio. A program, not a test.

Usage: scripts/bench-mesh-targets.py [--runs N] [--time S] [--build DIR] [--only SCENE,...]
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAIRS = [("mesh_targets/scanned_can", "mesh_targets/scanned_can_exact"),
         ("mesh_targets/juice_box_points", "mesh_targets/juice_box_exact"),
         ("mesh_targets/mug", None), ("mesh_targets/bottle", None), ("mesh_targets/soap", None),
         ("mesh_targets/box_mug", None), ("mesh_targets/box_scanned_can", None), ("mesh_targets/shelf_bottle", None),
         ("mesh_targets/shelf_scanned_can", None)]


def plan(build, scene, seed, time_limit, out):
    cmd = [os.path.join(build, "examples", "ompl_grasp_plan"), "--robot", os.path.join(ROOT, "robots/wam7_bh280.urdf"),
           "--scene", os.path.join(ROOT, "scenes", scene + ".yaml"), "--planner", "BiGraspRRT", "--time",
           str(time_limit), "--seed", str(seed), "--json", out]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        r = json.load(f)
    return bool(r["success"]), float(r["plan_time"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--only", help="comma-separated mesh scenes (e.g. mesh_targets/mug) to run, default all")
    a = ap.parse_args()
    if a.runs < 1 or a.time <= 0:
        ap.error("--runs must be >= 1 and --time > 0")
    out = os.path.join(tempfile.mkdtemp(prefix="ompl_grasp_mesh_bench_"), "r.json")
    print("| target | runs | success | median plan (ms) | primitive twin | success | median plan (ms) | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    only = set(a.only.split(",")) if a.only else None
    for mesh, exact in PAIRS:
        if only is not None and mesh not in only:
            continue
        res = {mesh: [], exact: []}
        for seed in range(1, a.runs + 1):
            for scene in (mesh, exact):
                if scene:
                    res[scene].append(plan(a.build, scene, seed, a.time, out))
        def summary(rs):
            ok = [t for s, t in rs if s]
            return len(ok), (statistics.median(ok) * 1e3 if ok else float("nan"))
        ns, ms = summary(res[mesh])
        row = "| %s | %d | %.1f %% | %.2f |" % (mesh, a.runs, 100.0 * ns / a.runs, ms)
        if exact:
            ne, me = summary(res[exact])
            row += " %s | %.1f %% | %.2f | %.2f |" % (exact, 100.0 * ne / a.runs, me, ms / me)
        else:
            row += " - | - | - | - |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
