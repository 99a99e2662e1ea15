#!/usr/bin/env bash
# Runs one hrcscan batch as a Slurm job array: one array task per shard (--shard K/M)
# into one output folder on a file system every node sees, then a dependent job that
# rebuilds OUT/batch.csv and OUT/batch.png from all shards. Finished runs are skipped,
# so a shard that died (or was cancelled) is simply submitted again.
#
# Submit (from a login node; the script submits itself):
#   scripts/slurm-batch.sh [--partition P] [--time HH:MM:SS] [--mem 4G] [--cpus N]
#                          [--shards M] [--tasks LIST] [--no-plot] BATCH.yaml OUT_DIR
#     --shards M    slices of the batch (default 4); each array task runs one
#     --tasks LIST  which of them to submit (sbatch --array syntax, default 1-M):
#                   `--shards 4 --tasks 3` resubmits shard 3 of 4 (and a new aggregation)
#     --no-plot     the aggregation writes batch.csv only (no batch.png)
#     --partition, --time, --mem, --cpus   passed to sbatch for every task (--cpus: runs
#                   in parallel per task, default 1); unset: the cluster's defaults
#   It prints the two job ids; OUT_DIR/batch.csv is complete when the aggregation job
#   ends with exit 0 (it exits 1 naming the missing runs otherwise).
# Or by hand, from the checkout (the old way; M = the array's size):
#   sbatch --array=1-4 scripts/slurm-batch.sh BATCH.yaml OUT_DIR
#   sbatch --dependency=afterany:<array job id> scripts/slurm-batch.sh --aggregate BATCH.yaml OUT_DIR
#
# Inside a job, sbatch runs a spooled copy of this file, so its own path says nothing
# about the checkout: the checkout is $HRCSCAN_ROOT (set by the submit step), else
# $SLURM_SUBMIT_DIR (where sbatch was run). $HRCSCAN overrides the binary.
# Exit codes: 2 bad usage (one line naming it: a shard out of range, a missing shared
# folder, a partition/time/memory sbatch refuses), 1 a cluster error (controller
# unreachable, a submission failed) or a failed shard; nothing is created before the
# checks pass.
#
#SBATCH --job-name=hrcscan-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=hrcscan-batch-%A_%a.out
set -euo pipefail

usage() { echo "slurm-batch.sh: $*" >&2; exit 2; }
cluster_error() { echo "slurm-batch.sh: $*" >&2; exit 1; }

PARTITION="" TIME="" MEM="" CPUS=1 SHARDS="" TASKS="" MODE="" PLOT=()
ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --partition|--time|--mem|--cpus|--shards|--tasks)
      [ $# -ge 2 ] || usage "$1 needs a value"
      case "$1" in
        --partition) PARTITION="$2" ;; --time) TIME="$2" ;; --mem) MEM="$2" ;;
        --cpus) CPUS="$2" ;; --shards) SHARDS="$2" ;; --tasks) TASKS="$2" ;;
      esac
      shift 2 ;;
    --aggregate) MODE=aggregate; shift ;;
    --no-plot) PLOT=(--no-plot); shift ;;
    --shard-task) MODE=shard; shift ;;
    -h|--help) sed -n '2,28p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) usage "unknown option $1" ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
