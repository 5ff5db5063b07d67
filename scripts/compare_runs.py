#!/usr/bin/env python3
"""How far two sets of runs of the same scenarios are apart (issue 16: the effect of a plant option).

    scripts/compare_runs.py A_DIR B_DIR [--exact]

A_DIR and B_DIR hold one `hexmpc run --out` directory per scenario, under the same names. For each
name: the rows of both traces, the largest distance between the positions (x, y, z) at the same
row, and both statuses. With --exact: whether the traces are identical but for the update_us
column, and the summaries but for timing, software and the plant block.
"""
import argparse
import csv
import json
import math
import os
import sys


def trace(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = {i for i, c in enumerate(rows[0]) if c == "update_us"}
    return rows[0], [[c for i, c in enumerate(r) if i not in drop] for r in rows]


def summary(path):
    with open(path) as f:
        s = json.load(f)
    for k in ("timing", "software", "plant"):
        s.pop(k, None)
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--exact", action="store_true")
    args = ap.parse_args(argv)
    print("| run | rows A / B | largest position difference [m] | status A / B |" if not args.exact else
          "| run | trace | summary |")
    print("|---|---|---|---|" if not args.exact else "|---|---|---|")
    worst = 0
    for name in sorted(os.listdir(args.a)):
        da, db = os.path.join(args.a, name), os.path.join(args.b, name)
        if not os.path.exists(os.path.join(db, "summary.json")):
            continue
        sa, sb = summary(os.path.join(da, "summary.json")), summary(os.path.join(db, "summary.json"))
        ha, ta = trace(os.path.join(da, "trace.csv"))
        hb, tb = trace(os.path.join(db, "trace.csv"))
        if args.exact:
            same_t, same_s = ta == tb, sa == sb
            worst |= not (same_t and same_s)
            print("| %s | %s | %s |" % (name, "identical" if same_t else "differs", "identical" if same_s else
                                         "differs: " + ", ".join(sorted(k for k in set(sa) | set(sb) if sa.get(k) != sb.get(k)))))
            continue
        ia, ib = [ha.index(c) for c in ("x", "y", "z")], [hb.index(c) for c in ("x", "y", "z")]
        d = 0.0
        for ra, rb in zip(ta[1:], tb[1:]):
            d = max(d, math.sqrt(sum((float(ra[i]) - float(rb[j])) ** 2 for i, j in zip(ia, ib))))
        print("| %s | %d / %d | %.3g | %s / %s |" % (name, len(ta) - 1, len(tb) - 1, d, sa.get("status"), sb.get("status")))
    return worst


if __name__ == "__main__":
    sys.exit(main())
