#!/usr/bin/env bash
# README demo: install what is missing, build the tools (if needed), plan a grasp of the can on the bundled
# table scene with BiGraspRRT and print the summary, then benchmark GraspRRT, BiGraspRRT, RRTConnect and the
# Oracle (RRTConnect to a known grasp) on it, 10 runs each, and print the median table.
#   scripts/run-demo.sh [extra ompl_grasp_plan arguments, e.g. --scorer harada]
# Outputs (JSON, trajectory CSV, benchmark log / db / plots) go to $OMPL_GRASP_DEMO_DIR (default build/demo).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${OMPL_GRASP_BUILD_DIR:-$root/build}"
out="${OMPL_GRASP_DEMO_DIR:-$build/demo}"
"$root/scripts/install-deps.sh"
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "== configuring the build in $build (cmake)"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" >/dev/null
fi
# The build's own progress lines ("[ 42%] Building CXX object ..."): a first build takes a few minutes.
echo "== building ompl_grasp_plan and ompl_grasp_benchmark in $build"
cmake --build "$build" -j2 --target ompl_grasp_plan ompl_grasp_benchmark
echo
mkdir -p "$out"
robot="$root/robots/wam7_bh280.urdf"
scene="$root/scenes/motion_bench_maker/table.yaml"

echo "== ompl_grasp_plan: BiGraspRRT, table scene, seed 1, 5 s"
status=0
"$build/examples/ompl_grasp_plan" --robot "$robot" --scene "$scene" --planner BiGraspRRT --time 5 --seed 1 \
  --json "$out/plan.json" --trajectory "$out/trajectory.csv" "$@" || status=$?
if [ "$status" -ne 0 ]; then
  echo "run-demo: ompl_grasp_plan exited with $status" >&2
  exit "$status"
fi

echo
echo "== ompl_grasp_benchmark: GraspRRT, BiGraspRRT, RRTConnect, Oracle; 10 runs each, 5 s limit"
"$build/examples/ompl_grasp_benchmark" --robot "$robot" --scene "$scene" \
  --planners GraspRRT,BiGraspRRT,RRTConnect,Oracle --runs 10 --time 5 --seed 1 --output "$out/table.log"
echo
"$root/scripts/bench-report.sh" "$out/table.log"
