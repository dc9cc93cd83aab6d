#!/usr/bin/env bash
# ctest Render.TrialVideoHasTheFrameCountAndDurationItsSpeedGives: the default trial rendered at
# 8x and 5 frames/s by scripts/render_trial.py, then ffprobe (not matplotlib) counts the MP4's
# frames and reads its duration: N = round(T / 8 * 5) + 1 frames and N / 5 s, T the run's length.
#   render_trial_test.sh CONISIM WORKDIR
set -euo pipefail
conisim=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work" && mkdir -p "$work"
"$conisim" run -o "$work/default.h5" --set sim.record_lidar_every=1 > "$work/run.log"
/usr/bin/python3 "$root/scripts/render_trial.py" "$work/default.h5" --out "$work/default.mp4" --speed 8 --fps 5
read -r frames duration < <(/usr/bin/python3 - "$work/default.h5" <<'PY'
import sys, h5py
t = h5py.File(sys.argv[1], "r")["time"][:]
n = round((t[-1] - t[0]) / 8 * 5) + 1
print(n, n / 5)
PY
)
probe=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,duration,r_frame_rate \
  -of default=noprint_wrappers=1 "$work/default.mp4")
echo "$probe"
got_frames=$(sed -n 's/^nb_read_frames=//p' <<<"$probe")
got_duration=$(sed -n 's/^duration=//p' <<<"$probe")
got_rate=$(sed -n 's/^r_frame_rate=//p' <<<"$probe")
# The default trial lasts over 20 s in every build (25.7 s g++, 21.9 s clang): a short video means
# the run or the renderer stopped early, whatever the count agreement below says.
(( frames >= 12 )) || { echo "FAIL: the run gives only $frames frames"; exit 1; }
[[ "$got_rate" == "5/1" ]] || { echo "FAIL: frame rate $got_rate, expected 5/1"; exit 1; }
[[ "$got_frames" == "$frames" ]] || { echo "FAIL: $got_frames frames, expected $frames"; exit 1; }
/usr/bin/python3 -c "import sys; sys.exit(abs($got_duration - $duration) > 1e-6)" ||
  { echo "FAIL: duration $got_duration s, expected $duration s"; exit 1; }
echo "ok: $got_frames frames, $got_duration s"
