#!/bin/bash
# Runs one riembez sweep as a Slurm job array: task K of M runs shard K/M
# into its own folder; a dependent job merges the shards.
#
#   sbatch --array=1-8 scripts/slurm-array.sh configs/sweep-N.yaml
#   # when all tasks are done (or: sbatch --dependency=afterok:<jobid> ...):
#   build/bin/riembez merge results/sweep-N results/sweep-N.shards/*
#
# Each task passes --resume, so a task that was preempted or requeued
# (sbatch --requeue) finishes its shard without redoing the cells it had
# finished: cell files are written atomically, so a killed task never leaves
# a torn row. `riembez merge` checks that the shards come from the same
# config (hash) and together cover every cell exactly once.
#
# The shards go to $RIEMBEZ_SHARD_ROOT/NAME.shards/K-of-M (default root:
# results, relative to the job's working directory); RIEMBEZ names the
# binary (default build/bin/riembez). sbatch passes both through, as it
# passes the whole environment by default.
#SBATCH --job-name=riembez-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

usage() {
  echo "slurm-array.sh: $1" >&2
  echo "usage: sbatch --array=1-M scripts/slurm-array.sh CONFIG.yaml" >&2
  exit 2
}
[ $# -eq 1 ] || usage "expected one argument, the config (got $#)"
CONFIG=$1
[ -f "$CONFIG" ] || usage "$CONFIG: no such config file"
NAME=$(basename "$CONFIG" .yaml)
RIEMBEZ=${RIEMBEZ:-build/bin/riembez}
command -v "$RIEMBEZ" >/dev/null || usage "$RIEMBEZ: no riembez binary there (build it, or set RIEMBEZ)"
K=${SLURM_ARRAY_TASK_ID:-}
M=${SLURM_ARRAY_TASK_COUNT:-}
[ -n "$K" ] && [ -n "$M" ] || usage "not an array task: run it with sbatch --array=1-M"
OUT=${RIEMBEZ_SHARD_ROOT:-results}/$NAME.shards/$K-of-$M

"$RIEMBEZ" run "$CONFIG" --out "$OUT" --shard "$K/$M" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
