#!/usr/bin/env bash
# scripts/run-benchmarks.sh: bad RUNS / SHAPE_RUNS are refused with exit 2 and a message naming the argument.
set -u
root="$1"
expect_refusal() {
  local pattern="$1"
  shift
  local out rc
  out="$(bash "$root/scripts/run-benchmarks.sh" "$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -qF "$pattern" <<<"$out"; then
    echo "FAIL: run-benchmarks.sh $* -> exit $rc: $out" >&2
    exit 1
  fi
}
out_dir="$(mktemp -d)"
expect_refusal "RUNS must be a positive integer, got 'x5'" "$out_dir" x5
expect_refusal "RUNS must be a positive integer, got '-3'" "$out_dir" -3
expect_refusal "SHAPE_RUNS must be a positive integer, got '0'" "$out_dir" 3 0
rm -rf "$out_dir"
echo "run-benchmarks.sh argument checks: ok"
