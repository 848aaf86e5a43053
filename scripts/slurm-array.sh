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
#SBATCH --job-name=riembez-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

CONFIG=${1:?usage: sbatch --array=1-M scripts/slurm-array.sh CONFIG.yaml}
NAME=$(basename "$CONFIG" .yaml)
RIEMBEZ=${RIEMBEZ:-build/bin/riembez}
K=${SLURM_ARRAY_TASK_ID:?run me with sbatch --array=1-M}
M=${SLURM_ARRAY_TASK_COUNT:?run me with sbatch --array=1-M}
OUT=results/$NAME.shards/$K-of-$M

"$RIEMBEZ" run "$CONFIG" --out "$OUT" --shard "$K/$M" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
