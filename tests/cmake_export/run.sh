#!/usr/bin/env bash
# ctest case: install ompl_grasp into a temporary prefix, build the consumer against the install
# prefix and against the build tree, run both.
set -euo pipefail
build="$1"; src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/cmake_export" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/installed" -j2 >/dev/null
LD_LIBRARY_PATH="$work/prefix/lib:$work/prefix/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}" \
  "$work/installed/consumer" "$work/prefix/share/ompl_grasp/robots/wam7_bh280.urdf"
# the Python module (OMPL_GRASP_BUILD_PYTHON): importable from the install prefix, its RPATH finds the installed
# libraries
pyinit="$(find "$work/prefix" -path '*dist-packages/ompl_grasp/__init__.py' | head -n1)"
if [ -n "$pyinit" ]; then
  PYTHONPATH="$(dirname "$(dirname "$pyinit")")" /usr/bin/python3 - "$work/prefix" <<'PY'
import sys
import ompl_grasp
assert ompl_grasp.__file__.startswith(sys.argv[1]), ompl_grasp.__file__
share = sys.argv[1] + "/share/ompl_grasp/"
p = ompl_grasp.Problem(robot=share + "robots/wam7_bh280.urdf", scene=share + "scenes/shape_sphere.yaml")
print("installed python module:", ompl_grasp.__file__, p.target)
PY
fi
cmake -S "$src/tests/cmake_export" -B "$work/buildtree" -Dompl_grasp_DIR="$build" >/dev/null
cmake --build "$work/buildtree" -j2 >/dev/null
"$work/buildtree/consumer" "$src/robots/wam7_bh280.urdf"
echo "cmake_export: install tree and build tree consumers OK"
