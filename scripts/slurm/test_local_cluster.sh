#!/usr/bin/env bash
# The cluster path on a real Slurm: a one-node cluster on 127.0.0.1 (munged, slurmctld, slurmd
# started here without systemd, state in a temporary directory), then
#  1. scripts/slurm/submit.sh on a campaign (default tests/slurm/cluster.yaml: scenarios/quick.yaml's
#     cells, fast UGV, one trial each) in 2 shards; the merged
#     campaign.h5 must hold every trial exactly once, record for record equal to a single-process
#     `conisim campaign` of the same file (wall-clock columns aside);
#  2. the fault case: one array task cancelled (submitted held, scancel JOB_2, the rest released)
#     makes the merge fail naming shard 2;
#     `submit.sh --only 2` completes it, and the merged file equals the reference again.
# It stops exactly the daemons it started (by PID) and removes its state, also when a step fails.
# Needs root (the daemons run as root here) and installs slurm-wlm and munge when missing.
#   scripts/slurm/test_local_cluster.sh [--campaign FILE] [--conisim BIN]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
CAMPAIGN="tests/slurm/cluster.yaml" CONISIM="$ROOT/build/conisim"
while (($#)); do
  case "$1" in
    --campaign) CAMPAIGN="$2"; shift 2 ;;
    --conisim) CONISIM="$(realpath "$2")"; shift 2 ;;
    *) echo "test_local_cluster.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
cd "$ROOT"
[[ $(id -u) -eq 0 ]] || { echo "test_local_cluster.sh: needs root (the Slurm daemons run as root here)" >&2; exit 2; }
[[ -x "$CONISIM" ]] || { echo "test_local_cluster.sh: build $CONISIM first (./scripts/test.sh)" >&2; exit 2; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "test_local_cluster.sh: installing slurm-wlm and munge" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >&2
fi

S="$(mktemp -d /tmp/conisim-slurm.XXXXXX)"
pids=()
cleanup() {
  local rc=$?
  if [[ -n "${SLURM_CONF:-}" ]] && ((${#pids[@]})); then scancel --user=root >/dev/null 2>&1 || true; fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$p" 2>/dev/null || true
  done
  if ((rc != 0)); then
    for log in "$S"/*.log; do [[ -f "$log" ]] && { echo "== $log (last lines)"; tail -n 15 "$log"; } >&2; done
  fi
  rm -rf "$S"
  exit "$rc"
}
trap cleanup EXIT
step() { echo "== $* ($(date -u +%H:%M:%S))"; }

step "munged on $S/munge.socket"
dd if=/dev/urandom of="$S/munge.key" bs=1024 count=1 status=none
chmod 0400 "$S/munge.key"
munged --foreground --force --socket="$S/munge.socket" --key-file="$S/munge.key" --pid-file="$S/munged.pid" \
  --log-file="$S/munged.log" --seed-file="$S/munge.seed" &
pids+=($!)
for _ in $(seq 1 50); do [[ -S "$S/munge.socket" ]] && break; sleep 0.1; done
[[ -S "$S/munge.socket" ]] || { echo "munged did not start" >&2; exit 1; }

step "slurm.conf: one node, 127.0.0.1 only"
cpus=$(nproc)
mem_mb=$(($(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 512))  # the batch scripts ask for --mem
mkdir -p "$S/ctld" "$S/d"
cat > "$S/slurm.conf" <<CONF
ClusterName=conisim-local
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$S/munge.socket
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$S/ctld
SlurmdSpoolDir=$S/d
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$S/slurm.conf"

step "slurmctld and slurmd"
slurmctld -D -f "$SLURM_CONF" > "$S/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N localhost > "$S/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 120); do
  state=$(sinfo -h -N -o %T 2>/dev/null || true)
  [[ "$state" == idle* ]] && break
  sleep 0.5
done
[[ "$state" == idle* ]] || { echo "the node did not come up (state '$state')" >&2; exit 1; }
sinfo

wait_for() {  # job ids: until none is queued or running
  for _ in $(seq 1 1200); do
    [[ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ]] && return 0
    sleep 0.5
  done
  echo "jobs $* did not finish in 10 minutes" >&2
  squeue >&2
  return 1
}
ids() { sed -n 's/^array_id=\([0-9]*\) merge_id=\([0-9]*\)$/\1 \2/p' "$1"; }

step "reference: one process"
"$CONISIM" campaign "$CAMPAIGN" --out "$S/reference" -j 2 > "$S/reference.json" 2> "$S/reference.err"

compare() {  # MERGED: every trial once, equal to the reference
  /usr/bin/python3 - "$S/reference/campaign.h5" "$1" <<'PY'
import sys
import h5py
import numpy as np
ref, got = (h5py.File(p, "r") for p in sys.argv[1:3])
assert got.attrs["complete"] == 1, "the merged file is not complete"
idx = got["trials/index"][:]
assert len(idx) == len(set(idx)) == len(ref["trials/index"]), f"{len(idx)} trials, {len(set(idx))} distinct"
wall = {"wall_time_s", "control_median_ms", "control_p99_ms", "planner_median_ms", "planner_p99_ms"}
order_r, order_g = np.argsort(ref["trials/index"][:]), np.argsort(idx)
bad = [k for k in ref["trials"] if k not in wall and not np.array_equal(
    ref["trials/" + k][:][order_r], got["trials/" + k][:][order_g],
    **({"equal_nan": True} if ref["trials/" + k].dtype.kind == "f" else {}))]
assert not bad, f"columns differ from the single-process run: {bad}"
print(f"merged: {len(idx)} trials, each once, records equal to the single-process run")
PY
}

step "submit: $CAMPAIGN in 2 shards"
"$ROOT/scripts/slurm/submit.sh" --campaign "$CAMPAIGN" --shards 2 --out "$S/run" --jobs 1 --conisim "$CONISIM" \
  | tee "$S/submit.txt"
read -r array merge < <(ids "$S/submit.txt")
wait_for "$array" "$merge"
cat "$S"/run/slurm-merge-*.out
compare "$S/run/campaign.h5"
"$CONISIM" table "$S/run/campaign.h5"

step "fault: task 2 cancelled"
# Held at submission, so task 2 is cancelled before it can start, whatever the scheduler's pace.
"$ROOT/scripts/slurm/submit.sh" --campaign "$CAMPAIGN" --shards 2 --out "$S/fault" --jobs 1 --conisim "$CONISIM" \
  -- --hold | tee "$S/submit2.txt"
read -r array merge < <(ids "$S/submit2.txt")
scancel "${array}_2"
scontrol release "$array" "$merge"
wait_for "$array" "$merge"
if [[ -f "$S/fault/campaign.h5" ]]; then echo "FAIL: the merge wrote a file without shard 2" >&2; exit 1; fi
grep -H "missing or incomplete: 2 " "$S"/fault/slurm-merge-*.out ||
  { echo "FAIL: the merge did not name shard 2" >&2; cat "$S"/fault/slurm-merge-*.out >&2; exit 1; }
step "re-submit shard 2 only"
"$ROOT/scripts/slurm/submit.sh" --campaign "$CAMPAIGN" --shards 2 --out "$S/fault" --jobs 1 --conisim "$CONISIM" \
  --only 2 | tee "$S/submit3.txt"
read -r array merge < <(ids "$S/submit3.txt")
wait_for "$array" "$merge"
compare "$S/fault/campaign.h5"
step "done"
