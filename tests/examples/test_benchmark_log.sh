#!/usr/bin/env bash
# ctest case: a tiny ompl_grasp_benchmark run (2 planners x 2 runs x 1 s) whose log must convert with
# ompl_benchmark_statistics into a database holding the runs and the breakdown / execution properties; then
# scripts/bench-report.sh on it, and the benchmark's bad-input exits.
#   test_benchmark_log.sh BENCHMARK_TOOL SOURCE_DIR WORK_DIR
set -euo pipefail
bench="$1"; src="$2"; work="$3"
py=/usr/bin/python3
[ -x "$py" ] || py="$(command -v python3)"
rm -rf "$work"; mkdir -p "$work"
robot="$src/robots/wam7_bh280.urdf"
table="$src/scenes/motion_bench_maker/table.yaml"

"$bench" --robot "$robot" --scene "$table" --planners BiGraspRRT,RRTConnect --runs 2 --time 1 --seed 1 \
  --output "$work/tiny.log" --param BiGraspRRT.range=2.0 2>"$work/progress.txt"
grep -q "\[4/4\] RRTConnect run 2/2" "$work/progress.txt" || { echo "no progress on stderr"; cat "$work/progress.txt"; exit 1; }

stats="$(command -v ompl_benchmark_statistics.py || command -v ompl_benchmark_statistics || true)"
[ -n "$stats" ] || stats="$(find / -xdev -name 'ompl_benchmark_statistics*' -type f 2>/dev/null | head -n1)"
"$py" "$stats" "$work/tiny.log" -d "$work/tiny.db" >"$work/statistics.txt" 2>&1 || { cat "$work/statistics.txt"; exit 1; }
"$py" - "$work/tiny.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
planners = dict(db.execute("SELECT id, name FROM plannerConfigs"))
assert sorted(planners.values()) == ["geometric_BiGraspRRT", "geometric_RRTConnect"], planners
cols = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
need = {"time", "solved", "time_rrt", "time_approach", "time_scoring", "time_ik", "grasp_attempts",
        "grasp_quality", "goal_roots", "execution_duration", "execution_lower_bound"}
assert need <= cols, need - cols
for pid, name in planners.items():
    runs = db.execute("SELECT solved, time, time_rrt, execution_duration, execution_lower_bound FROM runs "
                      "WHERE plannerid = ?", (pid,)).fetchall()
    assert len(runs) == 2, (name, runs)
    for solved, time, rrt, execution, bound in runs:
        assert time > 0, (name, time)
        assert rrt is not None and rrt >= 0
        if solved:
            assert execution > bound > 0, (name, execution, bound)
print("benchmark db: 2 planners x 2 runs with breakdown and execution properties")
PY

"$src/scripts/bench-report.sh" "$work/tiny.log" >"$work/report.txt"
grep -Eq "^BiGraspRRT +2 " "$work/report.txt" && grep -Eq "^RRTConnect +2 " "$work/report.txt" || { cat "$work/report.txt"; exit 1; }
[ -f "$work/tiny.db" ]

# bad input exits 2
for args in "--planners Foo" "--planners BiGraspRRT,BiGraspRRT" "--planners BiGraspRRT --param RRT.range=1" \
            "--planners BiGraspRRT --param BiGraspRRT.bogus=1" "--planners BiGraspRRT --param range=1"; do
  set +e
  # shellcheck disable=SC2086
  "$bench" --robot "$robot" --scene "$table" $args --runs 1 --time 1 --seed 1 --output "$work/bad.log" 2>"$work/err.txt"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "expected exit 2 for '$args', got $rc"; cat "$work/err.txt"; exit 1; }
  grep -q "error:" "$work/err.txt" || { echo "no message for '$args'"; exit 1; }
done
echo "test_benchmark_log: OK"
