#!/usr/bin/env bash
# ctest case: ompl_grasp_conveyor end to end: a short seeded run on scenes/conveyor.yaml (3 objects at 0.1 m/s on the
# modelled clock) and its JSON (keys, consistent counts, reasons), the same seed giving the same run, the same run
# replayed in MuJoCo (--validate-physics), and bad input
# (exit 2 naming the option or field). Never asserts wall-clock times.
#   test_conveyor.sh CONVEYOR_TOOL SOURCE_DIR WORK_DIR
set -uo pipefail
tool="$1"; src="$2"; work="$3"
py=/usr/bin/python3
[ -x "$py" ] || py="$(command -v python3)"
rm -rf "$work"; mkdir -p "$work"
robot="$src/robots/wam7_bh280.urdf"
scene="$src/scenes/conveyor.yaml"
fails=0

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect CODE PATTERN ARGS...: run the tool, check the exit code and that stdout+stderr match PATTERN
expect() {
  local code="$1" pattern="$2"; shift 2
  local out rc
  out="$("$tool" "$@" 2>&1)"; rc=$?
  if [ "$rc" -ne "$code" ]; then
    fail "exit $rc (expected $code): $*"; echo "$out" | tail -5
  elif ! grep -Eq -- "$pattern" <<<"$out"; then
    fail "output of '$*' does not match '$pattern'"; echo "$out" | tail -5
  fi
}

ok=(--robot "$robot" --scene "$scene" --belt-speed 0.1 --objects 3 --seed 2 --modelled-attempt-time 0.25)

# a short run: one line per object and the totals, and its JSON
expect 0 "attempted 3, picked [0-3], sorted [0-3]" "${ok[@]}" --json "$work/a.json"
"$py" - "$work/a.json" <<'PY' || fail "JSON content"
import json, sys
j = json.load(open(sys.argv[1]))
need = ["attempted", "picked", "sorted", "missed", "cycle_time_mean", "picks_per_minute", "objects", "phase_totals",
        "belt_speed", "seed", "duration"]
missing = [k for k in need if k not in j]
assert not missing, missing
assert j["attempted"] == 3 and len(j["objects"]) == 3
assert 0 <= j["sorted"] <= j["picked"] <= j["attempted"], (j["sorted"], j["picked"], j["attempted"])
assert len(j["missed"]) == j["attempted"] - j["picked"]
assert all(m["object"] and m["reason"] for m in j["missed"]), j["missed"]
assert j["picked"] >= 1, "nothing picked: %s" % j["missed"]
phases = {"plan", "wait", "transfer", "approach", "close", "lift", "carry", "release", "return"}
for o in j["objects"]:
    assert o["category_true"] in ("box", "cylinder", "sphere"), o
    assert o["category_identified"], o
    assert phases <= set(o["phases"]), o["phases"]
    assert o["outcome"] in ("sorted", "misplaced", "missed", "dropped"), o
    if o["picked"]:
        assert o["interception_time"] > o["cycle_start"] and o["cycle_time"] > 0, o
        assert o["phases"]["transfer"] > 0 and o["phases"]["carry"] >= 0
    if o["outcome"] == "sorted":
        assert o["bin"] == "bin_" + o["category_true"] == "bin_" + o["category_identified"], o
n_sorted = sum(o["outcome"] == "sorted" for o in j["objects"])
assert n_sorted == j["sorted"]
starts = [o["cycle_start"] for o in j["objects"]]
assert all(b >= a for a, b in zip(starts, starts[1:])), starts  # a continuous time line
if j["picked"]:
    assert j["cycle_time_mean"] > 0 and j["picks_per_minute"] > 0
assert phases <= set(j["phase_totals"])
PY

# the same seed on the modelled clock: the same run
"$tool" "${ok[@]}" --json "$work/b.json" >/dev/null 2>&1 || fail "second run"
"$py" - "$work/a.json" "$work/b.json" <<'PY' || fail "determinism"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
key = lambda j: [(o["object"], o["category_true"], o["category_identified"], o["outcome"], o["bin"],
                  round(o["interception_time"] or 0, 9), round(o["cycle_start"], 9)) for o in j["objects"]]
assert key(a) == key(b), (key(a), key(b))
PY

# the bundled meshes: seed 9 has two mugs (a polyhedron: the surface mesh is the planning target, bin_other)
"$tool" --robot "$robot" --scene "$scene" --belt-speed 0.1 --objects 3 --seed 9 --modelled-attempt-time 0.25 --meshes \
  --json "$work/m.json" > "$work/m.txt" 2>&1 || fail "mesh run: exit $?"
"$py" - "$work/m.json" <<'PY' || fail "mesh run JSON"
import json, sys
j = json.load(open(sys.argv[1]))
mugs = [o for o in j["objects"] if o["shape_true"].get("mesh") == "mug"]
assert mugs, [o["shape_true"] for o in j["objects"]]
for o in mugs:
    assert o["category_true"] == "other" and o["category_identified"] == "other", o
    assert o["outcome"] != "sorted" or o["bin"] == "bin_other", o
assert 0 <= j["sorted"] <= j["picked"] <= j["attempted"] == 3
PY

# --validate-physics: every pick replayed in MuJoCo; sorted counts what came to rest in the right bin (a build
# without MuJoCo refuses the option with exit 2)
out="$("$tool" "${ok[@]}" --validate-physics --json "$work/p.json" 2>&1)"; rc=$?
if [ "$rc" -eq 2 ] && grep -q "built without MuJoCo" <<<"$out"; then
  echo "physics: not built (OMPL_GRASP_WITH_MUJOCO=OFF)"
