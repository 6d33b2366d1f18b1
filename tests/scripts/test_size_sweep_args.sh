#!/usr/bin/env bash
# bench/size_sweep: bad options are refused with exit 2 and a message naming the option; one size runs with the
# planned post-grasp motion replayed and with --vertical-lift.
set -u
exe="$1"
source "$(dirname "$0")/expect_refusal.sh"
expect_refusal "--opening-margin: expected a finite margin >= 0 (m), got '-1'" --opening-margin -1
expect_refusal "--opening-margin: expected a finite number, got 'nan'" --opening-margin nan
expect_refusal "--circle-fallback: expected an attempt count in [0, 1000000], got '-3'" --circle-fallback -3
expect_refusal "--circle-fallback: expected an integer, got '2.5'" --circle-fallback 2.5
expect_refusal "--lift-check needs a value" --lift-check
expect_refusal "usage: size_sweep" --bogus
for extra in "" "--vertical-lift"; do
  out="$("$exe" --categories sphere --steps 1 --runs 1 $extra 2>&1)"
  rc=$?
  if [ "$rc" -ne 0 ] || ! grep -q "^total: planned 1/1, held [01]/1" <<<"$out"; then
    echo "FAIL: size_sweep --categories sphere --steps 1 --runs 1 $extra -> exit $rc: $out" >&2
    exit 1
  fi
done
echo "all size_sweep argument checks passed"
