#!/usr/bin/env bash
# A reference sample of what conisim computes, for checking that a change moves no number:
# trial 0 of each of Table I's 48 cells (`--shard 1/100` of scenarios/table1.yaml: every planner,
# task, density and speed) and twelve single runs that cover what Table I does not (landing,
# navigation, open loop, planner none and foa_pointmass, faults, control latency).
#
#   scripts/reference_sample.sh BINARY OUT_DIR      # writes OUT_DIR/campaign/ and OUT_DIR/runs/
#   scripts/reference_sample.sh --compare A_DIR B_DIR
#
# Take the sample with the binary before the change and with the one after (same build flags:
# -march changes floating-point results), then compare: every record and time series bit for bit,
# wall-clock fields skipped (scripts/compare_outputs.py). Exit 1 when anything differs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY=/usr/bin/python3
RUNS=(
  "default"
  "directional_landing"
  "navigation_pillar --set planner.type=ego_planner"
  "navigation_pillar --set planner.type=vo"
  "mpc_orbit"
  "open_loop_aggressive"
  "pillar_on_path"
  "orbit_dense --set planner.type=avo --set sim.duration_s=8"
  "leader_following_dense --set planner.type=none --set sim.duration_s=6"
  "leader_following_medium --set faults.imu_nonfinite_probability=0.02 --set faults.point_nonfinite_probability=0.001 --set faults.empty_frame_probability=0.1 --set sim.duration_s=6"
  "navigation_sparse --set planner.type=foa_pointmass"
  "open_loop_hover --set sim.control_latency_s=0.02"
)

if [[ "${1:-}" == "--compare" ]]; then
  [[ $# -eq 3 ]] || { echo "usage: $0 --compare A_DIR B_DIR" >&2; exit 2; }
  status=0
  echo "campaign: $("$PY" "$ROOT/scripts/compare_outputs.py" "$2/campaign/campaign.h5" "$3/campaign/campaign.h5" | tail -1)" || status=1
  "$PY" "$ROOT/scripts/compare_outputs.py" "$2/campaign/campaign.h5" "$3/campaign/campaign.h5" >/dev/null || status=1
  for i in "${!RUNS[@]}"; do
    if out=$("$PY" "$ROOT/scripts/compare_outputs.py" "$2/runs/r$i.h5" "$3/runs/r$i.h5"); then :; else status=1; fi
    echo "run $i (${RUNS[$i]}): $(tail -1 <<<"$out")"
  done
  exit $status
fi

[[ $# -eq 2 ]] || { echo "usage: $0 BINARY OUT_DIR | --compare A_DIR B_DIR" >&2; exit 2; }
BIN="$(realpath "$1")" OUT="$2"
mkdir -p "$OUT/runs"
cd "$ROOT"
"$BIN" campaign scenarios/table1.yaml --shard 1/100 --out "$OUT/campaign" -j "${CONISIM_JOBS:-2}" >"$OUT/campaign.log" 2>&1
for i in "${!RUNS[@]}"; do
  read -r -a args <<<"${RUNS[$i]}"
  "$BIN" run "scenarios/${args[0]}.yaml" "${args[@]:1}" --out "$OUT/runs/r$i.h5" --json >"$OUT/runs/r$i.json" 2>"$OUT/runs/r$i.log"
done
echo "reference sample in $OUT: $(ls "$OUT/runs"/*.h5 | wc -l) runs, campaign $OUT/campaign/campaign.h5"
