#!/usr/bin/env bash
# hrcscan tune on a real Slurm (run under with_slurm.sh): a tiny tune (one variant x
# 2 seeds, budget 8) through scripts/slurm-tune.sh submitted with sbatch, as a user
# would, each optimiser step a job array of `hrcscan run-task`.
#   1. The same --seed gives the same gains file and the same validation table as
#      --executor local, although one step's array is cancelled (scancel) while
#      queued: the lost tasks are resubmitted, not waited for.
#   2. The tasks write only below the shared folder, and leave it empty.
#   3. Bad input: a missing shared folder (exit 2), an unreachable controller
#      (exit 1), --shared without the slurm executor (exit 2): one line, no gains file.
#   4. scancel of the master job cancels its arrays (SIGTERM), keeps its session folder.
#   tests/cluster/test_slurm_tune.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
SRC="$(realpath "$1")" BUILD="$(realpath "$2")"
. "$SRC/tests/cluster/lib.sh"
[ -n "${SLURM_CONF:-}" ] || fail "run me under tests/cluster/with_slurm.sh"
export HRCSCAN="$BUILD/bin/hrcscan"
W="$HRCSCAN_TEST_SLURM_DIR/work"
mkdir -p "$W/shared"
P="$HRCSCAN_TEST_SLURM_PARTITION"
TUNE=(--scenarios "$SRC/data/scenarios/tune_belly.yaml" --latency 0.02,0.02 --stiff 0 --heights 0.005 --seeds 2
      --duration 5 --budget 8 --no-boundary --seed 7 --validate-seeds 1001)

t0=$(date +%s.%N)
"$HRCSCAN" tune "${TUNE[@]}" -j 2 --out "$W/local.yaml" > "$W/local.out" 2> "$W/local.err"
t_local=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')

# The optimiser as a job; from the checkout, so the spooled script finds it by $SLURM_SUBMIT_DIR.
t0=$(date +%s.%N)
master="$(cd "$SRC" && sbatch --parsable --partition "$P" --output="$W/master.out" --error="$W/master.err" \
   scripts/slurm-tune.sh --partition "$P" --time 00:05:00 --mem 1G "$W/shared" -- "${TUNE[@]}" \
   --slurm-lost-grace 1 --slurm-queue-poll 1 --out "$W/slurm.yaml")"
master="${master%%;*}"
# Cancel one step's array while it is queued; if it had already finished, the next one.
(
  seen=" "
  while [ -n "$(squeue -h -j "$master" -o %i 2>/dev/null)" ]; do
    id="$(squeue -h --name=hrcscan-tune -o %F 2>/dev/null | head -1)"
    if [ -n "$id" ] && [[ "$seen" != *" $id "* ]]; then
      seen="$seen$id "
      scancel "$id"
      echo "cancelled array job $id" >> "$W/killer.log"
      sleep 3
      grep -q "resubmitting" "$W/master.err" 2>/dev/null && break
    fi
    sleep 0.05
  done
) &
killer=$!
wait_job "$master" 150
t_slurm=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')
kill "$killer" 2>/dev/null || true
state="$(job_state "$master")"
[ "$state" = "COMPLETED 0:0" ] && rc=0 || rc=1
[ "$rc" -eq 0 ] || { tail -5 "$W/master.err"; fail "the slurm tune job ended $state"; }
grep "resubmitting" "$W/master.err" || { cat "$W/killer.log"; fail "no lost task was resubmitted"; }
pass "a cancelled step was resubmitted"
diff "$W/local.yaml" "$W/slurm.yaml" || fail "the slurm executor tuned other gains than the local one"
diff "$W/local.out" "$W/master.out" || fail "the validation tables differ"
pass "same --seed, same gains file and table as --executor local"
grep "^slurm:" "$W/master.err" | tail -1
[ -z "$(ls -A "$W/shared")" ] || fail "the shared folder is not empty: $(ls -A "$W/shared")"
pass "the shared folder is left empty"
run_time="$(scontrol show job "$master" -o | tr ' ' '\n' | sed -n 's/^RunTime=//p')"
echo "figure: tiny tune (8 evaluations + the table, 2 runs each; the optimiser itself a job, its tasks on the other CPU): --executor slurm as a job: ran $run_time" \
  "(submit to end: ${t_slurm} s); --executor local -j 2: ${t_local} s"

expect_one_line_error 2 "shared folder '$W/nope' does not exist" \
  "$HRCSCAN" tune "${TUNE[@]}" --executor slurm --shared "$W/nope" --out "$W/bad1.yaml"
sed "s/^SlurmctldPort=.*/SlurmctldPort=1/" "$SLURM_CONF" > "$W/dead.conf"
expect_one_line_error 1 "Slurm controller unreachable" env SLURM_CONF="$W/dead.conf" \
  "$SRC/scripts/slurm-tune.sh" "$W/shared" -- "${TUNE[@]}" --out "$W/bad2.yaml"
expect_one_line_error 2 "\-\-shared: is for --executor slurm" "$HRCSCAN" tune "${TUNE[@]}" --shared "$W/shared" --out "$W/bad3.yaml"
expect_one_line_error 2 "sbatch refuses them" \
  "$HRCSCAN" tune "${TUNE[@]}" --executor slurm --shared "$W/shared" --slurm-partition nosuch --out "$W/bad4.yaml"
for f in bad1 bad2 bad3 bad4; do [ ! -e "$W/$f.yaml" ] || fail "$f.yaml was written"; done
[ -z "$(ls -A "$W/shared")" ] || fail "bad input wrote into the shared folder"
# 4. scancel of the master job (SIGTERM to hrcscan) cancels the master's arrays at once,
#    and leaves its session folder for a restart.
mkdir -p "$W/shared2"
master2="$(cd "$SRC" && sbatch --parsable --partition "$P" --output="$W/master2.out" --error="$W/master2.err" \
   scripts/slurm-tune.sh --partition "$P" --time 00:05:00 --mem 1G "$W/shared2" -- "${TUNE[@]}" \
   --slurm-queue-poll 1 --out "$W/slurm2.yaml")"
master2="${master2%%;*}"
start=$SECONDS
until [ -n "$(squeue -h --name=hrcscan-tune -o %F 2>/dev/null)" ]; do
  [ $((SECONDS - start)) -lt 60 ] || fail "no array of the second master after 60 s"
  sleep 0.05
done
scancel "$master2"
wait_job "$master2" 60
start=$SECONDS
while [ -n "$(squeue -h --name=hrcscan-tune -o %i 2>/dev/null)" ]; do
  [ $((SECONDS - start)) -lt 20 ] || fail "the arrays of a cancelled master are still queued"
  sleep 0.2
done
grep "slurm: SIGTERM" "$W/master2.err" || { tail -5 "$W/master2.err"; fail "the master did not report the SIGTERM"; }
[ -n "$(ls -A "$W/shared2")" ] || fail "the session folder of the cancelled master is gone"
[ ! -e "$W/slurm2.yaml" ] || fail "a cancelled master wrote its gains file"
pass "scancel of the master cancelled its arrays and kept its session"
echo "all slurm tune checks passed"
