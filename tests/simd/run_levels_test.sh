#!/usr/bin/env bash
# ctest Simd.TrialsAtEveryLevelWriteIdenticalRunFiles: the kernels' AVX2 / AVX-512 variants
# (conisim/core/simd.hpp) change no bit of a closed-loop trial. The default scenario, 10 s, with
# VO (its time-to-collision kernel) and with CoNi-OA (the NMPC's dense solver in both), flown with
# CONISIM_SIMD capped at each level and compared with scripts/compare_outputs.py (every time
# series, LiDAR frame, metric and outcome, through their bit patterns).
#   run_levels_test.sh CONISIM WORKDIR
set -euo pipefail
conisim=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work" && mkdir -p "$work"
cpu=$("$conisim" version --json | /usr/bin/python3 -c "import json, sys; print(json.load(sys.stdin)['cpu_simd'])")
levels=(baseline)
[[ $cpu == avx2 || $cpu == avx512 ]] && levels+=(avx2)
[[ $cpu == avx512 ]] && levels+=(avx512)
echo "this CPU runs: ${levels[*]}"
(( ${#levels[@]} > 1 )) || { echo "ok: only the baseline runs here, nothing to compare"; exit 0; }
for planner in vo coni_oa; do
  for level in "${levels[@]}"; do
    CONISIM_SIMD=$level "$conisim" run -o "$work/$planner.$level.h5" --set sim.duration_s=10 \
      --set planner.type=$planner > "$work/$planner.$level.log"
    grep -q "kernels $level" <(/usr/bin/python3 -c "import h5py, sys; print(h5py.File(sys.argv[1], 'r').attrs['build'])" \
      "$work/$planner.$level.h5") || { echo "FAIL: $planner.$level.h5 does not record kernels $level"; exit 1; }
  done
  for level in "${levels[@]:1}"; do
    /usr/bin/python3 "$root/scripts/compare_outputs.py" "$work/$planner.baseline.h5" "$work/$planner.$level.h5"
    echo "ok: $planner at $level identical to the baseline"
  done
done
