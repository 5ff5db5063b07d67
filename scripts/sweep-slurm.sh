#!/usr/bin/env bash
# A Slurm job array for a hexmpc sweep: task i runs shard i+1 of N into OUT/shard-<i>, each on
# one node's cores; merge afterwards. Usage:
#
#   sbatch --array=0-7 scripts/sweep-slurm.sh configs/sweeps/envelope.json out/envelope
#   # when the array has finished:
#   hexmpc merge out/envelope/shard-* --spec configs/sweeps/envelope.json --out out/envelope/results.csv
#
# hexmpc sweep reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself
# (shard = ID - MIN + 1 of COUNT), so the array range alone chooses the sharding. Resubmitting
# the same array resumes: every shard skips the runs already in its results.csv.
# HEXMPC (default: hexmpc on PATH) names the binary; extra arguments go to hexmpc sweep
# (e.g. --traces failed).
#SBATCH --job-name=hexmpc-sweep
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

spec=${1:?usage: sbatch --array=0-N scripts/sweep-slurm.sh SPEC.json OUT_DIR [hexmpc sweep options]}
out=${2:?usage: sbatch --array=0-N scripts/sweep-slurm.sh SPEC.json OUT_DIR [hexmpc sweep options]}
shift 2
: "${SLURM_ARRAY_TASK_ID:?run this script as a job array: sbatch --array=0-N ...}"
hexmpc=${HEXMPC:-hexmpc}
jobs=${SLURM_CPUS_PER_TASK:-$(nproc)}

exec "$hexmpc" sweep "$spec" --out "$out/shard-$SLURM_ARRAY_TASK_ID" --jobs "$jobs" "$@"
