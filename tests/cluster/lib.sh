# Helpers for the cluster tests (sourced; run under with_slurm.sh).
. "$(dirname "${BASH_SOURCE[0]}")/../lib/expect_cli.sh"  # fail, pass, expect_one_line_error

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

