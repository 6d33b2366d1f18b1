#!/usr/bin/env bash
# ompl_grasp_abstract end to end: a generated cylinder mesh (OBJ) and a box point cloud (XYZ) are recognised, the
# JSON has the documented keys, the scene snippet loads as YAML, and bad input exits 2 naming the file.
# Usage: test_abstract_cli.sh TOOL OUTPUT_DIR
set -euo pipefail
tool="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out"

# a closed cylinder, r 0.04, h 0.12, 48 segments
python3 - "$out" <<'PY'
import math, random, sys
out = sys.argv[1]
n, r, h = 48, 0.04, 0.12
with open(out + "/can.obj", "w") as f:
    for z in (-h / 2, h / 2):
        for i in range(n):
            a = 2 * math.pi * i / n
            f.write("v %.6f %.6f %.6f\n" % (r * math.cos(a), r * math.sin(a), z))
    f.write("v 0 0 %.6f\nv 0 0 %.6f\n" % (-h / 2, h / 2))
    for i in range(n):
        j = (i + 1) % n
        f.write("f %d %d %d\n" % (i + 1, j + 1, n + j + 1))
        f.write("f %d %d %d\n" % (i + 1, n + j + 1, n + i + 1))
        f.write("f %d %d %d\n" % (2 * n + 1, j + 1, i + 1))
        f.write("f %d %d %d\n" % (2 * n + 2, n + i + 1, n + j + 1))
# points on a 0.06 x 0.08 x 0.10 box surface, 0.5 mm noise
random.seed(3)
d = (0.06, 0.08, 0.10)
with open(out + "/box.xyz", "w") as f:
    for k in range(3000):
        ax = k % 3
        p = [random.uniform(-s / 2, s / 2) for s in d]
        p[ax] = d[ax] / 2 * random.choice((-1, 1))
        f.write("%.6f %.6f %.6f\n" % tuple(c + random.gauss(0, 0.0005) for c in p))
with open(out + "/bad.obj", "w") as f:
    f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
PY

"$tool" --mesh "$out/can.obj" --json "$out/can.json" --scene-snippet "$out/can.yaml" > "$out/can.txt"
cat "$out/can.txt"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
j = json.load(open(out + "/can.json"))
for key in ("schema", "parts", "candidates", "time", "hull_vertices", "size"):
    assert key in j, key
assert j["schema"] == "ompl_grasp_abstract/1"
assert len(j["candidates"]) == 7, j["candidates"]
p = j["parts"][0]
for key in ("type", "dimensions", "position", "quaternion_xyzw", "fit_rms", "fit_p95"):
    assert key in p, key
assert p["type"] == "cylinder", p["type"]
h, r = p["dimensions"]
assert abs(h - 0.12) < 0.006 and abs(r - 0.04) < 0.002, p["dimensions"]
assert j["time"] > 0
text = open(out + "/can.yaml").read()
assert "type: cylinder" in text and "primitive_poses" in text, text
PY

"$tool" --points "$out/box.xyz" --json "$out/box.json" > "$out/box.txt"
python3 -c "
import json, sys
j = json.load(open('$out/box.json'))
p = j['parts'][0]
assert p['type'] == 'box', p['type']
assert sorted(round(x, 2) for x in p['dimensions']) == [0.06, 0.08, 0.1], p['dimensions']
"

expect_error() {  # expect_error PATTERN ARGS...: exit code 2 and PATTERN in stderr
  local pattern="$1" rc=0
  shift
  "$tool" "$@" > "$out/err.txt" 2>&1 || rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q -- "$pattern" "$out/err.txt"; then
    echo "expected exit 2 and '$pattern' for: $*; got $rc:"; cat "$out/err.txt"; exit 1
  fi
}
expect_error "bad.obj" --mesh "$out/bad.obj"
expect_error "missing.stl" --mesh "$out/missing.stl"
expect_error "scale" --mesh "$out/can.obj" --scale 1 0 1
expect_error "mesh" --mesh "$out/can.obj" --points "$out/box.xyz"
expect_error "required" --json "$out/x.json"
echo "ompl_grasp_abstract: all checks passed"
