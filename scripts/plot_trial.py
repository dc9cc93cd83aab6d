#!/usr/bin/python3
"""Plot one `conisim run` trial: three PNG files beside --out-prefix.

  <prefix>_top.png     top view in W: obstacles, the UGV's and the UAV's paths, the point of
                       minimum clearance (and the violation, when the trial ended in one)
  <prefix>_flight.png  the paper's "UAV flight data": relative position and velocity in N, and
                       the clearance to obstacles and to the UGV, over time
  <prefix>_3d.png      3D view in N: the UAV's relative path and the reference trajectories the
                       controller received at a few instants

Usage (Debian's python3 with python3-matplotlib, python3-h5py, python3-numpy):
  build/conisim run scenarios/default.yaml --out trial.h5
  scripts/plot_trial.py trial.h5 --out-prefix trial
"""
import argparse

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Circle, Polygon
import numpy as np



def metrics(f):
    names = f["/metrics/values"].attrs["columns"]
    names = names.decode() if isinstance(names, bytes) else names
    return dict(zip(names.split(","), f["/metrics/values"][:]))


def top_view(f, out):
    fig, ax = plt.subplots(figsize=(9, 7))
    for row in f["/world/primitives"][:]:
        kind, cx, cy = int(row[0]), row[2], row[3]
        if kind == 0:  # cylinder
            ax.add_patch(Circle((cx, cy), row[11], color="0.55"))
        elif kind == 1:  # box, yawed
            hx, hy, yaw = row[8], row[9], row[13]
            c, s = np.cos(yaw), np.sin(yaw)
            corners = [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]
            ax.add_patch(Polygon(corners, color="0.55"))
        elif kind == 2:  # sphere
            ax.add_patch(Circle((cx, cy), row[11], color="0.7"))
        else:  # capsule (ring pieces)
            ax.plot([row[2], row[5]], [row[3], row[6]], color="0.7", lw=1)
    ugv = f["/ugv/p_WN_W"][:]
    uav = f["/uav/p_WB_W"][:]
    ax.plot(ugv[:, 0], ugv[:, 1], color="tab:blue", label="UGV")
    ax.plot(uav[:, 0], uav[:, 1], color="tab:orange", label="UAV")
    ax.plot(ugv[0, 0], ugv[0, 1], "o", color="tab:blue")
    ax.plot(ugv[-1, 0], ugv[-1, 1], "s", color="tab:blue")
    m = metrics(f)
    outcome = f.attrs["outcome"]
    outcome = outcome.decode() if isinstance(outcome, bytes) else outcome
    if np.isfinite(m.get("min_clearance_x_m", np.nan)):
        ax.plot(m["min_clearance_x_m"], m["min_clearance_y_m"], "x", color="red", ms=12, mew=2,
                label="min clearance %.3f m%s" % (m["min_clearance_m"], " (violation)" if outcome == "collision" else ""))
    ax.set_aspect("equal")
    ax.set_xlabel("x_W (m)")
    ax.set_ylabel("y_W (m)")
    ax.set_title("%s: %s at %.1f s" % (f.attrs["scenario"], outcome, f.attrs["outcome_time_s"]))
    ax.legend(loc="upper right")
    pad = 1.0
    lo = np.minimum(ugv[:, :2].min(0), uav[:, :2].min(0)) - pad
    hi = np.maximum(ugv[:, :2].max(0), uav[:, :2].max(0)) + pad
    ax.set_xlim(min(lo[0], -13.5), max(hi[0], 13.5))
    ax.set_ylim(min(lo[1], -10.5), max(hi[1], 10.5))
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def flight_data(f, out):
    t = f["/time"][:]
    p = f["/relative/true/p_NB_N"][:]
    v = f["/relative/true/v_NB_N"][:]
    goal = f["/reference/p_NB_N"][:]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, (name, color) in enumerate(zip("xyz", ("tab:red", "tab:green", "tab:blue"))):
        axes[0].plot(t, p[:, i], color=color, label="p_" + name)
        axes[0].plot(t, goal[:, i], color=color, ls="--", lw=0.8)
        axes[1].plot(t, v[:, i], color=color, label="v_" + name)
    axes[0].set_ylabel("position in N (m)\n(dashed: task goal)")
    axes[1].set_ylabel("velocity in N (m/s)")
    clear = f["/uav/clearance_m"][:]
    axes[2].plot(t, np.where(np.isfinite(clear), clear, np.nan), color="k", label="to obstacles")
    axes[2].plot(t, f["/uav/ugv_clearance_m"][:], color="tab:purple", label="to the UGV body")
    axes[2].axhline(0.1, color="red", lw=0.8, ls=":", label="0.1 m")
    axes[2].set_ylabel("clearance (m)")
    axes[2].set_xlabel("time (s)")
    axes[2].set_ylim(bottom=-0.05)
    for ax in axes:
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def view_3d(f, out, instants=6):
    p = f["/relative/true/p_NB_N"][:]
    t = f["/time"][:]
    traj = f["/reference/trajectory_p_NB_N"][:]
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color="tab:orange", lw=1, label="UAV in N")
    rows = np.linspace(1, len(t) - 1, instants).astype(int)
    cmap = plt.get_cmap("viridis")
    for j, r in enumerate(rows):
        pts = traj[r].reshape(-1, 3)
        if not np.isfinite(pts).all():
            continue
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-o", ms=2, color=cmap(j / max(instants - 1, 1)),
                label="reference at %.1f s" % t[r])
    ax.scatter([0], [0], [0], marker="s", color="tab:blue", label="UGV deck (N's origin)")
    ax.set_xlabel("x_N (m)")
    ax.set_ylabel("y_N (m)")
    ax.set_zlabel("z_N (m)")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_file")
    ap.add_argument("--out-prefix", default=None, help="default: the run file without .h5")
    args = ap.parse_args()
    prefix = args.out_prefix or (args.run_file[:-3] if args.run_file.endswith(".h5") else args.run_file)
    with h5py.File(args.run_file, "r") as f:
        top_view(f, prefix + "_top.png")
        flight_data(f, prefix + "_flight.png")
        view_3d(f, prefix + "_3d.png")
    for s in ("top", "flight", "3d"):
        print("%s_%s.png" % (prefix, s))


if __name__ == "__main__":
    main()
