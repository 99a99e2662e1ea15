#!/usr/bin/env bash
# The example batch on a real Slurm (run under with_slurm.sh), submitted exactly as
# the README tells a user: scripts/slurm-batch.sh's job array of shards plus the
# dependent aggregation job.
#   1. batch.csv is identical, row for row, to `hrcscan batch -j 2` of the same batch.
#   2. One array task cancelled mid-run (scancel): the aggregation names the missing
#      runs and exits 1; that shard resubmitted, the runs it had finished are skipped
#      and batch.csv is complete, again identical, no row duplicated or torn.
#   3. The old way, `sbatch --array=1-2 scripts/slurm-batch.sh BATCH OUT` from the
#      checkout (a spooled copy: the checkout from $SLURM_SUBMIT_DIR), works.
#   4. Bad input: a shard out of range, a missing shared folder, an unreachable
#      controller: one line naming it, exit 2 or 1, nothing created.
#   tests/cluster/test_slurm_batch.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
SRC="$(realpath "$1")" BUILD="$(realpath "$2")"
. "$SRC/tests/cluster/lib.sh"
[ -n "${SLURM_CONF:-}" ] || fail "run me under tests/cluster/with_slurm.sh"
export HRCSCAN="$BUILD/bin/hrcscan"
SCRIPT="$SRC/scripts/slurm-batch.sh"
BATCH="$SRC/data/batches/example.yaml"
W="$HRCSCAN_TEST_SLURM_DIR/work"
mkdir -p "$W"
P="$HRCSCAN_TEST_SLURM_PARTITION"
RES=(--partition "$P" --time 00:10:00 --mem 1G --cpus 1)

# The reference: one machine, -j 2.
t0=$(date +%s.%N)
"$HRCSCAN" batch "$BATCH" -j 2 --no-plot --out "$W/ref" > "$W/ref.log" 2>&1
t_ref=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')

# 1. As the README says: shards 4, the aggregation after them.
t0=$(date +%s.%N)
line="$("$SCRIPT" "${RES[@]}" --shards 4 "$BATCH" "$W/out")"
echo "$line"
array=$(echo "$line" | sed -n 's/^array job \([0-9]*\):.*/\1/p')
agg=$(echo "$line" | sed -n 's/.*aggregation job \([0-9]*\) after.*/\1/p')
[ -n "$array" ] && [ -n "$agg" ] || fail "no job ids in '$line'"
wait_job "$agg" 120
t_slurm=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')
[ "$(job_state "$agg")" = "COMPLETED 0:0" ] || { cat "$W/out/slurm/"*; fail "aggregation job: $(job_state "$agg")"; }
python3 "$SRC/tests/cluster/compare_batch_csv.py" "$W/ref/batch.csv" "$W/out/batch.csv"
[ -f "$W/out/batch.png" ] || echo "note: no batch.png (matplotlib missing?)"
pass "slurm batch identical to -j 2"
echo "figure: example batch (16 runs): local 1-node Slurm, 4 shards x 1 CPU, submit to aggregated: ${t_slurm} s; hrcscan batch -j 2: ${t_ref} s"
for f in "$W/out/slurm/"batch-*.out; do echo "figure:   $(basename "$f"): $(grep -h '^throughput' "$f")"; done
echo "figure:   aggregation job (batch.csv + plot) ran $(scontrol show job "$agg" -o | tr ' ' '\n' | sed -n 's/^RunTime=//p')"

# 2. Cancel shard 1 of 2 mid-run, then resubmit it.
line="$("$SCRIPT" "${RES[@]}" --shards 2 --no-plot "$BATCH" "$W/kill")"
array=$(echo "$line" | sed -n 's/^array job \([0-9]*\):.*/\1/p')
agg=$(echo "$line" | sed -n 's/.*aggregation job \([0-9]*\) after.*/\1/p')
# Shard 1 of 2 holds the batch's runs 1, 3, 5, ... (batch.csv is in batch order).
mapfile -t shard1 < <(tail -n +2 "$W/ref/batch.csv" | cut -d, -f1 | awk 'NR % 2 == 1')
start=$SECONDS
while :; do
  n=0
  for id in "${shard1[@]}"; do [ -f "$W/kill/runs/$id/summary.json" ] && n=$((n + 1)); done
  [ "$n" -ge 1 ] && break
  [ $((SECONDS - start)) -lt 60 ] || fail "shard 1 finished no run in 60 s"
  sleep 0.05
done
scancel "${array}_1"
wait_job "$array" 60
done_before=0
for id in "${shard1[@]}"; do [ -f "$W/kill/runs/$id/summary.json" ] && done_before=$((done_before + 1)); done
[ "$done_before" -lt "${#shard1[@]}" ] || fail "shard 1 ended before scancel reached it (all ${#shard1[@]} runs done)"
echo "cancelled shard 1 with $done_before of ${#shard1[@]} runs finished"
wait_job "$agg" 60
[ "$(job_state "$agg" | cut -d' ' -f2)" = "1:0" ] || fail "aggregation of an incomplete batch: $(job_state "$agg"), expected exit 1"
grep -q "incomplete: $((16 - ${#shard1[@]} + done_before)) of 16 runs" "$W/kill/slurm/aggregate-$agg.out" \
  || { cat "$W/kill/slurm/aggregate-$agg.out"; fail "the aggregation does not name the missing runs"; }
