#!/usr/bin/env bash
# One shard of a conisim campaign, as one task of a Slurm job array (docs/campaign.md, "On a
# cluster"). Submit with scripts/slurm/submit.sh, which checks the inputs first and queues the
# merge; by hand:
#   CAMPAIGN=scenarios/table1.yaml SHARDS=24 OUT=table1-shards sbatch --array=1-24 scripts/slurm/campaign.sbatch
# Task K runs shard K/SHARDS into OUT/shard-K. The shard resumes from its journal: a task that
# failed, was cancelled or timed out is completed by submitting its index again.
#
# Environment (defaults): CAMPAIGN (scenarios/table1.yaml), SHARDS (the array's task count), OUT
# (table1-shards), JOBS (SLURM_CPUS_PER_TASK, else 2: worker processes per task), CONISIM
# (build/conisim).
#SBATCH --job-name=conisim-shard
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=01:00:00
set -euo pipefail
CAMPAIGN="${CAMPAIGN:-scenarios/table1.yaml}"
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?submit as a job array (sbatch --array=1-N) or set SHARDS}}"
K="${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N}"
OUT="${OUT:-table1-shards}"
JOBS="${JOBS:-${SLURM_CPUS_PER_TASK:-2}}"
CONISIM="${CONISIM:-build/conisim}"
echo "conisim shard $K/$SHARDS of $CAMPAIGN into $OUT/shard-$K with $JOBS workers on $(hostname)"
exec "$CONISIM" campaign "$CAMPAIGN" --out "$OUT/shard-$K" --shard "$K/$SHARDS" -j "$JOBS"
