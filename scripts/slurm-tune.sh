#!/usr/bin/env bash
# Tunes the force gains with every optimiser step's runs as a Slurm job array
# (`hrcscan tune --executor slurm`, experiments/exec/slurm_executor.hpp). This script is the
# optimiser (it only waits while the arrays run): start it on a login node, or submit it.
#
#   scripts/slurm-tune.sh [--partition P] [--time HH:MM:SS] [--mem 1G] [--runs-per-task N]
#                         SHARED_DIR -- TUNE_ARGS...
#   sbatch [--partition P] scripts/slurm-tune.sh [same arguments]      (from the checkout)
# Relative paths are the current folder's (a job's: where sbatch was run).
#
#   SHARED_DIR    an existing folder every node sees: the tasks' files go only below it
#   --partition, --time, --mem   sbatch options of each array task (one run per task;
#                 --runs-per-task N for short runs); unset: the cluster's defaults
#   TUNE_ARGS     hrcscan tune's own (--scenarios, --budget, --seed, --out, ...); give --out
#                 a path on the shared folder when this runs as a job
# e.g.
#   scripts/slurm-tune.sh --partition short --time 00:20:00 --mem 1G /scratch/$USER/tune -- \
#     --scenarios data/scenarios/tune_belly.yaml,data/scenarios/tune_chest.yaml --budget 100 \
#     --seed 1 --out /scratch/$USER/tune/gains.yaml
#
# Inside a job sbatch runs a spooled copy of this file: the checkout is $HRCSCAN_ROOT if
# set, else $SLURM_SUBMIT_DIR. $HRCSCAN overrides the binary. Exit codes: hrcscan tune's
# (2 bad usage — a missing shared folder, a partition sbatch refuses; 1 a cluster error —
# an unreachable controller, a task lost --slurm-attempts times); nothing is written first.
#
#SBATCH --job-name=hrcscan-tune-master
#SBATCH --cpus-per-task=1
#SBATCH --output=hrcscan-tune-%j.out
set -euo pipefail

usage() { echo "slurm-tune.sh: $*" >&2; exit 2; }

SLURM_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --partition|--time|--mem|--runs-per-task)
      [ $# -ge 2 ] || usage "$1 needs a value"
      case "$1" in
        --partition) SLURM_ARGS+=(--slurm-partition "$2") ;;
        --time) SLURM_ARGS+=(--slurm-time "$2") ;;
        --mem) SLURM_ARGS+=(--slurm-mem "$2") ;;
        --runs-per-task) SLURM_ARGS+=(--slurm-runs-per-task "$2") ;;
      esac
      shift 2 ;;
    -h|--help) sed -n '2,26p' "${BASH_SOURCE[0]}"; exit 0 ;;
    --) usage "expected SHARED_DIR before --" ;;
    -*) usage "unknown option $1 (hrcscan tune's options go after SHARED_DIR --)" ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] && [ "$2" = "--" ] || usage "expected SHARED_DIR -- TUNE_ARGS... (see --help)"
SHARED="$1"
shift 2

if [ -n "${HRCSCAN_ROOT:-}" ]; then
  ROOT="$HRCSCAN_ROOT"
elif [ -n "${SLURM_JOB_ID:-}" ]; then
  ROOT="${SLURM_SUBMIT_DIR:-}"
else
  ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fi
HRCSCAN="${HRCSCAN:-$ROOT/build/bin/hrcscan}"
[ -x "$HRCSCAN" ] || usage "no hrcscan at '$HRCSCAN': set HRCSCAN_ROOT to the checkout (or submit from it)"
# In a job, say where it runs (its log); elsewhere an error stays hrcscan's one line.
if [ -n "${SLURM_JOB_ID:-}" ]; then echo "hrcscan tune on Slurm: job $SLURM_JOB_ID on $(hostname), tasks' files below $SHARED" >&2; fi
exec "$HRCSCAN" tune --executor slurm --shared "$SHARED" "${SLURM_ARGS[@]}" "$@"
