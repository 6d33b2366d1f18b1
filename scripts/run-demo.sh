#!/usr/bin/env bash
# README command 1: install what is missing, build, run the main job on a bundled scene.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/examples/ompl_grasp_demo" --robot "$root/robots/wam7_bh280.urdf" \
  --scene "$root/scenes/motion_bench_maker/table.yaml" "$@"
