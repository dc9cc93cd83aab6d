#!/usr/bin/python3
"""Cell-by-cell change between two `conisim table --format json` files of one campaign.

    scripts/table_change.py OLD.json NEW.json > change.md

For runs whose per-trial records are both at hand, `conisim table NEW.h5 --against OLD.h5` is the
paired test (exact McNemar); this script is for a run whose records are gone and only its
table remains (results/table1's earlier versions live in git). It is unpaired: the two-sided
Fisher exact test of the two 2x2 counts, with a Holm correction over the cells.
"""
import json
import math
import sys


def fisher_two_sided(a, b, c, d):
    """Two-sided Fisher exact p for [[a, b], [c, d]] (sum of tables no likelier than the observed)."""
    n1, n2, k = a + b, c + d, a + c
    def logp(x):
        return (math.lgamma(n1 + 1) - math.lgamma(x + 1) - math.lgamma(n1 - x + 1) + math.lgamma(n2 + 1) -
                math.lgamma(k - x + 1) - math.lgamma(n2 - k + x + 1) - math.lgamma(n1 + n2 + 1) +
                math.lgamma(k + 1) + math.lgamma(n1 + n2 - k + 1))
    lo, hi = max(0, k - n2), min(k, n1)
    observed = logp(a)
    total = sum(math.exp(logp(x)) for x in range(lo, hi + 1) if logp(x) <= observed + 1e-9)
    return min(1.0, total)


def main():
    old, new = (json.load(open(p)) for p in sys.argv[1:3])
    axes = new["row_axes"]
    key = lambda c: tuple(c[a] for a in axes) + (c["speed"], c["planner"])
    before = {key(c): c for c in old["cells"]}
    rows = []
    for c in new["cells"]:
        o = before.get(key(c))
        if o is None:
            continue
        p = fisher_two_sided(c["successes"], c["trials"] - c["successes"], o["successes"], o["trials"] - o["successes"])
        rows.append((c, o, p))
    # Holm: sort by p, multiply the i-th smallest by (m - i), keep monotone.
    m = len(rows)
    order = sorted(range(m), key=lambda i: rows[i][2])
    holm, running = [1.0] * m, 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * rows[i][2]))
        holm[i] = running
    print("| " + " | ".join(axes) + " | speed | planner | before | after | change (points) | Fisher p | Holm p |")
    print("|" + " --- |" * (len(axes) + 7))
    for (c, o, p), h in zip(rows, holm):
        r0 = 100.0 * o["successes"] / max(o["trials"], 1)
        r1 = 100.0 * c["successes"] / max(c["trials"], 1)
        print("| " + " | ".join(c[a] for a in axes) +
              f" | {c['speed']} | {c['planner']} | {r0:.1f} ({o['successes']}/{o['trials']}) | "
              f"{r1:.1f} ({c['successes']}/{c['trials']}) | {r1 - r0:+.1f} | {p:.3g} | {h:.3g} |")
    total0 = sum(o["successes"] for _, o, _ in rows), sum(o["trials"] for _, o, _ in rows)
    total1 = sum(c["successes"] for c, _, _ in rows), sum(c["trials"] for c, _, _ in rows)
    print(f"\nAll cells: {total0[0]}/{total0[1]} before, {total1[0]}/{total1[1]} after; "
          f"{sum(1 for _, _, p in rows if p < 0.05)} of {m} cells with Fisher p < 0.05, "
          f"{sum(1 for h in holm if h < 0.05)} after Holm's correction.")


if __name__ == "__main__":
    main()
