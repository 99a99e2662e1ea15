# Shell helpers of the CLI tests (sourced): a failure, a pass, and the one-line error rule.
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }

# expect_one_line_error EXPECTED_RC PATTERN COMMAND...: exit code and one stderr line matching PATTERN.
expect_one_line_error() {
  local want="$1" pattern="$2"; shift 2
  local err rc=0
  err="$("$@" 2>&1 >/dev/null)" || rc=$?
  [ "$rc" -eq "$want" ] || fail "$* exited $rc (expected $want): $err"
  [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] || fail "$* printed more than one line: $err"
  printf '%s\n' "$err" | grep -q -- "$pattern" || fail "$*: '$err' does not name '$pattern'"
  pass "exit $want, one line: $err"
}
