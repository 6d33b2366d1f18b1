#!/usr/bin/env bash
# ctest case: a tiny ompl_grasp_benchmark run (2 planners x 2 runs x 1 s) whose log must convert with
# ompl_benchmark_statistics into a database holding the runs and the breakdown / execution properties; then
# scripts/bench-report.sh on it (table, summary PNG), a --validate-physics run (physics_pass / physics_drift
# properties; skipped when the tool was built without MuJoCo), and the benchmark's bad-input exits.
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
        "grasp_quality", "goal_roots", "execution_duration", "execution_lower_bound", "time_solve"}
assert need <= cols, need - cols
for pid, name in planners.items():
    runs = db.execute("SELECT solved, time, time_rrt, execution_duration, execution_lower_bound, time_solve "
                      "FROM runs WHERE plannerid = ?", (pid,)).fetchall()
    assert len(runs) == 2, (name, runs)
    for solved, time, rrt, execution, bound, solve in runs:
        assert time > 0, (name, time)
        # the planner's own solve() time: inside OMPL's run time, which adds the checker thread around it
        assert 0 < solve <= time, (name, solve, time)
        assert rrt is not None and rrt >= 0
        if solved:
            assert execution > bound > 0, (name, execution, bound)
print("benchmark db: 2 planners x 2 runs with breakdown and execution properties")
PY

"$src/scripts/bench-report.sh" "$work/tiny.log" >"$work/report.txt"
grep -Eq "^BiGraspRRT +2 " "$work/report.txt" && grep -Eq "^RRTConnect +2 " "$work/report.txt" || { cat "$work/report.txt"; exit 1; }
[ -f "$work/tiny.db" ]
# the summary PNG: a PNG file (magic bytes) of non-trivial size
png_ok() {
  [ -f "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] \
    && [ "$(stat -c %s "$1")" -gt 10000 ]
}
png_ok "$work/tiny.png" || { echo "bench-report: no summary PNG $work/tiny.png"; ls -l "$work"; cat "$work/report.txt"; exit 1; }
grep -q "summary:  $work/tiny.png" "$work/report.txt" || { cat "$work/report.txt"; exit 1; }

# --validate-physics: physics_pass BOOLEAN / physics_drift REAL per run, the log still converts
set +e
"$bench" --robot "$robot" --scene "$src/scenes/shape_cylinder.yaml" --planners BiGraspRRT --runs 2 --time 2 \
  --seed 1 --validate-physics --output "$work/phys.log" 2>"$work/phys_progress.txt"
rc=$?
set -e
if grep -q "built without MuJoCo (OMPL_GRASP_WITH_MUJOCO=OFF)" "$work/phys_progress.txt"; then
  [ "$rc" -eq 2 ] || { echo "--validate-physics without MuJoCo: exit $rc (expected 2)"; exit 1; }
  echo "built without MuJoCo: physics properties not checked"
else
  [ "$rc" -eq 0 ] || { echo "--validate-physics benchmark: exit $rc"; cat "$work/phys_progress.txt"; exit 1; }
  grep -Eq "\[2/2\] BiGraspRRT run 2/2: solved .*physics (pass|FAIL) \(drift" "$work/phys_progress.txt" \
    || { echo "no physics in the progress"; cat "$work/phys_progress.txt"; exit 1; }
  grep -q "physics_pass BOOLEAN" "$work/phys.log" && grep -q "physics_drift REAL" "$work/phys.log" \
    || { echo "physics properties missing from the log"; exit 1; }
  "$py" "$stats" "$work/phys.log" -d "$work/phys.db" >"$work/phys_statistics.txt" 2>&1 \
    || { cat "$work/phys_statistics.txt"; exit 1; }
  "$py" - "$work/phys.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
runs = db.execute("SELECT solved, physics_pass, physics_drift FROM runs").fetchall()
assert len(runs) == 2, runs
for solved, ok, drift in runs:
    assert solved == 1, runs  # the cylinder is solved in far less than 2 s
    assert ok in (0, 1), runs
    assert isinstance(drift, float) and drift >= 0, runs
print("physics benchmark db: 2 runs with physics_pass / physics_drift")
PY
  "$src/scripts/bench-report.sh" "$work/phys.log" >"$work/phys_report.txt"
  grep -Eq "^BiGraspRRT +2 .* [0-9.]+%$" "$work/phys_report.txt" || { cat "$work/phys_report.txt"; exit 1; }
  png_ok "$work/phys.png" || { echo "bench-report: no summary PNG for the physics log"; exit 1; }
fi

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
# a moving target (issue 16): every run an interception; the log in OMPL's format with the interception's times
"$bench" --robot "$robot" --scene "$src/scenes/conveyor_moving.yaml" --planners BiGraspRRT,RRTConnect --runs 2 \
  --time 5 --seed 1 --modelled-attempt-time 0.25 --output "$work/moving.log" 2>"$work/err.txt" \
  || { echo "moving-target benchmark failed"; cat "$work/err.txt"; exit 1; }
grep -q "moving-target runs" "$work/err.txt" || { echo "no moving-target summary"; cat "$work/err.txt"; exit 1; }
"$py" - "$work/moving.log" <<'PY' || exit 1
import sys
lines = open(sys.argv[1]).read().splitlines()
assert lines[0].startswith("OMPL version") and lines[1].startswith("Experiment "), lines[:2]
assert "2 planners" in lines and "2 runs per planner" in lines
assert any(l.startswith("target_velocity VARCHAR(64) = 0,-0.1,0") for l in lines)
for planner in ("geometric_BiGraspRRT", "geometric_RRTConnect"):
    i = lines.index(planner)
    n = int(lines[i + 2].split()[0])  # "<n> properties for each run" after "0 common properties"
    props = lines[i + 3:i + 3 + n]
    for p in ("time REAL", "solved BOOLEAN", "interception_time REAL", "execution_start REAL",
              "execution_duration REAL", "plan_and_execute_time REAL", "interception_attempts INTEGER"):
        assert p in props, (planner, p, props)
    runs = lines[i + 4 + n:i + 6 + n]
    assert lines[i + 3 + n] == "2 runs", lines[i + 3 + n]
    for r in runs:
        v = dict(zip(props, [x.strip() for x in r.split(";")]))
        if v["solved BOOLEAN"] == "1":
            assert float(v["interception_time REAL"]) > 0 and float(v["execution_duration REAL"]) > 0, v
            assert float(v["execution_start REAL"]) >= float(v["time REAL"]) - 1e-9 or v["modelled_plan_time REAL"], v
PY
# ... with an Oracle or the physics check: exit 2 naming them
for args in "--planners Oracle" "--planners BiGraspRRT --validate-physics" "--planners BiGraspRRT --target-velocity 0,nan,0" \
            "--planners BiGraspRRT --modelled-attempt-time -1"; do
  set +e
  # shellcheck disable=SC2086
  "$bench" --robot "$robot" --scene "$src/scenes/conveyor_moving.yaml" $args --runs 1 --time 1 --seed 1 \
    --output "$work/moving_bad.log" 2>"$work/err.txt"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "expected exit 2 for a moving target with '$args', got $rc"; cat "$work/err.txt"; exit 1; }
  grep -Eq "Oracle is not available for a moving target|validate-physics|--target-velocity|--modelled-attempt-time" \
    "$work/err.txt" \
    || { echo "no message for '$args'"; cat "$work/err.txt"; exit 1; }
done
echo "test_benchmark_log: OK"
