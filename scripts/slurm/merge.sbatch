#!/usr/bin/env bash
# The merge of a sharded campaign (submitted by scripts/slurm/submit.sh after the array,
# --dependency=afterany): every shard must be complete, or it fails naming the ones that are not,
# and `submit.sh --only K,...` re-runs them (and queues this again).
# Environment: SHARDS, OUT, CONISIM (as campaign.sbatch), MERGED (OUT/campaign.h5).
#SBATCH --job-name=conisim-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:30:00
set -euo pipefail
SHARDS="${SHARDS:?set SHARDS}"
OUT="${OUT:-table1-shards}"
CONISIM="${CONISIM:-build/conisim}"
MERGED="${MERGED:-$OUT/campaign.h5}"
missing=()
for k in $(seq 1 "$SHARDS"); do
  f="$OUT/shard-$k/campaign.h5"
  if [[ ! -f "$f" ]]; then
    missing+=("$k (no $f)")
  elif ! "$CONISIM" table "$f" --format json 2>/dev/null | grep -q '"complete":true'; then
    missing+=("$k (incomplete: $f)")
  fi
done
if ((${#missing[@]})); then
  echo "conisim merge: ${#missing[@]} of $SHARDS shards missing or incomplete: ${missing[*]}" >&2
  echo "conisim merge: re-run them with scripts/slurm/submit.sh --only <indices> (same CAMPAIGN, SHARDS, OUT)" >&2
  exit 1
fi
files=()
for k in $(seq 1 "$SHARDS"); do files+=("$OUT/shard-$k/campaign.h5"); done
"$CONISIM" merge "${files[@]}" --out "$MERGED"
"$CONISIM" table "$MERGED"
