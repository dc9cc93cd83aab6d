"""A campaign.h5 file's trial records as one numpy structured array (docs/campaign.md)."""
import h5py
import numpy as np


def read_campaign(path):
    """Returns (records, info): records a structured array with one field per dataset of /trials
    (floats, and strings for key, seed and message), one row per trial; info a dict with the
    outcome labels (/enums/trial_outcome), the axis order and the campaign YAML."""
    with h5py.File(path, "r") as f:
        if f.attrs.get("format", b"") not in (b"conisim-campaign", "conisim-campaign"):
            raise ValueError(f"{path}: not a conisim campaign file")
        trials = f["trials"]
        names = sorted(trials.keys())
        columns = {}
        for name in names:
            data = trials[name][:]
            if data.dtype.kind == "O":
                data = np.array([x.decode() if isinstance(x, bytes) else str(x) for x in data])
            columns[name] = data
        n = len(next(iter(columns.values()))) if columns else 0
        dtype = [(name, columns[name].dtype) for name in names]
        records = np.empty(n, dtype=dtype)
        for name in names:
            records[name] = columns[name]
        decode = lambda v: v.decode() if isinstance(v, bytes) else v  # noqa: E731
        info = {
            "outcomes": [decode(x) for x in f["enums/trial_outcome"][:]],
            "axis_order": [decode(x) for x in f["header/axis_order"][:]],
            "campaign_yaml": decode(f["header/campaign_yaml"][()]),
        }
    return records, info