[ ${#ARGS[@]} -eq 2 ] || usage "expected BATCH.yaml OUT_DIR (see --help)"
BATCH="${ARGS[0]}" OUT="${ARGS[1]}"
[[ "$CPUS" =~ ^[1-9][0-9]*$ ]] || usage "--cpus: expected a positive integer, got '$CPUS'"
if [ -n "$SHARDS" ]; then [[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] || usage "--shards: expected a positive integer, got '$SHARDS'"; fi

# Where the checkout is. Outside a job this file is the checkout's own.
if [ -n "${HRCSCAN_ROOT:-}" ]; then
  ROOT="$HRCSCAN_ROOT"
elif [ -n "${SLURM_JOB_ID:-}" ]; then
  ROOT="${SLURM_SUBMIT_DIR:-}"
else
  ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fi
HRCSCAN="${HRCSCAN:-$ROOT/build/bin/hrcscan}"
[ -x "$HRCSCAN" ] || usage "no hrcscan at '$HRCSCAN': set HRCSCAN_ROOT to the checkout (or submit from it)"

if [ -z "${SLURM_JOB_ID:-}" ] && [ -z "$MODE" ]; then
  # --- submit ---
  [ -f "$BATCH" ] || usage "batch file '$BATCH' not found"
  BATCH="$(realpath "$BATCH")"
  PARENT="$(dirname "$(realpath -m "$OUT")")"
  [ -d "$PARENT" ] || usage "shared folder '$PARENT' (OUT_DIR's parent) does not exist"
  OUT="$(realpath -m "$OUT")"
  SHARDS="${SHARDS:-4}"
  TASKS="${TASKS:-1-$SHARDS}"
  [[ "$TASKS" =~ ^[0-9,-]+$ ]] || usage "--tasks: expected sbatch --array indices like 1-4 or 2,3, got '$TASKS'"
  for t in $(echo "$TASKS" | tr ',-' '  '); do
    [ "$t" -ge 1 ] && [ "$t" -le "$SHARDS" ] || usage "--tasks: shard $t is out of range 1..$SHARDS"
  done
  command -v sbatch >/dev/null || cluster_error "sbatch not found: not a Slurm client"
  ping="$(scontrol ping 2>&1 || true)"
  echo "$ping" | grep -q "is UP" || cluster_error "Slurm controller unreachable: $(echo "$ping" | head -1)"
  OPTS=(--parsable --cpus-per-task="$CPUS" --export="ALL,HRCSCAN_ROOT=$ROOT,HRCSCAN=$HRCSCAN")
  [ -n "$PARTITION" ] && OPTS+=(--partition="$PARTITION")
  [ -n "$TIME" ] && OPTS+=(--time="$TIME")
  [ -n "$MEM" ] && OPTS+=(--mem="$MEM")
  # sbatch --test-only checks partition, time and memory before anything is written.
  err="$(sbatch "${OPTS[@]}" --test-only --array="$TASKS" --wrap true 2>&1)" || usage "sbatch refuses the job: $(echo "$err" | head -1)"
  mkdir -p "$OUT/slurm"
  SELF="$ROOT/scripts/slurm-batch.sh"
  ARRAY="$(sbatch "${OPTS[@]}" --job-name=hrcscan-batch --array="$TASKS" --output="$OUT/slurm/batch-%A_%a.out" \
    "$SELF" --shard-task --shards "$SHARDS" "$BATCH" "$OUT")" || cluster_error "sbatch of the shards failed"
  ARRAY="${ARRAY%%;*}"
  if ! AGG="$(sbatch "${OPTS[@]}" --job-name=hrcscan-aggregate --dependency=afterany:"$ARRAY" \
    --output="$OUT/slurm/aggregate-%j.out" "$SELF" --aggregate "${PLOT[@]}" "$BATCH" "$OUT")"; then
    scancel "$ARRAY" 2>/dev/null || true
    cluster_error "sbatch of the aggregation job failed (shards $ARRAY cancelled)"
  fi
  AGG="${AGG%%;*}"
  echo "array job $ARRAY: shards $TASKS of $SHARDS; aggregation job $AGG after it -> $OUT/batch.csv"
  exit 0
fi

if [ "$MODE" = aggregate ]; then
  # --- the dependent job: batch.csv (and the plot) from every shard; exit 1 if runs are missing ---
  echo "hrcscan batch $BATCH: aggregating $OUT (job ${SLURM_JOB_ID:-none})"
  exec "$HRCSCAN" batch "$BATCH" --aggregate-only --require-complete "${PLOT[@]}" --out "$OUT"
fi

# --- one array task: shard K of M ---
K="${SLURM_ARRAY_TASK_ID:-1}"
M="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:-1}}"
[ -d "$(dirname "$(realpath -m "$OUT")")" ] || usage "shared folder '$(dirname "$OUT")' does not exist on $(hostname)"
JOBS="${SLURM_CPUS_PER_TASK:-1}"
echo "hrcscan batch $BATCH: shard $K/$M with $JOBS parallel runs -> $OUT (job ${SLURM_JOB_ID:-none} on $(hostname))"
exec "$HRCSCAN" batch "$BATCH" --shard "$K/$M" -j "$JOBS" --out "$OUT" --no-plot
