#!/usr/bin/python3
"""The published CoNi-OA holding a point at rest while the UGV carries a pillar through it
(docs/fidelity.md): one figure from several `conisim run` files of scenarios/pillar_on_path.yaml.

  left   top view in N: the goal, the pillar's track through N (it is fixed in W, so in N it
         moves against the UGV's motion), and each run's UAV path
  right  the distance from the UAV's centre to the pillar's surface over time, against the two
         readings of the paper's collision rule, and the UAV's speed in N below it

Usage (Debian's python3 with python3-matplotlib, python3-h5py, python3-numpy):
  build/conisim run scenarios/pillar_on_path.yaml --set planner.type=none --out none.h5
  build/conisim run scenarios/pillar_on_path.yaml --set planner.coni_oa.paper_form=true --out paper.h5
  build/conisim run scenarios/pillar_on_path.yaml --out escape.h5
  scripts/plot_pillar_at_rest.py none.h5:none paper.h5:"CoNi-OA as published" \
      escape.h5:"CoNi-OA + escape" --out pillar_at_rest.png
"""
import argparse

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def rotation_WN(q):
    """R_WN from the (w, x, y, z) quaternions q_WN, one per row."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def load(path):
    with h5py.File(path, "r") as f:
        cylinders = [row for row in f["/world/primitives"][:] if int(row[0]) == 0]
        if len(cylinders) != 1:
            raise SystemExit(f"{path}: expected the scenario's one pillar, found {len(cylinders)} cylinders")
        pillar = cylinders[0]
        c_W, radius = np.array([pillar[2], pillar[3], 0.0]), float(pillar[11])
        t = f["/time"][:]
        p_NB_N = f["/relative/true/p_NB_N"][:]
        v_NB_N = f["/relative/true/v_NB_N"][:]
        p_WN_W = f["/ugv/p_WN_W"][:]
        R_WN = rotation_WN(f["/ugv/q_WN"][:])
        goal_N = f["/reference/p_NB_N"][:]
    # The pillar's axis in N: R_NW (c_W - p_WN_W), height ignored (the pillar spans the flight).
    c_N = np.einsum("nji,nj->ni", R_WN, c_W[None, :] - p_WN_W)
    d_xy = np.linalg.norm(p_NB_N[:, :2] - c_N[:, :2], axis=1) - radius
    return dict(t=t, p=p_NB_N, speed=np.linalg.norm(v_NB_N, axis=1), pillar_N=c_N, radius=radius,
                centre_clearance=d_xy, goal=goal_N)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="FILE.h5[:label]")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--sphere-radius", type=float, default=0.2, help="the UAV's collision sphere (m)")
    ap.add_argument("--margin", type=float, default=0.1, help="the paper's 0.1 m (m)")
    a = ap.parse_args()

    runs = []
    for spec in a.runs:
        path, _, label = spec.partition(":")
        runs.append((label or path, load(path)))

    fig = plt.figure(figsize=(12, 6.5))
    top = fig.add_subplot(1, 2, 1)
    dist = fig.add_subplot(2, 2, 2)
    speed = fig.add_subplot(2, 2, 4, sharex=dist)
    first = max((r for _, r in runs), key=lambda r: len(r["t"]))  # the longest run shows the whole pass
    c_N, t = first["pillar_N"], first["t"]
    top.plot(c_N[:, 0], c_N[:, 1], color="0.6", lw=1, ls="--", label="pillar's axis in N (fixed in W)")
    for k in range(0, len(t), max(1, int(round(1.0 / max(t[1] - t[0], 1e-9))))):  # its outline every 1 s
        top.add_patch(plt.Circle(c_N[k, :2], first["radius"], fill=False, color="0.5", alpha=0.5))
    top.plot(first["goal"][0, 0], first["goal"][0, 1], "k*", ms=14, label="goal (at rest in N)")
    for label, r in runs:
        ended = r["t"][-1] < first["t"][-1] - 1e-9  # the run stopped early: it ended in a collision
        line, = top.plot(r["p"][:, 0], r["p"][:, 1], lw=1.6, label=label)
        top.plot(r["p"][-1, 0], r["p"][-1, 1], "x" if ended else "o", color=line.get_color(), ms=9)
        dist.plot(r["t"], r["centre_clearance"], color=line.get_color(), label=label)
        speed.plot(r["t"], r["speed"], color=line.get_color())
    top.set_xlabel("x in N (m)")
    top.set_ylabel("y in N (m)")
    g = first["goal"][0]
    top.set_xlim(g[0] - 1.5, g[0] + 2.5)
    top.set_ylim(g[1] - 1.5, g[1] + 1.5)
    top.set_aspect("equal")
    top.set_title("UAV path in the UGV's frame N (pillar outline every 1 s; x: collision)")
    top.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    dist.axhline(a.margin, color="k", ls=":", lw=1, label=f"centre within {a.margin:g} m")
    dist.axhline(a.sphere_radius + a.margin, color="k", ls="--", lw=1,
                 label=f"sphere within {a.margin:g} m (centre {a.sphere_radius + a.margin:g} m)")
    dist.set_ylabel("UAV centre to pillar (m)")
    dist.set_ylim(bottom=0.0, top=max(1.5, a.sphere_radius + a.margin + 0.3))
    dist.legend(fontsize=7)
    dist.set_title("clearance and speed (a run ends at a collision)")
    speed.set_xlabel("time (s)")
    speed.set_ylabel("UAV speed in N (m/s)")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
