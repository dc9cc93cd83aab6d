"""The facts tests/node/check_mcap.mjs checks an MCAP export against, read from the run's HDF5
file with h5py (not conisim's code): message counts per topic, a few /tf samples and LiDAR frames.

    /usr/bin/python3 run_facts.py RUN.h5 FACTS.json
"""
import json
import sys

import h5py
import numpy as np


def stamp_ns(t):
    return int(round(max(0.0, float(t)) * 1e9))


def main(run, out):
    f = h5py.File(run, "r")
    t = f["time"][:]
    n = len(t)
    plan = f["reference/trajectory_p_NB_N"][:]
    fresh = [i for i in range(n) if (i == 0 or not np.array_equal(plan[i], plan[i - 1])) and np.all(np.isfinite(plan[i]))]
    frames_t = f["lidar/frames/time"][:]
    counts = {
        "/tf": n, "/tf_static": 1, "/world/obstacles": 1, "/lidar/points": len(frames_t), "/task/reference": 1,
        "/planner/reference": len(fresh), "/uav/path": 1, "/ugv/path": 1, "/uav/pose": n, "/ugv/pose": n,
        "/uav/twist": n, "/ugv/twist": n, "/status": n,
    }
    tf = []
    for i in sorted({1, n // 3, n // 2, n - 1}):
        transforms = [{"parent": "world", "child": "ugv",
                       "pose": list(f["ugv/p_WN_W"][i]) + list(f["ugv/q_WN"][i])},
                      {"parent": "ugv", "child": "uav",
                       "pose": list(f["relative/true/p_NB_N"][i]) + list(f["relative/true/q_NB"][i])}]
        est = list(f["relative/estimate/p_NB_N"][i]) + list(f["relative/estimate/q_NB"][i])
        if np.all(np.isfinite(est)):
            transforms.append({"parent": "ugv", "child": "uav_estimate", "pose": est})
        tf.append({"stamp_ns": stamp_ns(t[i]), "transforms": transforms})
    off = f["lidar/frames/offsets"][:].astype(int)
    pts = f["lidar/frames/points_N"][:]
    frames = []
    for j in sorted({0, len(frames_t) // 2, len(frames_t) - 1}) if len(frames_t) else []:
        frames.append({"stamp_ns": stamp_ns(frames_t[j]), "points": pts[off[j]:off[j + 1]].tolist()})
    with open(out, "w") as o:
        json.dump({"messages_per_topic": counts, "tf_samples": tf, "lidar_frames": frames}, o)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
