#!/usr/bin/env bash
# README command 2: install what is missing, build, run every test with ctest.
#   scripts/run-tests.sh              Release build in build/
#   scripts/run-tests.sh --sanitize   ASan+UBSan build in build-sanitize/
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"

build="$root/build"
args=()
if [ "${1:-}" = "--sanitize" ]; then
  build="$root/build-sanitize"
  args=(-DOMPL_GRASP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOMPL_GRASP_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export CMAKE_BUILD_TYPE=RelWithDebInfo
fi
"$root/scripts/build.sh" "$build" "${args[@]}"
cd "$build"
ctest --output-on-failure -j2