elif [ "$rc" -ne 0 ]; then
  fail "--validate-physics run: exit $rc"; echo "$out" | tail -5
else
  grep -q "physics (MuJoCo replay of every pick" <<<"$out" || fail "--validate-physics: no physics line"
  "$py" - "$work/p.json" "$work/a.json" <<'PY' || fail "--validate-physics JSON"
import json, sys
j, a = (json.load(open(p)) for p in sys.argv[1:3])
assert j["physics"] is True and a["physics"] is False
assert j["sorted_kinematic"] == a["sorted"], (j["sorted_kinematic"], a["sorted"])  # the same plans
outcomes = {"sorted", "misplaced", "dropped", "not picked up", "robot hit", "unstable"}
n = 0
for o in j["objects"]:
    p = o["physics"]
    if not o["picked"]:
        assert p is None, o
        continue
    assert p["outcome"] in outcomes, p
    assert len(p["final_position"]) == 3 and p["simulated_time"] > 0, p
    if p["outcome"] == "sorted":
        n += 1
        assert p["bin"] == "bin_" + o["category_true"] and p["lifted"], p
    else:
        assert p["reason"], p
assert n == j["sorted"], (n, j["sorted"])
PY
fi

# bad input: exit 2 naming the option or field
base=(--robot "$robot" --scene "$scene" --objects 3 --seed 1)
expect 2 "--belt-speed" "${base[@]}" --belt-speed nan
expect 2 "--belt-speed" "${base[@]}" --belt-speed inf
expect 2 "--belt-speed" "${base[@]}" --belt-speed 0
expect 2 "--belt-speed" "${base[@]}" --belt-speed -0.1
expect 2 "--belt-speed.*2" "${base[@]}" --belt-speed 2.5
expect 2 "--belt-speed" "${base[@]}" --belt-speed fast
expect 2 "--objects" --robot "$robot" --scene "$scene" --belt-speed 0.1 --objects 0 --seed 1
expect 2 "--objects" --robot "$robot" --scene "$scene" --belt-speed 0.1 --objects -2 --seed 1
expect 2 "--seed" --robot "$robot" --scene "$scene" --belt-speed 0.1 --objects 1 --seed 0
expect 2 "--spacing" "${base[@]}" --belt-speed 0.1 --spacing 0.5
expect 2 "--planner: unknown planner 'Nope'" "${base[@]}" --belt-speed 0.1 --planner Nope
expect 2 "--carry-scale" "${base[@]}" --belt-speed 0.1 --carry-scale 0
expect 2 "--carry-scale" "${base[@]}" --belt-speed 0.1 --carry-scale 1.5
expect 2 "--carry-scale" "${base[@]}" --belt-speed 0.1 --carry-scale 0.5,nan
expect 2 "--carry-scale" "${base[@]}" --belt-speed 0.1 --carry-scale slow
expect 2 "--max-carry-speed" "${base[@]}" --belt-speed 0.1 --max-carry-speed -1
expect 2 "--max-carry-speed" "${base[@]}" --belt-speed 0.1 --max-carry-speed inf
expect 2 "nonexistent_dir" --robot "$robot" --scene "$scene" --belt-speed 0.1 --objects 1 --seed 2 \
  --modelled-attempt-time 0.25 --html "$work/nonexistent_dir/run.html"
# a scene without bins: the belt scene minus its bin_* objects
"$py" - "$scene" "$work/no_bins.yaml" <<'PY'
import sys, re
text = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r"\bid: bin_", "id: box_", text))
PY
expect 2 "no_bins.yaml.*no bins" --robot "$robot" --scene "$work/no_bins.yaml" --belt-speed 0.1 --objects 1 --seed 1
# a scene without a belt (no ompl_grasp.conveyor)
expect 2 "conveyor_moving.yaml.*no belt" --robot "$robot" --scene "$src/scenes/conveyor_moving.yaml" \
  --belt-speed 0.1 --objects 1 --seed 1
# a conveyor block naming an unknown belt object
sed 's/belt: belt /belt: nope /' "$scene" > "$work/bad_belt.yaml"
expect 2 "ompl_grasp.conveyor.belt: unknown object id 'nope'" --robot "$robot" --scene "$work/bad_belt.yaml" \
  --belt-speed 0.1 --objects 1 --seed 1
sed 's/direction: \[0, -1, 0\]/direction: [0, 0, 0]/' "$scene" > "$work/bad_dir.yaml"
expect 2 "ompl_grasp.conveyor.direction: must not be zero" --robot "$robot" --scene "$work/bad_dir.yaml" \
  --belt-speed 0.1 --objects 1 --seed 1

# a 6-joint arm (the UR5e, placed by the scene's robots.ur5e entry): the direct cycle starts the next pick from the
# last release (6 values, not the 7 of the arm state). Which objects are picked may differ between builds (the
# interceptions stop at the 5 s wall-time cap, and -O1 and -O3 round differently), so the check is that a pick was
# attempted after the first release and that no pick failed to start from it.
expect 0 "attempted 3" --robot "$src/robots/ur5e_2f85.urdf" --scene "$scene" --belt-speed 0.1 --objects 3 --seed 1 \
  --modelled-attempt-time 0.25 --json "$work/ur5e.json"
"$py" - "$work/ur5e.json" <<'PY' || fail "UR5e direct cycle"
import json, sys
objs = json.load(open(sys.argv[1]))["objects"]
reasons = [o.get("reason", "") for o in objs]
assert not any("cannot start from where" in r for r in reasons), reasons
picked = [i for i, o in enumerate(objs) if o["picked"]]
assert picked, reasons
assert any(o["interception_attempts"] > 0 for o in objs[picked[0] + 1:]), reasons
PY

if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "all conveyor checks passed"
