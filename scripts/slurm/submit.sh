#!/usr/bin/env bash
# Submits a sharded conisim campaign to Slurm: a job array of SHARDS tasks (campaign.sbatch), then
# the merge (merge.sbatch, after every task has ended). Checks everything it can before queueing
# anything: the binary, the campaign file and every cell's scenario (`conisim campaign
# --dry-run`), the shard count, the output directory, and that sbatch is there.
#
#   scripts/slurm/submit.sh [--campaign FILE] [--shards N] [--out DIR] [--jobs J] [--conisim BIN]
#                           [--only K,K,...] [-- extra sbatch arguments]
#
# Defaults (or the environment's CAMPAIGN, SHARDS, OUT, JOBS, CONISIM): scenarios/table1.yaml,
# 24 shards, table1-shards, 2 workers per task, build/conisim. --only re-submits just those
# indices (the shards of failed or cancelled tasks resume from their journals) and a new merge.
# Prints the array's and the merge's job ids. docs/campaign.md, "On a cluster".
set -euo pipefail
CAMPAIGN="${CAMPAIGN:-scenarios/table1.yaml}" SHARDS="${SHARDS:-24}" OUT="${OUT:-table1-shards}"
JOBS="${JOBS:-2}" CONISIM="${CONISIM:-build/conisim}" ONLY=""
extra=()
die() { echo "submit.sh: $*" >&2; exit 2; }
while (($#)); do
  case "$1" in
    --campaign) CAMPAIGN="${2:?--campaign FILE}"; shift 2 ;;
    --shards) SHARDS="${2:?--shards N}"; shift 2 ;;
    --out) OUT="${2:?--out DIR}"; shift 2 ;;
    --jobs) JOBS="${2:?--jobs J}"; shift 2 ;;
    --conisim) CONISIM="${2:?--conisim BIN}"; shift 2 ;;
    --only) ONLY="${2:?--only K,K,...}"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command -v sbatch >/dev/null || die "sbatch not found: this needs a Slurm client (and SLURM_CONF when not /etc/slurm/slurm.conf)"
[[ -x "$CONISIM" ]] || die "--conisim $CONISIM is not an executable (build it with ./scripts/test.sh or ./scripts/demo.sh)"
[[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] || die "--shards must be a positive integer, not '$SHARDS'"
[[ "$JOBS" =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a positive integer, not '$JOBS'"
[[ -f "$CAMPAIGN" ]] || die "--campaign $CAMPAIGN does not exist"
if [[ -n "$ONLY" ]]; then
  [[ "$ONLY" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--only takes indices like 2,5,7, not '$ONLY'"
  for k in ${ONLY//,/ }; do ((k >= 1 && k <= SHARDS)) || die "--only: index $k is outside 1..$SHARDS"; done
fi
mkdir -p "$OUT" || die "cannot create --out $OUT"
# Every cell's scenario, the shard split and the output directory, as the tasks will see them.
"$CONISIM" campaign "$CAMPAIGN" --out "$OUT/shard-1" --shard "1/$SHARDS" --dry-run > "$OUT/dry_run.json" ||
  die "the campaign does not load (above); nothing was submitted"
array="${ONLY:-1-$SHARDS}"
export CAMPAIGN SHARDS OUT JOBS CONISIM
array_id=$(sbatch --parsable --array="$array" --cpus-per-task="$JOBS" --output="$OUT/slurm-%A_%a.out" \
  --export=ALL "${extra[@]}" "$here/campaign.sbatch")
array_id="${array_id%%;*}"
merge_id=$(sbatch --parsable --dependency="afterany:$array_id" --output="$OUT/slurm-merge-%j.out" \
  --export=ALL "${extra[@]}" "$here/merge.sbatch")
merge_id="${merge_id%%;*}"
echo "submitted shards [$array] of $CAMPAIGN as job $array_id, the merge as job $merge_id (output $OUT/campaign.h5)"
echo "array_id=$array_id merge_id=$merge_id"
