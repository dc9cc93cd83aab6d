#!/usr/bin/env bash
# Table I on a Slurm cluster: a job array of N shards, then a merge job that starts when every
# shard has finished (afterok). Submit from the repository root, after ./scripts/test.sh has built
# build/conisim on a node that shares the file system:
#
#   SHARDS=24 sbatch --array=1-24 scripts/slurm/table1.sbatch
#
# The script submits the merge itself (once, from array task 1), and every task resumes from its
# own journal if it is requeued or run again.
#SBATCH --job-name=conisim-table1
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=table1-shards/slurm-%A_%a.out
set -euo pipefail
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?submit as a job array: sbatch --array=1-N}}"
K="${SLURM_ARRAY_TASK_ID:?submit as a job array}"
OUT="${OUT:-table1-shards}"
mkdir -p "$OUT"
if [ "$K" = "1" ]; then
  # The merge waits for every task of this array to succeed.
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=conisim-table1-merge \
    --output="$OUT/slurm-merge-%j.out" --wrap \
    "build/conisim merge $OUT/shard-*/campaign.h5 --out $OUT/table1.h5 && build/conisim table $OUT/table1.h5 > $OUT/table1.md"
fi
build/conisim campaign scenarios/table1.yaml --out "$OUT/shard-$K" --shard "$K/$SHARDS" -j "${SLURM_CPUS_PER_TASK:-2}"
