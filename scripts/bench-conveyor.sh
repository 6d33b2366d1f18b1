#!/usr/bin/env bash
# Conveyor sorting benchmark of docs/BENCHMARKS.md ("Conveyor sorting"): ompl_grasp_conveyor on scenes/conveyor.yaml
# at each belt speed, one run of OBJECTS objects per seed.
#
#   scripts/bench-conveyor.sh [OBJECTS] [SPEEDS] [SEEDS] [MODELLED] [OUT_DIR]
#
# Defaults: 20 objects, speeds 0.05,0.1,0.2 (m/s), seeds 1 (a comma list, e.g. 1,2,3), modelled attempt time 0.25 s
# (0: measured wall time), JSON per run in build/benchmarks/conveyor/. Prints per speed: objects attempted, picked,
# sorted (and %), identification mismatches, mean cycle time, picks per minute, mean interception plan time (wall)
# and the most frequent miss reasons, those of objects the arm was busy for apart. Extra options for the tool:
# CONVEYOR_ARGS (e.g. "--meshes" or "--spacing 0.3,0.6"); SPACING_TIME=MIN,MAX (s) spaces the objects by
# V*MIN..V*MAX m at each speed V (the same arrival rate at every speed).
# Needs build/examples/ompl_grasp_conveyor (BUILD_DIR to change).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
objects="${1:-20}"
speeds="${2:-0.05,0.1,0.2}"
seeds="${3:-1}"
modelled="${4:-0.25}"
out="${5:-$root/build/benchmarks/conveyor}"
build="${BUILD_DIR:-$root/build}"
tool="$build/examples/ompl_grasp_conveyor"
[ -x "$tool" ] || { echo "bench-conveyor: $tool not built" >&2; exit 2; }
if ! [[ "$objects" =~ ^[1-9][0-9]*$ ]]; then
  echo "bench-conveyor: OBJECTS must be a positive integer, got '$objects'" >&2
  exit 2
fi
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); load: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%F %H:%M UTC')"
extra=()
[ "$modelled" != "0" ] && extra+=(--modelled-attempt-time "$modelled")
# shellcheck disable=SC2206
extra+=(${CONVEYOR_ARGS:-})
IFS=',' read -ra vlist <<< "$speeds"
IFS=',' read -ra slist <<< "$seeds"
files=()
for v in "${vlist[@]}"; do
  for seed in "${slist[@]}"; do
    f="$out/conveyor_v${v}_s${seed}.json"
    spacing=()
    if [ -n "${SPACING_TIME:-}" ]; then
      # arrivals every MIN..MAX s whatever the speed: --spacing V*MIN,V*MAX
      spacing=(--spacing "$(/usr/bin/python3 -c "import sys; a, b = map(float, sys.argv[2].split(',')); v = float(sys.argv[1]); print('%g,%g' % (v * a, v * b))" "$v" "$SPACING_TIME")")
    fi
    "$tool" --robot "$root/robots/wam7_bh280.urdf" --scene "$root/scenes/conveyor.yaml" --belt-speed "$v" \
      --objects "$objects" --seed "$seed" "${extra[@]}" "${spacing[@]}" --json "$f" > "$out/conveyor_v${v}_s${seed}.txt"
    files+=("$f")
  done
done
/usr/bin/python3 - "${files[@]}" <<'PY'
import collections, json, sys
runs = collections.defaultdict(list)
for p in sys.argv[1:]:
    j = json.load(open(p))
    runs[j["belt_speed"]].append(j)
