#!/usr/bin/env bash
# ctest case: ompl_grasp_plan end to end: exit codes 0 / 1 / 2 / 3, summary, JSON and CSV outputs, determinism,
# --validate-physics (skipped when the tool says it was built without MuJoCo).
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

# other robots (docs/ROBOT.md): the Panda with its hand file beside the URDF, and bad hand files
panda=(--robot "$src/robots/panda.urdf" --scene "$table" --planner BiGraspRRT --time 5 --seed 1)
expect 0 "contacts: .*panda_leftfinger.*panda_rightfinger" "${panda[@]}"
expect 2 "nope.hand.yaml: cannot open hand description file" "${panda[@]}" --hand "$work/nope.hand.yaml"
printf 'family: parallel_jaw\npalm_link: panda_hand\nfingers:\n  - {joints: [no_joint]}\n  - {joints: [panda_finger_joint2]}\n' \
  > "$work/bad.hand.yaml"
expect 2 "bad.hand.yaml: field 'fingers\[0\].joints': the URDF has no joint 'no_joint'" "${panda[@]}" --hand "$work/bad.hand.yaml"
# a 6-joint arm (the UR5e, placed by the table scene): 6 arm values in the JSON and CSV; a 7-value start refused
ur=(--robot "$src/robots/ur5e_2f85.urdf" --scene "$table" --planner BiGraspRRT --time 5 --seed 1)
expect 0 "success: yes" "${ur[@]}" --json "$work/ur.json" --trajectory "$work/ur.csv"
"$py" - "$work/ur.json" "$work/ur.csv" <<'PY' || fail "UR5e JSON / CSV"
import json, sys
j = json.load(open(sys.argv[1]))
assert len(j["arm_joint_names"]) == 6 and len(j["grasp_state"]) == 6, j["arm_joint_names"]
assert all(len(q) == 6 for q in j["path"] + j["lift"])
header = open(sys.argv[2]).readline().strip().split(",")
assert header[1:7] == j["arm_joint_names"] and header[7] == "gripper_finger_joint", header
PY
expect 2 "Config::start: expected 6 values, got 7 \(robot 'ur5e' has 6 arm joints\)" \
  "${ur[@]}" --start 0 0 0 0 0 0 0

# a ball wider than the straight fingers' gap (0.14 m): planned with opened fingers (JSON finger_opening), the
# trajectory opens them at the pre-grasp (hand values below the travel hand's 0) and is certified
sed 's/type: cylinder/type: sphere/; s/dimensions: \[0.12, 0.03\]/dimensions: [0.07]/' \
  "$src/scenes/shape_cylinder.yaml" > "$work/wide_ball.yaml"
expect 0 "success: yes" --robot "$robot" --scene "$work/wide_ball.yaml" --planner BiGraspRRT --time 5 --seed 1 \
  --json "$work/wide.json" --trajectory "$work/wide.csv"
"$py" - "$work/wide.json" "$work/wide.csv" <<'PY' || fail "wide ball JSON / CSV"
import csv, json, sys
j = json.load(open(sys.argv[1]))
assert 0.3 < j["finger_opening"] <= 0.8, j["finger_opening"]
assert abs(j["preshape"]["bh_j12"] + j["finger_opening"]) < 1e-9, j["preshape"]
assert j["certified"] is True, j.get("certify_note")
rows = list(csv.DictReader(open(sys.argv[2])))
assert float(rows[0]["bh_j12"]) == 0.0 and min(float(r["bh_j12"]) for r in rows) < -0.3
PY

# physics validation (MuJoCo lift and shake): JSON block, summary line, exit 0 on pass / 3 on failure
phys=(--robot "$robot" --scene "$src/scenes/shape_cylinder.yaml" --planner BiGraspRRT --time 5 --seed 1
      --validate-physics)
