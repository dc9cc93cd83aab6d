#!/usr/bin/python3
"""Summary of coni_oa_dynamic's Table I runs against issue 21's aims, from the json tables that
scripts/joined_results.sh writes:
  coni_oa_dynamic_summary.py FIVE_PLANNERS.json PAIRED.json [--also LABEL=FIVE_PLANNERS.json ...]
Prints a markdown table per cell (the paper's CoNi-OA, every planner, coni_oa_dynamic) and the
counts: cells at or above the paper's CoNi-OA, cell-baseline pairs at or above the baseline, and
pairs that differ at Holm-adjusted p < 0.05 (exact McNemar, paired by trial)."""
import argparse
import json

ap = argparse.ArgumentParser()
ap.add_argument("five")
ap.add_argument("paired")
ap.add_argument("--also", action="append", default=[], help="LABEL=FILE: another run's coni_oa_dynamic column")
a = ap.parse_args()


def cells(path):
    return {(c["task"], c["obstacles"], c["speed"], c["planner"]): c for c in json.load(open(path))["cells"]}


def rate(c):
    return 100.0 * c["successes"] / c["trials"] if c["trials"] else float("nan")


five = cells(a.five)
paired = {(t["task"], t["obstacles"], t["speed"], t["level"]): t for t in json.load(open(a.paired))["tests"]}
also = [(s.split("=", 1)[0], cells(s.split("=", 1)[1])) for s in a.also]
ref = "coni_oa_dynamic"
base = ["coni_oa", "ego_planner", "vo", "avo"]
keys = sorted({k[:3] for k in five}, key=lambda k: (k[0], k[2] != "slow", int(k[1])))
print(json.load(open(a.five))["scoring"] + "\n")
head = ["task", "obstacles", "speed", "paper CoNi-OA"] + base + [ref] + [lab for lab, _ in also]
print("| " + " | ".join(head) + " |")
print("|" + " --- |" * len(head))
at_paper = pairs_at = 0
better, worse, below, short = [], [], [], []
for k in keys:
    d = five[k + (ref,)]
    row = [k[0], k[1], k[2], f"{five[k + ('coni_oa',)]['paper_percent']:.0f}"]
    for b in base:
        t = paired[k + (b,)]
        mark = ""
        if t["holm_p"] is not None and t["holm_p"] < 0.05:
            mark = " (+)" if t["reference_only"] > t["level_only"] else " (-)"
            (better if mark == " (+)" else worse).append(f"{k[0]} {k[1]} {k[2]} vs {b}")
        row.append(f"{rate(five[k + (b,)]):.0f}{mark}")
        pairs_at += rate(d) >= rate(five[k + (b,)])
        if rate(d) < rate(five[k + (b,)]):
            below.append(f"{k[0]} {k[1]} {k[2]} vs {b} ({rate(d):.0f} < {rate(five[k + (b,)]):.0f})")
    row.append(f"**{rate(d):.0f}** ({d['successes']}/{d['trials']})")
    for _, other in also:
        row.append(f"{rate(other[k + (ref,)]):.0f}")
    at_paper += rate(d) >= five[k + ("coni_oa",)]["paper_percent"]
    if rate(d) < five[k + ("coni_oa",)]["paper_percent"]:
        short.append(f"{k[0]} {k[1]} {k[2]} ({rate(d):.0f} < {five[k + ('coni_oa',)]['paper_percent']:.0f})")
    print("| " + " | ".join(row) + " |")
print(f"\n(+)/(-): coni_oa_dynamic better/worse than that planner at Holm-adjusted p < 0.05 (exact McNemar,"
      f" paired by trial, {len(paired)} tests).\n")
print(f"- coni_oa_dynamic at or above the paper's CoNi-OA: {at_paper} of {len(keys)} cells"
      + (f"; below: {'; '.join(short)}" if short else "") + ".")
print(f"- At or above the other planner: {pairs_at} of {len(keys) * len(base)} cell-planner pairs"
      + (f"; below: {'; '.join(below)}" if below else "") + ".")
print(f"- Significantly better: {len(better)} pairs; significantly worse: {len(worse)}"
      + (f" ({'; '.join(worse)})" if worse else "") + ".")