pass "aggregation of the incomplete batch: exit 1, names the missing runs"
line="$("$SCRIPT" "${RES[@]}" --shards 2 --tasks 1 --no-plot "$BATCH" "$W/kill")"
echo "$line"
array2=$(echo "$line" | sed -n 's/^array job \([0-9]*\):.*/\1/p')
agg=$(echo "$line" | sed -n 's/.*aggregation job \([0-9]*\) after.*/\1/p')
wait_job "$agg" 120
[ "$(job_state "$agg")" = "COMPLETED 0:0" ] || fail "aggregation after the resubmission: $(job_state "$agg")"
grep -q "$done_before already done" "$W/kill/slurm/batch-${array2}_1.out" \
  || { cat "$W/kill/slurm/batch-${array2}_1.out"; fail "the resubmitted shard did not skip its $done_before finished runs"; }
python3 "$SRC/tests/cluster/compare_batch_csv.py" "$W/ref/batch.csv" "$W/kill/batch.csv"
leftover="$(find "$W/kill" -name '*.tmp.*')"
[ -z "$leftover" ] || fail "temporary files left: $leftover"
pass "cancelled shard resubmitted: complete, identical, no duplicated or torn row"

# 3. By hand from the checkout: the spooled copy finds it through $SLURM_SUBMIT_DIR
#    (a 2-run batch: what is tried is the script's path, not the batch again).
if [ "$BUILD" = "$SRC/build" ]; then
  cat > "$W/small.yaml" <<YAML
name: small
template: $SRC/data/scenarios/tune_belly.yaml
duration_s: 30
phantoms: [belly]
operators: [volunteer_a]
modes: [hybrid]
gains:
  paper: $SRC/data/params/paper.yaml
seeds: [11, 12]
YAML
  "$HRCSCAN" batch "$W/small.yaml" -j 2 --no-plot --out "$W/small-ref" > /dev/null 2>&1
  (cd "$SRC" && env -u HRCSCAN -u HRCSCAN_ROOT sbatch --parsable --partition "$P" --array=1-2 \
     --output="$W/raw-%A_%a.out" scripts/slurm-batch.sh "$W/small.yaml" "$W/raw") > "$W/raw.id"
  wait_job "$(cut -d';' -f1 "$W/raw.id")" 120
  grep -q "shard 2/2" "$W"/raw-*_2.out || { cat "$W"/raw-*.out; fail "sbatch --array of the script by hand"; }
  (cd "$SRC" && env -u HRCSCAN -u HRCSCAN_ROOT scripts/slurm-batch.sh --aggregate --no-plot "$W/small.yaml" "$W/raw") \
    > /dev/null || fail "the raw batch is incomplete"
  python3 "$SRC/tests/cluster/compare_batch_csv.py" "$W/small-ref/batch.csv" "$W/raw/batch.csv"
  pass "sbatch --array=1-2 scripts/slurm-batch.sh from the checkout"
else
  echo "note: build folder is not $SRC/build: the by-hand sbatch from the checkout is not tried"
fi

# 4. Bad input: one line, the right exit code, nothing created.
expect_one_line_error 2 "shard 3 is out of range 1..2" "$SCRIPT" --shards 2 --tasks 3 "$BATCH" "$W/bad1"
[ ! -e "$W/bad1" ] || fail "bad --tasks created $W/bad1"
expect_one_line_error 2 "expected K/M with 1 <= K <= M, got '3/2'" "$HRCSCAN" batch "$BATCH" --shard 3/2 --out "$W/bad2"
[ ! -e "$W/bad2" ] || fail "bad --shard created $W/bad2"
expect_one_line_error 2 "shared folder '$W/missing' (OUT_DIR's parent) does not exist" "$SCRIPT" "$BATCH" "$W/missing/out"
[ ! -e "$W/missing" ] || fail "a missing shared folder was created"
sed "s/^SlurmctldPort=.*/SlurmctldPort=1/" "$SLURM_CONF" > "$W/dead.conf"
expect_one_line_error 1 "Slurm controller unreachable" env SLURM_CONF="$W/dead.conf" "$SCRIPT" "$BATCH" "$W/bad3"
[ ! -e "$W/bad3" ] || fail "an unreachable controller created $W/bad3"
expect_one_line_error 2 "sbatch refuses the job" "$SCRIPT" --partition nosuch "$BATCH" "$W/bad4"
[ ! -e "$W/bad4" ] || fail "a refused partition created $W/bad4"
# The scheduler's own cost: an array of empty jobs, submit to the last one gone.
t0=$(date +%s.%N)
id="$(sbatch --parsable --partition "$P" --array=1-8 --output=/dev/null --wrap true)"
wait_job "${id%%;*}" 60
t_empty=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN {printf "%.1f", a - b}')
echo "figure: 8 empty array tasks on $(nproc) CPUs: ${t_empty} s, i.e. $(awk -v t="$t_empty" -v c="$(nproc)" 'BEGIN {printf "%.2f", t * c / 8}') s of scheduling per job"
echo "all slurm batch checks passed"