out="$("$plan" "${phys[@]}" --json "$work/p.json" 2>&1)"; rc=$?
if grep -q "built without MuJoCo (OMPL_GRASP_WITH_MUJOCO=OFF)" <<<"$out"; then
  [ "$rc" -eq 2 ] || fail "--validate-physics without MuJoCo: exit $rc (expected 2)"
  echo "test_cli: built without MuJoCo, physics checks skipped"
else
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then
    fail "--validate-physics: exit $rc (expected 0 or 3)"; echo "$out" | tail -5
  fi
  grep -Eq "^physics: (pass|FAIL)  drift [0-9]+\.[0-9]{3} m  lifted (yes|no)" <<<"$out" \
    || { fail "no physics summary line"; echo "$out" | tail -5; }
  "$py" - "$work/p.json" "$rc" <<'PY' || fail "physics JSON block"
import json, numbers, sys
p = json.load(open(sys.argv[1]))["physics"]
assert isinstance(p["pass"], bool) and isinstance(p["lifted"], bool), p
assert isinstance(p["drift_m"], numbers.Real) and not isinstance(p["drift_m"], bool) and p["drift_m"] >= 0, p
assert isinstance(p["reason"], str) and (p["reason"] == "") == p["pass"], p
assert (sys.argv[2] == "0") == p["pass"], (sys.argv[2], p)
PY
  # exit 3 when the planned grasp fails in simulation: sphere grasps often do (which seeds do depends on the
  # planner); every run's exit code must agree with its JSON, and at least one of the seeds should give 3
  seen3=0
  for seed in 1 2 3 4 5 6 7 8 9 10; do
    out="$("$plan" --robot "$robot" --scene "$src/scenes/shape_sphere.yaml" --planner BiGraspRRT --time 5 \
      --seed "$seed" --validate-physics --json "$work/p3.json" 2>&1)"; rc=$?
    if [ "$rc" -eq 3 ]; then
      seen3=1
      grep -Eq "^physics: FAIL  drift [0-9.]+ m  lifted (yes|no)  \(.+\)$" <<<"$out" \
        || { fail "exit 3 without a FAIL line (sphere, seed $seed)"; echo "$out" | tail -3; }
    elif [ "$rc" -ne 0 ]; then
      fail "--validate-physics on the sphere, seed $seed: exit $rc"; echo "$out" | tail -3; continue
    fi
    "$py" -c "import json,sys; p=json.load(open(sys.argv[1]))['physics']; assert p['pass'] == (sys.argv[2] == '0')" \
      "$work/p3.json" "$rc" || fail "exit $rc and the JSON physics block disagree (sphere, seed $seed)"
    [ "$seen3" -eq 1 ] && break
  done
  [ "$seen3" -eq 1 ] || echo "test_cli: warning: no sphere grasp failed the physics check; exit 3 not exercised"
  # no grasp: exit 1, no physics block
  expect 1 "reason: " --robot "$robot" --scene "$table" --planner BiGraspRRT --time 2 --seed 1 --base -2.5 0 0.5 0 \
    --validate-physics --json "$work/p1.json"
  "$py" -c "import json,sys; assert 'physics' not in json.load(open(sys.argv[1]))" "$work/p1.json" \
    || fail "physics block without a grasp"
  if [ -f "$src/examples/tools/HtmlReport.h" ] && [ -f "$src/examples/tools/HtmlReport.cpp" ]; then
    expect 0 "wrote .*p.html" "${phys[@]}" --html "$work/p.html"
    grep -q "<h2>Physics</h2>" "$work/p.html" || fail "--html: no physics section after --validate-physics"
  fi
fi
if [ -f "$src/examples/tools/HtmlReport.h" ] && [ -f "$src/examples/tools/HtmlReport.cpp" ]; then
  expect 0 "wrote .*a.html" "${ok[@]}" --html "$work/a.html"
  grep -qi "<html" "$work/a.html" || fail "--html wrote no HTML page"
