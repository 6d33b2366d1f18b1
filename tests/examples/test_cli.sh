#!/usr/bin/env bash
# ctest case: ompl_grasp_plan end to end: exit codes 0 / 1 / 2, summary, JSON and CSV outputs, determinism.
#   test_cli.sh PLAN_TOOL SOURCE_DIR WORK_DIR
set -uo pipefail
plan="$1"; src="$2"; work="$3"
py=/usr/bin/python3
[ -x "$py" ] || py="$(command -v python3)"
rm -rf "$work"; mkdir -p "$work"
robot="$src/robots/wam7_bh280.urdf"
table="$src/scenes/motion_bench_maker/table.yaml"
fails=0

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect CODE PATTERN ARGS...: run the tool, check the exit code and that stdout+stderr match PATTERN
expect() {
  local code="$1" pattern="$2"; shift 2
  local out rc
  out="$("$plan" "$@" 2>&1)"; rc=$?
  if [ "$rc" -ne "$code" ]; then
    fail "exit $rc (expected $code): $*"; echo "$out" | tail -5
  elif ! grep -Eq -- "$pattern" <<<"$out"; then
    fail "output of '$*' does not match '$pattern'"; echo "$out" | tail -5
  fi
}

ok=(--robot "$robot" --scene "$table" --planner BiGraspRRT --time 5 --seed 3)

# success, with JSON and CSV
expect 0 "success: yes" "${ok[@]}" --json "$work/a.json" --trajectory "$work/a.csv"
expect 0 "execution: .* = transfer .* \+ close .* \+ lift" "${ok[@]}"
"$py" - "$work/a.json" <<'PY' || fail "JSON content"
import json, sys
j = json.load(open(sys.argv[1]))
need = ["path", "pre_grasp_state", "grasp_state", "hand_joints", "preshape", "contacts", "plan_time",
        "execution_duration", "execution_lower_bound", "breakdown", "planner", "seed", "params"]
missing = [k for k in need if k not in j]
assert not missing, missing
assert j["success"] is True and j["planner"] == "BiGraspRRT" and j["seed"] == 3
assert len(j["path"]) >= 3 and all(len(q) == 7 for q in j["path"])
assert j["path"][-1] == j["grasp_state"] and j["path"][-2] == j["pre_grasp_state"]
assert len(j["contacts"]) >= 3 and all(len(c["position"]) == 3 and len(c["normal"]) == 3 for c in j["contacts"])
assert j["execution_duration"] > j["arm_motion_duration"] >= j["execution_lower_bound"] > 0
assert set(j["breakdown"]) >= {"rrt", "approach", "scoring", "ik"}
PY
header="$(head -n1 "$work/a.csv")"
[[ "$header" == t,wam_j1,wam_j2,wam_j3,wam_j4,wam_j5,wam_j6,wam_j7,bh_* ]] || fail "CSV header: $header"
rows=$(($(wc -l <"$work/a.csv") - 1))
[ "$rows" -gt 100 ] || fail "CSV has only $rows rows"
"$py" - "$work/a.csv" "$work/a.json" <<'PY' || fail "CSV timing"
import csv, json, sys
rows = list(csv.reader(open(sys.argv[1])))[1:]
j = json.load(open(sys.argv[2]))
t = [float(r[0]) for r in rows]
assert t[0] == 0 and all(b > a for a, b in zip(t, t[1:]))
assert abs(t[-1] - j["execution_duration"]) < 0.0101, (t[-1], j["execution_duration"])
assert all(len(r) == 1 + 7 + len(j["hand_joints"]) for r in rows)
PY

# same seed, same result
expect 0 "success: yes" "${ok[@]}" --json "$work/b.json"
"$py" - "$work/a.json" "$work/b.json" <<'PY' || fail "not deterministic for the same seed"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ["path", "grasp_state", "hand_joints", "execution_duration"]:
    assert a[k] == b[k], k
PY

# stock planner, parameters and scorer
expect 0 "grasp: quality .* \(lp\)" --robot "$robot" --scene "$table" --planner RRTConnect --time 5 --seed 1 \
  --scorer lp --param range=1.0
expect 0 "success: yes" --robot "$robot" --scene "$table" --planner BiGraspRRT --time 5 --seed 1 \
  --param range=2.0 new_goal_probability=0.2 --param scorer=harada

# no grasp: exit 1 with the reason (target out of reach)
expect 1 "reason: .*Can1.*closest IK error" --robot "$robot" --scene "$table" --planner BiGraspRRT --time 60 \
  --seed 1 --base -2.5 0 0.5 0 --json "$work/none.json"
"$py" -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['success'] is False and j['reason']" \
  "$work/none.json" || fail "JSON of a failed run"

# bad input: exit 2 with a message
expect 2 "unknown planner 'Foo'" --robot "$robot" --scene "$table" --planner Foo --time 1 --seed 1
expect 2 "unknown parameter 'bogus'" "${ok[@]}" --param bogus=1
expect 2 "invalid value 'abc' for parameter 'range'" "${ok[@]}" --param range=abc
expect 2 "expected key=value" "${ok[@]}" --param range
expect 2 "grasp_probability" "${ok[@]}" --param grasp_probability=2
expect 2 "RRTConnect: unknown parameter 'scorer'" --robot "$robot" --scene "$table" --planner RRTConnect --time 1 \
  --seed 1 --param scorer=lp
expect 2 "scorer" "${ok[@]}" --scorer best
expect 2 "time limit" --robot "$robot" --scene "$table" --planner BiGraspRRT --time 0 --seed 1
expect 2 "seed must be >= 1" --robot "$robot" --scene "$table" --planner BiGraspRRT --time 1 --seed 0
expect 2 "nonexistent.yaml" --robot "$robot" --scene "$work/nonexistent.yaml" --planner BiGraspRRT --time 1 --seed 1
expect 2 "nonexistent.urdf" --robot "$work/nonexistent.urdf" --scene "$table" --planner BiGraspRRT --time 1 --seed 1
expect 2 "unknown object id 'Mug'" "${ok[@]}" --target Mug
expect 2 "start" "${ok[@]}" --start 0 -1.9 0 3 0 0
expect 2 "outside the joint limits" "${ok[@]}" --start 0 -2.5 0 3 0 0 0
expect 2 "in collision" "${ok[@]}" --start 0 1.57 0 0 0 0 0
expect 2 "base" "${ok[@]}" --base 0 0
expect 2 "--time" --robot "$robot" --scene "$table" --planner BiGraspRRT --seed 1
expect 2 "cannot open" "${ok[@]}" --json "$work/no/such/dir/x.json"
expect 2 "validate-physics" "${ok[@]}" --validate-physics
if [ -f "$src/examples/tools/HtmlReport.h" ] && [ -f "$src/examples/tools/HtmlReport.cpp" ]; then
  expect 0 "wrote .*a.html" "${ok[@]}" --html "$work/a.html"
  grep -qi "<html" "$work/a.html" || fail "--html wrote no HTML page"
else
  expect 2 "--html: not available in this build" "${ok[@]}" --html "$work/a.html"
fi
expect 0 "Usage|--planner" --help

if [ "$fails" -ne 0 ]; then
  echo "test_cli: $fails failure(s)"
  exit 1
fi
echo "test_cli: all checks passed"
