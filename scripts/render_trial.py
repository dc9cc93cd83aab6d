#!/usr/bin/python3
"""Render one `conisim run` trial as an MP4 video (matplotlib + Debian's ffmpeg), headless.

Each frame: a top view in W of the map (pillars and other pieces), the UGV and the UAV with the
last few seconds of their paths, the latest LiDAR frame the run stored (moved from N to W with the
UGV's pose), the planner's reference the controller received, and the minimum clearance so far;
an inset in N shows the UAV relative to the UGV (truth and the stack's estimate) and the reference.

Usage (Debian's python3 with python3-matplotlib, python3-h5py, python3-numpy; ffmpeg):
  build/conisim run --mcap trial.mcap --out trial.h5     # every LiDAR frame stored
  scripts/render_trial.py trial.h5 --out trial.mp4 [--speed 1] [--fps 20] [--trail 3]

--speed 2 plays the trial twice as fast as real time: the video has N = round(duration / speed *
fps) + 1 frames (the first at t = 0, the last at the trial's end) and lasts N / fps seconds.
"""
import argparse
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.animation import FFMpegWriter
from matplotlib.patches import Circle, Polygon
import numpy as np


def rot(q):
    """Rotation matrices from quaternions (w, x, y, z), shape (..., 3, 3)."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def draw_map(ax, primitives):
    for row in primitives:
        kind, cx, cy = int(row[0]), row[2], row[3]
        if kind == 0:
            ax.add_patch(Circle((cx, cy), row[11], color="0.6", zorder=1))
        elif kind == 1:
            hx, hy, yaw = row[8], row[9], row[13]
            c, s = np.cos(yaw), np.sin(yaw)
            corners = [(cx + c * a - s * b, cy + s * a + c * b) for a, b in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]
            ax.add_patch(Polygon(corners, color="0.6", zorder=1))
        else:  # sphere, capsule: the circle about its centre
            ax.add_patch(Circle((cx, cy), row[11], color="0.6", zorder=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="the run's .h5 file")
    ap.add_argument("--out", required=True, help="the MP4 file to write")
    ap.add_argument("--speed", type=float, default=1.0, help="playback speed over real time (default 1)")
    ap.add_argument("--fps", type=int, default=20, help="frames per second of the video (default 20)")
    ap.add_argument("--trail", type=float, default=3.0, help="seconds of path shown behind each vehicle (default 3)")
    ap.add_argument("--dpi", type=int, default=100)
    a = ap.parse_args()
    if a.speed <= 0 or a.fps <= 0 or a.trail < 0:
        sys.exit("render_trial: --speed and --fps must be positive, --trail non-negative")
    f = h5py.File(a.run, "r")
    if f.attrs.get("format", b"") not in (b"conisim-run", "conisim-run"):
        print(f"render_trial: {a.run} is not a conisim run file", file=sys.stderr)
        sys.exit(2)
    t = f["/time"][:]
    p_WN, q_WN = f["/ugv/p_WN_W"][:], f["/ugv/q_WN"][:]
    p_WB = f["/uav/p_WB_W"][:]
    p_NB, p_NB_est = f["/relative/true/p_NB_N"][:], f["/relative/estimate/p_NB_N"][:]
    plan = f["/reference/trajectory_p_NB_N"][:].reshape(len(t), -1, 3)
    clearance = f["/uav/clearance_m"][:]
    min_so_far = np.minimum.accumulate(np.where(np.isfinite(clearance), clearance, np.inf))
    R_WN = rot(q_WN)
    frame_t, frame_off, frame_pts = f["/lidar/frames/time"][:], f["/lidar/frames/offsets"][:].astype(int), f["/lidar/frames/points_N"][:]
    outcome = f.attrs["outcome"]
    outcome = outcome.decode() if isinstance(outcome, bytes) else outcome
    duration = float(t[-1] - t[0])
    frames = int(round(duration / a.speed * a.fps)) + 1

    fig = plt.figure(figsize=(12, 7))
    ax = fig.add_axes([0.06, 0.08, 0.64, 0.84])
    ax.set_aspect("equal")
    draw_map(ax, f["/world/primitives"][:])
    pad = 3.0
    both = np.vstack([p_WN[:, :2], p_WB[:, :2]])
    ax.set_xlim(both[:, 0].min() - pad, both[:, 0].max() + pad)
    ax.set_ylim(both[:, 1].min() - pad, both[:, 1].max() + pad)
    ax.set_xlabel("x (m, W)")
    ax.set_ylabel("y (m, W)")
    lidar = ax.scatter([], [], s=2, c="tab:orange", zorder=2, label="LiDAR frame")
    ugv_trail, = ax.plot([], [], "-", c="tab:blue", lw=1.5, zorder=3)
    uav_trail, = ax.plot([], [], "-", c="tab:red", lw=1.5, zorder=3)
    ref_line, = ax.plot([], [], ".-", c="tab:green", lw=2, ms=4, zorder=6, label="planner reference")
    ugv_dot, = ax.plot([], [], "s", c="tab:blue", ms=8, zorder=5, label="UGV")
    uav_dot, = ax.plot([], [], "o", c="tab:red", ms=7, zorder=5, label="UAV")
    ax.legend(loc="upper right", fontsize=8)
    title = ax.set_title("")
    inset = fig.add_axes([0.74, 0.25, 0.24, 0.45])
    inset.set_aspect("equal")
    rel = np.vstack([p_NB[:, :2], p_NB_est[np.isfinite(p_NB_est[:, 0]), :2]])
    span = max(1.5, np.nanmax(np.abs(rel)) + 0.5)
    inset.set_xlim(-span, span)
    inset.set_ylim(-span, span)
    inset.set_title("in N (the UGV's frame; the UGV at 0)", fontsize=9)
    inset.tick_params(labelsize=7)
    inset.plot([0], [0], "s", c="tab:blue", ms=6)
    in_ref, = inset.plot([], [], ".-", c="tab:green", lw=1.5, ms=3, label="reference")
    in_true, = inset.plot([], [], "o", c="tab:red", ms=6, label="UAV (truth)")
    in_est, = inset.plot([], [], "x", c="k", ms=6, label="UAV (estimate)")
    inset.set_xlabel("x (m, N)", fontsize=8)
    inset.set_ylabel("y (m, N)", fontsize=8)
    inset.legend(loc="lower right", fontsize=7)

    writer = FFMpegWriter(fps=a.fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    tmp = a.out + ".tmp.mp4"
    with writer.saving(fig, tmp, dpi=a.dpi):
        for k in range(frames):
            tk = t[0] + min(duration, k * a.speed / a.fps)
            i = min(len(t) - 1, int(np.searchsorted(t, tk, side="right")) - 1)
            lo = int(np.searchsorted(t, t[i] - a.trail))
            ugv_trail.set_data(p_WN[lo:i + 1, 0], p_WN[lo:i + 1, 1])
            uav_trail.set_data(p_WB[lo:i + 1, 0], p_WB[lo:i + 1, 1])
            ugv_dot.set_data([p_WN[i, 0]], [p_WN[i, 1]])
            uav_dot.set_data([p_WB[i, 0]], [p_WB[i, 1]])
            ref = plan[i]
            if np.all(np.isfinite(ref)):
                ref_W = p_WN[i] + ref @ R_WN[i].T
                ref_line.set_data(ref_W[:, 0], ref_W[:, 1])
                in_ref.set_data(ref[:, 0], ref[:, 1])
            j = int(np.searchsorted(frame_t, t[i], side="right")) - 1
            if j >= 0:
                fi = min(len(t) - 1, int(np.searchsorted(t, frame_t[j])))  # the UGV's pose when the frame arrived
                pts = frame_pts[frame_off[j]:frame_off[j + 1]]
                pts_W = p_WN[fi] + pts @ R_WN[fi].T
                lidar.set_offsets(pts_W[:, :2])
            in_true.set_data([p_NB[i, 0]], [p_NB[i, 1]])
            if np.all(np.isfinite(p_NB_est[i])):
                in_est.set_data([p_NB_est[i, 0]], [p_NB_est[i, 1]])
            title.set_text(f"t = {t[i]:5.2f} s   min clearance so far {min_so_far[i]:.2f} m   "
                           f"({a.speed:g}x; outcome {outcome} at {f.attrs['outcome_time_s']:.2f} s)")
            writer.grab_frame()
    os.replace(tmp, a.out)
    print(f"wrote {a.out}: {frames} frames at {a.fps} fps, {frames / a.fps:.3f} s of video "
          f"for {duration:.3f} s simulated")


if __name__ == "__main__":
    main()
