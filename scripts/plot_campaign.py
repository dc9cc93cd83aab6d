#!/usr/bin/python3
"""Plots of a campaign file (conisim campaign ... -> campaign.h5).

    scripts/plot_campaign.py CAMPAIGN.h5 [--out DIR] [--conisim PATH]

Writes three PNG files into DIR (default: the campaign file's directory):
  success_rates.png   grouped bars, one panel per (task, speed): the success rate of every planner
                      at every obstacle count with its Wilson 95 % interval, and the paper's Table I
                      value beside it as a marker;
  clearance.png       the distribution of each planner's minimum clearance per trial, one panel per
                      task, with the 0.1 m success threshold;
  compute_times.png   box plots of the per-trial median and p99 planner and NMPC (control tick) times.

The success statistics (rates, intervals, the paper's values) are not recomputed here: they come
from `conisim table CAMPAIGN.h5 --format json`, so the plot and the printed table cannot disagree.
The per-trial distributions are read from the file's /trials table. Needs Debian's python3 with
python3-matplotlib, python3-h5py and python3-numpy.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the python3 first on PATH may lack them: Debian's has them
    sys.stderr.write("plot_campaign.py: %s (use /usr/bin/python3 with python3-matplotlib, "
                     "python3-h5py, python3-numpy)\n" % e)
    sys.exit(2)


def find_conisim(given):
    if given:
        return given
    here = os.path.dirname(os.path.abspath(__file__))
    built = os.path.join(here, "..", "build", "conisim")
    if os.access(built, os.X_OK):
        return built
    on_path = shutil.which("conisim")
    if on_path:
        return on_path
    sys.stderr.write("plot_campaign.py: no conisim binary (build it, or pass --conisim PATH)\n")
    sys.exit(2)


def table_json(conisim, path):
    run = subprocess.run([conisim, "table", path, "--format", "json"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.stderr.write(run.stderr)
        sys.exit(run.returncode)
    return json.loads(run.stdout)


def trial_columns(path):
    """The per-trial columns, with each axis level as its name."""
    with h5py.File(path, "r") as f:
        if "trials" not in f or "header" not in f:
            sys.stderr.write("plot_campaign.py: %s is not a campaign file\n" % path)
            sys.exit(2)
        axes = [a.decode() if isinstance(a, bytes) else a for a in f["header/axis_order"][()]]
        cols = {k: f["trials/" + k][()] for k in f["trials"].keys() if k not in ("key", "message")}
        names = {}
        for a in axes:
            names[a] = [n.decode() if isinstance(n, bytes) else n for n in f["header/axes/" + a][()]]
        labels = [n.decode() if isinstance(n, bytes) else n for n in f["enums/trial_outcome"][()]]
    for a in axes:
        cols["level_" + a] = np.asarray(cols["level_" + a]).astype(int).ravel()
    for k in list(cols):
        cols[k] = np.asarray(cols[k]).ravel()
    return axes, names, cols, labels


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def plot_success(table, out):
    """One panel per (first row axis, speed) -- (task, speed) for Table I -- and within it one
    group of bars per value of the remaining row axes (the obstacle count)."""
    cells = table["cells"]
    rows = table.get("row_axes", [])
    panel_axis = rows[0] if len(rows) > 1 else None
    group_axes = rows[1:] if len(rows) > 1 else rows
    panel_values = ordered(c[panel_axis] for c in cells) if panel_axis else [""]
    speeds = ordered(c["speed"] for c in cells)
    groups = ordered(tuple(c[a] for a in group_axes) for c in cells)
    planners = ordered(c["planner"] for c in cells)
    fig, axs = plt.subplots(len(panel_values), len(speeds),
                            figsize=(max(5.5, 1.6 * len(groups) * len(planners) / 2) * len(speeds), 3.6 * len(panel_values)),
                            squeeze=False, sharey=True)
    width = 0.8 / max(1, len(planners))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    paper_labelled = False
    for i, pv in enumerate(panel_values):
        for j, speed in enumerate(speeds):
            ax = axs[i][j]
            for k, planner in enumerate(planners):
                xs, ys, lo, hi, paper = [], [], [], [], []
                for g, group in enumerate(groups):
                    match = [c for c in cells if c["speed"] == speed and c["planner"] == planner
                             and (panel_axis is None or c[panel_axis] == pv)
                             and tuple(c[a] for a in group_axes) == group]
                    if not match or match[0]["trials"] == 0:
                        continue
                    c = match[0]
                    rate = 100.0 * c["successes"] / c["trials"]
                    xs.append(g + (k - (len(planners) - 1) / 2) * width)
                    ys.append(rate)
                    lo.append(rate - 100.0 * c["ci_low"])
                    hi.append(100.0 * c["ci_high"] - rate)
                    paper.append(c.get("paper_percent", -1))
                colour = colours[k % len(colours)]
                ax.bar(xs, ys, width, yerr=[lo, hi], capsize=2, color=colour, alpha=0.8,
                       label=planner if (i, j) == (0, 0) else None)
                px = [x for x, p in zip(xs, paper) if p is not None and p >= 0]
                py = [p for p in paper if p is not None and p >= 0]
                if px:
                    ax.plot(px, py, "D", color="black", markersize=4, markerfacecolor="white",
                            label=None if paper_labelled else "paper (Table I)")
                    paper_labelled = True
            ax.set_xticks(range(len(groups)))
            ax.set_xticklabels(["/".join(g) for g in groups], fontsize=8)
            ax.set_ylim(0, 105)
            title = ", ".join(t for t in (pv, ("%s UGV" % speed) if speed else "") if t)
            ax.set_title(title)
            ax.set_xlabel("/".join(group_axes))
            if j == 0:
                ax.set_ylabel("success rate (%), Wilson 95 %")
            ax.grid(axis="y", alpha=0.3)
    fig.legend(loc="upper center", ncol=len(planners) + 1, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_clearance(axes, names, cols, out):
    planners = names["planner"]
    tasks = names.get("task", [""])
    fig, axs = plt.subplots(1, len(tasks), figsize=(5.5 * len(tasks), 3.6), squeeze=False, sharey=True)
    ran = cols["ran"] > 0
    for i, task in enumerate(tasks):
        ax = axs[0][i]
        data, labels = [], []
        for p, planner in enumerate(planners):
            sel = ran & (cols["level_planner"] == p)
            if "task" in names:
                sel &= cols["level_task"] == i
            v = cols["min_clearance_m"][sel]
            v = v[np.isfinite(v)]
            if v.size:
                data.append(np.clip(v, -0.5, 3.0))
                labels.append("%s\n(n=%d)" % (planner, v.size))
        if data:
            ax.violinplot(data, showmedians=True)
            ax.set_xticks(range(1, len(labels) + 1))
            ax.set_xticklabels(labels, fontsize=8)
        ax.axhline(0.1, color="red", linestyle="--", linewidth=1, label="0.1 m: collision")
        ax.set_title(task)
        ax.set_ylabel("minimum clearance per trial (m)")
        ax.grid(axis="y", alpha=0.3)
        if i == 0:
            ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_compute(names, cols, out):
    planners = names["planner"]
    ran = cols["ran"] > 0
    fig, axs = plt.subplots(2, 2, figsize=(11, 7), squeeze=False)
    panels = ((0, 0, "planner_median_ms", "planner call, median per trial"),
              (1, 0, "planner_p99_ms", "planner call, p99 per trial (replans)"),
              (0, 1, "control_median_ms", "NMPC tick, median per trial"),
              (1, 1, "control_p99_ms", "NMPC tick, p99 per trial"))
    for r, c, column, title in panels:
        ax = axs[r][c]
        data, labels = [], []
        for p, planner in enumerate(planners):
            v = cols[column][ran & (cols["level_planner"] == p)]
            v = v[np.isfinite(v) & (v > 0)]
            if v.size:
                data.append(v)
                labels.append("%s\n(n=%d)" % (planner, v.size))
        if data:
            ax.boxplot(data, showfliers=True)
            ax.set_xticks(range(1, len(labels) + 1))
            ax.set_xticklabels(labels, fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("ms")
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="campaign.h5 (or the campaign's output directory)")
    ap.add_argument("--out", help="directory for the PNG files (default: beside the campaign file)")
    ap.add_argument("--conisim", help="the conisim binary (default: build/conisim, then PATH)")
    a = ap.parse_args()
    path = a.campaign
    if os.path.isdir(path):
        path = os.path.join(path, "campaign.h5")
    if not os.path.isfile(path):
        sys.stderr.write("plot_campaign.py: %s: no such file\n" % path)
        sys.exit(2)
    out = a.out or os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    table = table_json(find_conisim(a.conisim), path)
    axes, names, cols, _ = trial_columns(path)
    if "planner" not in names:
        sys.stderr.write("plot_campaign.py: %s has no `planner` axis\n" % path)
        sys.exit(2)
    written = []
    for name, draw in (("success_rates.png", lambda f: plot_success(table, f)),
                       ("clearance.png", lambda f: plot_clearance(axes, names, cols, f)),
                       ("compute_times.png", lambda f: plot_compute(names, cols, f))):
        final = os.path.join(out, name)
        tmp = final + ".tmp.png"
        draw(tmp)
        os.replace(tmp, final)  # never a half-written figure under the final name
        written.append(final)
    print("\n".join(written))


if __name__ == "__main__":
    main()
