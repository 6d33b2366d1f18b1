#!/usr/bin/env bash
# Run the planner benchmark of docs/BENCHMARKS.md on every bundled scene and print the tables.
#
#   scripts/run-benchmarks.sh [OUT_DIR] [RUNS] [SHAPE_RUNS]
#
# Builds (scripts/build.sh) if needed, then for each scene runs ompl_grasp_benchmark with GraspRRT,
# BiGraspRRT, RRTConnect (with GraspGoalRegion) and Oracle (RRTConnect to a fixed grasp state), 5 s limit,
# seed 1: RUNS runs (default 50) on the three motion_bench_maker scenes and SHAPE_RUNS (default 20) on the
# seven per-shape scenes. Each log goes through scripts/bench-report.sh (database, PDF, table), and the
# BiGraspRRT ratios to Oracle and GraspRRT are printed per scene. Logs and reports land in OUT_DIR
# (default build/benchmarks). Takes about 20-40 min on 2 cores (GraspRRT uses its 5 s on the hard scenes).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build/benchmarks}"
runs="${2:-50}"
shape_runs="${3:-20}"
build="${BUILD_DIR:-$root/build}"
for v in "RUNS=$runs" "SHAPE_RUNS=$shape_runs"; do
  if ! [[ "${v#*=}" =~ ^[1-9][0-9]*$ ]]; then
    echo "run-benchmarks: ${v%%=*} must be a positive integer, got '${v#*=}'" >&2
    echo "usage: $0 [OUT_DIR] [RUNS] [SHAPE_RUNS]" >&2
    exit 2
  fi
done
[ -x "$build/examples/ompl_grasp_benchmark" ] || "$root/scripts/build.sh" "$build"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); load: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u +%F)"
for scene in motion_bench_maker/table motion_bench_maker/box motion_bench_maker/bookshelf_small \
             shape_sphere shape_ellipsoid shape_box shape_cylinder shape_capsule shape_cone shape_truncated_cone; do
  n="$runs"
  case "$scene" in shape_*) n="$shape_runs" ;; esac
  name="$(basename "$scene")"
  log="$out/$name.log"
  echo
  echo "## $scene ($n runs per planner)"
  "$build/examples/ompl_grasp_benchmark" --robot "$root/robots/wam7_bh280.urdf" --scene "$root/scenes/$scene.yaml" \
    --planners GraspRRT,BiGraspRRT,RRTConnect,Oracle --runs "$n" --time 5 --seed 1 --output "$log" 2>/dev/null
  "$root/scripts/bench-report.sh" "$log" | grep -v '^database:\|^plots:\|^summary:'
  /usr/bin/python3 - "${log%.log}.db" <<'EOF'
import sqlite3, statistics, sys
db = sqlite3.connect(sys.argv[1])
cols = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
med, solve = {}, {}
for pid, name in db.execute("SELECT id, name FROM plannerConfigs"):
    t = [r[0] for r in db.execute("SELECT time FROM runs WHERE plannerid = ?", (pid,))]
    med[name.replace("geometric_", "")] = statistics.median(t) if t else None
    if "time_solve" in cols:
        t = [r[0] for r in db.execute("SELECT time_solve FROM runs WHERE plannerid = ? AND time_solve IS NOT NULL",
                                      (pid,))]
        solve[name.replace("geometric_", "")] = statistics.median(t) if t else None
b, o, g = med.get("BiGraspRRT"), med.get("Oracle"), med.get("GraspRRT")
if b and o and g:
    print(f"ratios (OMPL time): BiGraspRRT / Oracle = {b / o:.2f}, BiGraspRRT / GraspRRT = {b / g:.3f}")
b, o, g = solve.get("BiGraspRRT"), solve.get("Oracle"), solve.get("GraspRRT")
if b and o and g:
    print(f"ratios (solve time): BiGraspRRT / Oracle = {b / o:.2f}, BiGraspRRT / GraspRRT = {b / g:.3f}")
pid = [p for p, n in db.execute("SELECT id, name FROM plannerConfigs") if n.endswith("BiGraspRRT")]
if pid:
    rows = db.execute("SELECT time, execution_duration, arm_motion_duration, execution_lower_bound FROM runs "
                      "WHERE plannerid = ? AND solved = 1", (pid[0],)).fetchall()
    total = sorted(t + e for t, e, _, _ in rows if e is not None)
    ratio = [a / lb for _, _, a, lb in rows if a and lb]
    if total:
        print(f"BiGraspRRT plan + execution: median {statistics.median(total):.2f} s, max {total[-1]:.2f} s, "
              f"{sum(x < 5.0 for x in total)}/{len(total)} runs < 5 s; arm motion / lower bound: median "
              f"{statistics.median(ratio):.3f}, max {max(ratio):.3f}")
EOF
done
