#!/usr/bin/env bash
# ctest Export.McapOfTheDefaultTrialIsReadByIndependentReaders: `conisim run --mcap` on the default
# scenario (every LiDAR frame), facts from the HDF5 file with h5py, then the MCAP file read by
# @mcap/core and decoded by @foxglove/rosmsg2-serialization (tests/node/check_mcap.mjs), with zstd
# chunks and stored ones; then one campaign trial replayed alone with --mcap.
#   mcap_export_test.sh CONISIM WORKDIR
set -euo pipefail
conisim=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
if [[ ! -d "$here/node_modules/@mcap/core" ]]; then
  echo "tests/node/node_modules is missing: scripts/test.sh installs it (npm ci --prefix tests/node)" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
"$conisim" run --mcap "$work/default.mcap" -o "$work/default.h5" > "$work/run.log"
/usr/bin/python3 "$here/run_facts.py" "$work/default.h5" "$work/facts.json"
node "$here/check_mcap.mjs" "$work/default.mcap" "$work/facts.json"
"$conisim" export "$work/default.h5" --out "$work/stored.mcap" --compression none --json > "$work/stored.json"
node "$here/check_mcap.mjs" "$work/stored.mcap" "$work/facts.json"
# A campaign's trial: one trial of tests/slurm/cluster.yaml (fast UGV, short), replayed alone into a recording.
root=$(cd "$here/../.." && pwd)
"$conisim" campaign "$root/tests/slurm/cluster.yaml" --shard 1/8 --out "$work/quick" > "$work/campaign.log" 2>&1
"$conisim" run --replay "$work/quick/campaign.h5" --trial 0 -o "$work/replay.h5" --mcap "$work/replay.mcap" > "$work/replay.log"
/usr/bin/python3 "$here/run_facts.py" "$work/replay.h5" "$work/replay.json"
node "$here/check_mcap.mjs" "$work/replay.mcap" "$work/replay.json"
