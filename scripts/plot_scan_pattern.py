#!/usr/bin/python3
"""Coverage of a LiDAR scan pattern after 0.1 s and 1 s, and its elevation histogram.

Usage (Debian's python3 with python3-matplotlib and python3-numpy):
  build/conisim lidar --pattern-out pattern.csv --pattern-seconds 1
  scripts/plot_scan_pattern.py pattern.csv --out coverage.png [--real livox_mid360.csv]

Both files are in Livox's scan-mode format (time, azimuth deg, zenith deg), rows at 200 kHz;
the real file's first column may be a running index, so rows are timed by position.
"""
import argparse
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, 1] % 360.0, 90.0 - data[:, 2]


def coverage(az, el, n):
    """Fraction of the 1 x 1 deg cells in 360 x [-7, 52] deg hit by the first n rays."""
    a = np.floor(az[:n]).astype(int) % 360
    e = np.floor(el[:n] + 7.0).astype(int)
    ok = (e >= 0) & (e < 59)
    return len(np.unique(e[ok] * 360 + a[ok])) / (360.0 * 59.0)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("pattern")
    p.add_argument("--real", help="Livox scan-mode CSV to compare against")
    p.add_argument("--rate", type=float, default=200000.0, help="rays per second")
    p.add_argument("--out", default="scan_pattern.png")
    args = p.parse_args()

    series = [("synthetic", *load(args.pattern))]
    if args.real:
        series.append(("Livox file", *load(args.real)))
    windows = [0.1, 1.0]
    fig, axes = plt.subplots(len(series), 3, figsize=(15, 3.6 * len(series)), squeeze=False)
    for row, (name, az, el) in enumerate(series):
        for col, w in enumerate(windows):
            n = min(len(az), int(w * args.rate))
            ax = axes[row][col]
            if n < int(w * args.rate):
                ax.set_title(f"{name}: only {n / args.rate:.3f} s in the file")
                ax.axis("off")
                continue
            ax.scatter(az[:n], el[:n], s=0.05, c="k", alpha=0.3, rasterized=True)
            ax.set_xlim(0, 360)
            ax.set_ylim(-10, 55)
            ax.set_xlabel("azimuth (deg)")
            ax.set_ylabel("elevation (deg)")
            ax.set_title(f"{name}: {w:g} s, {n} rays, 1x1 deg coverage {100 * coverage(az, el, n):.1f} %")
            print(f"{name} {w:g} s: coverage {100 * coverage(az, el, n):.1f} %")
        ax = axes[row][2]
        n = min(len(el), int(0.1 * args.rate))
        ax.hist(el[:n], bins=np.arange(-8, 54, 2), color="tab:blue")
        ax.set_xlabel("elevation (deg)")
        ax.set_ylabel("rays in 0.1 s")
        ax.set_title(f"{name}: elevation histogram (first 0.1 s)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
