# Helpers for the cluster tests (sourced; run under with_slurm.sh).
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }

# wait_job JOBID SECONDS: until no task of JOBID is pending, running or completing.
wait_job() {
  local id="$1" limit="$2" start=$SECONDS
  while [ -n "$(squeue -h -r -j "$id" -o %i 2>/dev/null)" ]; do
    [ $((SECONDS - start)) -lt "$limit" ] || fail "job $id still in the queue after $limit s"
    sleep 0.2
  done
}

# job_state JOBID: "STATE EXITCODE" of a finished (non-array) job, e.g. "COMPLETED 0:0".
job_state() {
  scontrol show job "$1" -o | tr ' ' '\n' | awk -F= '/^JobState=/ {s=$2} /^ExitCode=/ {e=$2} END {print s, e}'
}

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