print("| belt (m/s) | runs | objects | picked | sorted | sorted % | missed, arm busy | other misses | id. mismatches | cycle mean (s) | picks/min | plan mean (s, wall) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
reasons = {}
for v in sorted(runs):
    js = runs[v]
    att = sum(j["attempted"] for j in js); pk = sum(j["picked"] for j in js); so = sum(j["sorted"] for j in js)
    mm = sum(j["identification_mismatches"] for j in js)
    cyc = [o["cycle_time"] for j in js for o in j["objects"] if o["cycle_time"] is not None]
    dur = sum(j["duration"] for j in js)
    plan = [o["plan_time_wall"] for j in js for o in j["objects"] if o["outcome"] != "missed" or o["plan_time_wall"] > 0]
    busy = sum(1 for j in js for o in j["objects"] if o["outcome"] == "missed" and o["arm_delay"] > 0)
    other = sum(1 for j in js for o in j["objects"] if o["outcome"] != "sorted") - busy
    print("| %g | %d | %d | %d | %d | %.0f %% | %d | %d | %d | %.2f | %.2f | %.3f |" % (
        v, len(js), att, pk, so, 100.0 * so / att, busy, other, mm, sum(cyc) / max(1, len(cyc)),
        60.0 * pk / dur if dur else 0, sum(plan) / max(1, len(plan))))
    c = collections.Counter()
    for j in js:
        for o in j["objects"]:
            if o["outcome"] != "sorted" and not (o["outcome"] == "missed" and o["arm_delay"] > 0):
                c[o["outcome"] + " (" + o["category_true"] + "): " + o["reason"][:110]] += 1
    reasons[v] = c.most_common(4)
print()
print("| belt (m/s) | per true category (or mesh): sorted / objects | arm motion / velocity-limited bound |")
print("|---|---|---|")
for v in sorted(runs):
    c = collections.defaultdict(lambda: [0, 0])
    for j in runs[v]:
        for o in j["objects"]:
            if o["outcome"] == "missed" and o["arm_delay"] > 0:
                continue  # the arm was busy: says nothing about the object
            k = o["shape_true"].get("mesh") or o["category_true"]
            c[k][1] += 1
            c[k][0] += o["outcome"] == "sorted"
    arm = sum(j.get("arm_motion", 0) for j in runs[v]); lb = sum(j.get("arm_lower_bound", 0) for j in runs[v])
    print("| %g | %s | %s |" % (v, ", ".join("%s %d/%d" % (k, a, b) for k, (a, b) in sorted(c.items())),
                                "%.2f" % (arm / lb) if lb else "-"))
print("(objects the arm was busy for when they passed are left out of the per-category counts)")
if any(j.get("physics") for js in runs.values() for j in js):
    # --validate-physics (CONVEYOR_ARGS): every pick replayed in MuJoCo; "sorted" above is then the physics count
    print()
    print("| belt (m/s) | picked | physics: sorted | misplaced | dropped | not picked up | robot hit | unstable | per category sorted / picked | replay wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for v in sorted(runs):
        c = collections.Counter(); cat = collections.defaultdict(lambda: [0, 0]); why = collections.Counter()
        wall = sum(j.get("physics_wall_time") or 0 for j in runs[v])
        for j in runs[v]:
            for o in j["objects"]:
                p = o.get("physics")
                if not p:
                    continue
                c[p["outcome"]] += 1
                k = o["shape_true"].get("mesh") or o["category_true"]
                cat[k][1] += 1; cat[k][0] += p["outcome"] == "sorted"
                if p["outcome"] != "sorted":
                    why["%s (%s): %s" % (p["outcome"], k, p["reason"][:120])] += 1
        pk = sum(c.values())
        print("| %g | %d | %d (%.0f %%) | %d | %d | %d | %d | %d | %s | %.1f |" % (
            v, pk, c["sorted"], 100.0 * c["sorted"] / max(1, pk), c["misplaced"], c["dropped"], c["not picked up"],
            c["robot hit"], c["unstable"], ", ".join("%s %d/%d" % (k, a, b) for k, (a, b) in sorted(cat.items())), wall))
        for r, n in why.most_common(5):
            print("  %g m/s, %dx %s" % (v, n, r))
for v, rs in reasons.items():
    for r, n in rs:
        print("  %g m/s, %dx %s" % (v, n, r))
PY
