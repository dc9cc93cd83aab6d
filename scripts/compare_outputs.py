#!/usr/bin/python3
"""Bit-for-bit comparison of two conisim output files: did a change alter any result?

Usage: /usr/bin/python3 scripts/compare_outputs.py A.h5 B.h5

Both files must be of one kind:
- campaign.h5 (`conisim campaign`, `merge`): every /trials column both hold, rows matched by
  trial index;
- a run file (`conisim run --out`): every time series, the stored LiDAR frames, /metrics/values
  and the outcome attributes.
Floating-point values are compared through their 64-bit patterns (NaN == NaN, -0.0 != 0.0).
Wall-clock quantities differ between any two runs and are skipped: wall_time_s, the *_ms compute
times, the compute_time_s channels, start/end times, host and commit attributes.
Exit status 0: identical; 1: a difference (each one is listed); 2: unusable input.
"""
import sys

import h5py
import numpy as np


def wall_clock(name):
    leaf = name.rsplit("/", 1)[-1]
    # planner_late: plans slower than a wall-clock budget (0 without one).
    return leaf in ("wall_time_s", "compute_time_s", "real_time_factor", "planner_late") or leaf.endswith("_ms")


def bits(v):
    v = np.asarray(v)
    return v.astype(np.float64).view(np.uint64) if v.dtype.kind == "f" else v


def differs(x, y):
    x, y = bits(x), bits(y)
    return x.shape != y.shape or not np.array_equal(x, y)


def campaign_columns(f):
    cols = {name: f["trials"][name][()] for name in f["trials"]}
    order = np.argsort(cols["index"], kind="stable")
    return {name: v[order] for name, v in cols.items()}


def run_datasets(f):
    out = {}
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and not name.startswith("config/"):
            out[name] = obj[()]
    f.visititems(visit)
    if "metrics/values" in out:  # one value per name in the columns attribute
        names = f["metrics/values"].attrs["columns"]
        names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
        values = out.pop("metrics/values").reshape(-1)
        out.update({"metrics/" + n: values[i] for i, n in enumerate(names)})
    for key in ("outcome", "outcome_message", "outcome_time_s", "sim_time_s", "seed", "controller_failures",
                "min_clearance_m", "min_clearance_time_s", "lidar_frames"):
        if key in f.attrs:
            out["@" + key] = np.asarray(f.attrs[key])
    return out


def load(path):
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"{path}: {e}", file=sys.stderr)
        sys.exit(2)
    if "trials" in f:
        return "campaign", campaign_columns(f)
    if f.attrs.get("format") in ("conisim-run", b"conisim-run"):
        return "run", run_datasets(f)
    print(f"{path}: neither a campaign.h5 nor a conisim run file", file=sys.stderr)
    sys.exit(2)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    (ka, a), (kb, b) = load(argv[1]), load(argv[2])
    if ka != kb:
        print(f"different kinds of file: {ka} and {kb}", file=sys.stderr)
        return 2
    if ka == "campaign" and differs(a["index"], b["index"]):
        print(f"different trials: {len(a['index'])} vs {len(b['index'])} rows")
        return 1
    compared, different = [], []
    for name in sorted(set(a) & set(b)):
        if wall_clock(name):
            continue
        compared.append(name)
        if differs(a[name], b[name]):
            where = ""
            if ka == "campaign" and np.shape(a[name]) == np.shape(b[name]):
                where = f" (trial indices {[int(a['index'][i]) for i in np.nonzero(bits(a[name]) != bits(b[name]))[0][:10]]})"
            different.append(name + where)
    only = sorted(n for n in set(a) ^ set(b) if not wall_clock(n))
    print(f"{ka} files, {len(compared)} datasets compared bit for bit" +
          (f", {len(a['index'])} trials" if ka == "campaign" else ""))
    if only:
        print(f"in one file only (not compared): {', '.join(only)}")
    for d in different:
        print(f"differs: {d}")
    print("identical" if not different else f"{len(different)} differ")
    return 1 if different else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
