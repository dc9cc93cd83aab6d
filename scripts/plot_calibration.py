#!/usr/bin/python3
"""Plot a CoNi-OA calibration profile: |r|, lambda_r and lambda_t against the distance from the
UAV's collision sphere to a pillar, as the configured LiDAR and perception see it.

Usage (Debian's python3 with python3-matplotlib and python3-numpy):
  build/conisim calibrate --out profile.csv
  scripts/plot_calibration.py profile.csv --out calibration.png
"""
import argparse
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("profile")
    p.add_argument("--out", default="calibration.png")
    args = p.parse_args()
    with open(args.profile) as f:
        title = f.readline().lstrip("# ").strip()
    d = np.genfromtxt(args.profile, delimiter=",", names=True, skip_header=1)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    ax1.plot(d["distance_m"], d["r_norm"], label="|r|")
    ax1.plot(d["distance_m"], d["lambda_r"], label="lambda_r (towards the pillar)")
    ax1.plot(d["distance_m"], d["lambda_t"], label="lambda_t")
    ax1.axhline(1.0, color="grey", lw=0.5)
    ax1.axhline(0.0, color="grey", lw=0.5)
    ax1.set_ylim(-1.2, 2.2)
    ax1.set_ylabel("value")
    ax1.legend(loc="upper right")
    ax1.set_title(title, fontsize=8)
    ax2.plot(d["distance_m"], d["points"], color="k")
    ax2.set_ylabel("points in the frame")
    ax2.set_xlabel("distance from the collision sphere to the pillar surface (m)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
