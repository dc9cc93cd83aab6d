#!/usr/bin/env bash
# Builds conisim (Release, into build/) and runs the main job on the default scenario,
# scenarios/default.yaml, printing where its output went. Idempotent; installs missing Debian
# packages first (needs root or sudo).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
conisim_build
out_dir="$CONISIM_BUILD/demo"
mkdir -p "$out_dir"
"$CONISIM_BUILD/conisim" run "$CONISIM_ROOT/scenarios/default.yaml" --out "$out_dir/default.h5" \
  --mcap "$out_dir/default.mcap"
echo
echo "demo: time series of the default scenario written to $out_dir/default.h5"
echo "demo: the same trial as a ROS 2 recording for Foxglove, Lichtblick, rerun or ros2 bag: $out_dir/default.mcap"
echo "      (topics and frames: docs/visualisation.md)"
echo "demo: its layout is described in docs/output.md; read it with h5py as shown in the README."
if /usr/bin/python3 -c "import h5py, matplotlib, numpy" 2>/dev/null; then
  echo "demo: plots of the trial:"
  /usr/bin/python3 "$CONISIM_ROOT/scripts/plot_trial.py" "$out_dir/default.h5" --out-prefix "$out_dir/default"
  echo "demo: a video of the trial, in real time:"
  /usr/bin/python3 "$CONISIM_ROOT/scripts/render_trial.py" "$out_dir/default.h5" --out "$out_dir/default.mp4"
else
  echo "demo: Debian's python3-h5py / python3-matplotlib missing, no plots (scripts/install-deps.sh installs them)"
fi
echo
echo "demo: a small campaign (scenarios/quick.yaml: both tasks, all four planners, 3 paired trials each)"
rm -rf "$out_dir/quick"
"$CONISIM_BUILD/conisim" campaign "$CONISIM_ROOT/scenarios/quick.yaml" --out "$out_dir/quick" -j "$CONISIM_JOBS"
echo
"$CONISIM_BUILD/conisim" table "$out_dir/quick/campaign.h5"
echo
echo "demo: campaign records in $out_dir/quick/campaign.h5 (layout: docs/campaign.md)"
if /usr/bin/python3 -c "import h5py, matplotlib, numpy" 2>/dev/null; then
  echo "demo: plots of the campaign (success rates with intervals beside the paper's, clearances, compute times):"
  /usr/bin/python3 "$CONISIM_ROOT/scripts/plot_campaign.py" "$out_dir/quick/campaign.h5" --conisim "$CONISIM_BUILD/conisim"
fi