else
  expect 2 "--html: not available in this build" "${ok[@]}" --html "$work/a.html"
fi
expect 0 "Usage|--planner" --help

# moving target (issue 16): --target-velocity, the scene's target_motion, bad values exit 2 naming the field
expect 0 "moving target: velocity \[0.000, -0.100, 0.000\] m/s, [0-9]+ interception attempt\(s\); interception at" \
  "${ok[@]}" --target-velocity 0,-0.1,0 --modelled-attempt-time 0.25 --json "$work/m.json" --trajectory "$work/m.csv"
"$py" - "$work/m.json" <<'PY' || fail "moving-target JSON content"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["success"] is True
assert j["target_velocity"] == [0.0, -0.1, 0.0], j["target_velocity"]
for k in ["interception_time", "grasp_time", "execution_start", "transfer_duration", "tracking_speed_ratio"]:
    assert isinstance(j[k], float), k
assert j["modelled_plan_time"] == 0.25 * len(j["interception_attempts"]), j["modelled_plan_time"]
assert j["execution_start"] >= j["modelled_plan_time"] - 1e-9
assert abs(j["interception_time"] - j["execution_start"] - j["transfer_duration"]) < 1e-9
assert j["grasp_time"] > j["interception_time"]
assert abs(j["total_time"] - j["execution_start"] - j["execution_duration"]) < 1e-9
assert j["interception_attempts"][-1]["accepted"] is True
assert "interception" in j["breakdown"] and j["certified"] is False
p = j["target_position_at_interception"]
assert abs(p[1] - (-0.1 * j["interception_time"])) < 1e-6, p
PY
# the same from the scene's target_motion block, and the static JSON has the keys as null
expect 0 "moving target: velocity \[0.000, -0.100, 0.000\]" --robot "$robot" --scene "$src/scenes/conveyor_moving.yaml" \
  --planner BiGraspRRT --time 5 --seed 2
"$py" -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['interception_time'] is None and j['target_velocity'] is None and j['modelled_plan_time'] is None" \
  "$work/a.json" || fail "static JSON: moving-target keys not null"
# running out of reach: exit 1 with the reason
expect 1 "reason: Can1 leaves the reachable part of its path before any feasible interception" "${ok[@]}" \
  --target-velocity 0,-0.4,0
expect 2 "--target-velocity: target velocity must be finite" "${ok[@]}" --target-velocity 0,nan,0
expect 2 "--target-velocity: target velocity must be finite" "${ok[@]}" --target-velocity inf,0,0
expect 2 "--target-velocity: target speed 2.5 m/s exceeds the maximum 2 m/s" "${ok[@]}" --target-velocity 0,2.5,0
expect 2 "--target-velocity: expected 3 comma-separated values" "${ok[@]}" --target-velocity 0,0.1
expect 2 "--target-velocity: expected VX,VY,VZ" "${ok[@]}" --target-velocity 0,fast,0
expect 2 "--modelled-attempt-time: expected a finite number of seconds >= 0" "${ok[@]}" --target-velocity 0,-0.1,0 \
  --modelled-attempt-time -1
sed '/^ompl_grasp:/,$d' "$table" > "$work/fast.yaml"
printf 'ompl_grasp:\n  base_pose: [0.2, 0, 0.5, 0]\n  target: Can1\n  start: [0, -1.9, 0, 3.0, 0, 0, 0]\n  target_motion: {linear_velocity: [0, 9, 0]}\n' >> "$work/fast.yaml"
expect 2 "fast.yaml: ompl_grasp.target_motion.linear_velocity: speed 9 m/s exceeds the maximum 2 m/s" \
  --robot "$robot" --scene "$work/fast.yaml" --planner BiGraspRRT --time 5 --seed 1

if [ "$fails" -ne 0 ]; then
  echo "test_cli: $fails failure(s)"
  exit 1
fi
echo "test_cli: all checks passed"
