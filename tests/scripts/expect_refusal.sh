# Sourced by the bench programs' argument tests: expect_refusal PATTERN ARGS... runs "$exe" ARGS and fails the test
# unless it exits 2 with PATTERN (fixed string) in its output. "$exe" is the program under test.
expect_refusal() {
  local pattern="$1"
  shift
  local out rc
  out="$("$exe" "$@" 2>&1)"
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -qF -- "$pattern" <<<"$out"; then
    echo "FAIL: $(basename "$exe") $* -> exit $rc: $out" >&2
    exit 1
  fi
}
