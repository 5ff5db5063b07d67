#!/usr/bin/env python3
"""Tables and figures of recovery envelopes, one or more settings side by side (issue 15).

    scripts/envelope_report.py LABEL=RESULTS.csv [LABEL=RESULTS.csv ...] --out DIR [--formats png]
                               [--common]

Each RESULTS.csv is a sweep's results (docs/sweeps.md) over the seven cases with random initial
attitudes and body rates (configs/sweeps/envelope*.json). Rows are paired across settings by case
and start (initial quaternion and body rates: sample k is the same start in every envelope sweep). With --common only the
(case, seed) pairs that every setting ran are counted, so the settings are compared on the same
starts.

Writes DIR/envelope_tables.md: per setting a table per case of recovered / not_recovered /
diverged (diverged includes singular and integrator failures) with the recovery rate and its 95%
Wilson score interval; and one overall row. Writes DIR/envelope_rates.png (and the other
--formats): the recovery rate per case and setting, and against the initial tilt and the initial
|w| (all cases pooled, per setting; 30-degree and 0.5 rad/s bins).
"""
import argparse
import csv
import math
import os
import textwrap
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon as pc  # noqa: E402
from _plotcommon import np, plt  # noqa: E402
from plot_sweep import initial_tilt_deg, wilson  # noqa: E402

FAILED = ("diverged", "singular", "integrator_failed")


def case_of(row):
    s = row["scenario"]
    return s[s.rfind("case"):] if "case" in s else s


def start_key(r):
    """A start: its case and initial attitude and body rates (the run's seed depends on its scenario)."""
    return (case_of(r),) + tuple(r[f"quaternion/{k}"] for k in range(4)) + tuple(r[f"body_rates/{k}"] for k in range(3))


def read(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r.get("status")]
    return {start_key(r): r for r in rows}


def body_rate_norm(r):
    w = [pc.to_float(r.get("body_rates/%d" % k)) for k in range(3)]
    return math.sqrt(sum(v * v for v in w))


def table(label, rows):
    out = ["", f"**{label}**", "",
           "| case | starts | recovered | not_recovered | diverged | recovery rate | 95% interval |",
           "|---|---|---|---|---|---|---|"]
    cases = sorted({k[0] for k in rows})
    total = [0, 0, 0, 0]
    for c in cases + ["all"]:
        g = [r for k, r in rows.items() if c == "all" or k[0] == c]
        n = len(g)
        rec = sum(r["status"] == "recovered" for r in g)
        nrec = sum(r["status"] == "not_recovered" for r in g)
        div = sum(r["status"] in FAILED for r in g)
        lo, hi = wilson(rec, n)
        name = c.replace("case", "") if c != "all" else "**all**"
        out.append(f"| {name} | {n} | {rec} | {nrec} | {div} | {100 * rec / n:.1f}% | "
                   f"[{100 * lo:.1f}%, {100 * hi:.1f}%] |")
    return out


def binned(rows, value, edges):
    x = np.array([value(r) for r in rows])
    rec = np.array([r["status"] == "recovered" for r in rows])
    rates = []
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        m = (x >= a) & ((x < b) if i < len(edges) - 2 else (x <= b))
        rates.append(rec[m].mean() if m.any() else np.nan)
    return 0.5 * (edges[:-1] + edges[1:]), np.array(rates)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="+", help="LABEL=results.csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--formats", default="png")
    ap.add_argument("--common", action="store_true", help="count only the starts every setting ran")
    args = ap.parse_args(argv)
    settings = OrderedDict()
    for item in args.results:
        label, _, path = item.partition("=")
        if not path:
            ap.error(f"expected LABEL=RESULTS.csv, got {item}")
        settings[label] = read(path)
    if args.common:
        keys = set.intersection(*(set(r) for r in settings.values()))
        settings = OrderedDict((k, {p: v[p] for p in keys}) for k, v in settings.items())
    os.makedirs(args.out, exist_ok=True)
    lines = ["Recovery envelope per setting (made by scripts/envelope_report.py). `diverged` counts every",
             "run the controller lost (status diverged or singular); 95% intervals are Wilson score intervals."]
    for label, rows in settings.items():
        lines += table(label, rows)
    with open(os.path.join(args.out, "envelope_tables.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, axes = plt.subplots(1, 3, figsize=(15, 5.4))
    # One legend for the three panels, below them: it covers no data however many settings.
    fig.subplots_adjust(left=0.05, right=0.99, top=0.86, bottom=0.24, wspace=0.22)
    cmap = plt.get_cmap("tab10")
    cases = sorted({k[0] for rows in settings.values() for k in rows})
    width = 0.8 / max(1, len(settings))
    for si, (label, rows) in enumerate(settings.items()):
        colour = cmap(si % 10)
        rates, los, his = [], [], []
        for c in cases:
            g = [r for k, r in rows.items() if k[0] == c]
            k = sum(r["status"] == "recovered" for r in g)
            lo, hi = wilson(k, len(g)) if g else (np.nan, np.nan)
            p = k / len(g) if g else np.nan
            rates.append(p), los.append(p - lo), his.append(hi - p)
        x = np.arange(len(cases)) + (si - (len(settings) - 1) / 2) * width
        axes[0].bar(x, rates, width, color=colour, label=label)
        axes[0].errorbar(x, rates, yerr=[los, his], fmt="none", ecolor="k", capsize=2, lw=0.8)
        all_rows = list(rows.values())
        c1, r1 = binned(all_rows, initial_tilt_deg, np.linspace(0, 180, 7))
        axes[1].plot(c1, r1, "o-", color=colour, label=label, lw=1.2, ms=4)
        c2, r2 = binned(all_rows, body_rate_norm, np.linspace(0, 3, 7))
        axes[2].plot(c2, r2, "o-", color=colour, label=label, lw=1.2, ms=4)
    axes[0].set_xticks(np.arange(len(cases)))
    axes[0].set_xticklabels([c.replace("case", "case ") for c in cases])
    axes[0].set_ylim(0, 1.05)
    axes[0].set_ylabel("recovery rate (95% Wilson interval)")
    axes[0].set_title("per case", loc="left")
    axes[1].set_xlabel("initial tilt (body z from vertical) [deg]")
    axes[1].set_xticks(np.linspace(0, 180, 7))
    axes[1].set_title("against the initial tilt, all cases", loc="left")
    axes[2].set_xlabel("initial |w| [rad/s]")
    axes[2].set_title("against the initial body rate, all cases", loc="left")
    for ax in axes[1:]:
        ax.set_ylim(-0.03, 1.03)
        ax.set_ylabel("recovery rate")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=8, frameon=False)
    n = {label: len(rows) for label, rows in settings.items()}
    counts = set(n.values())
    runs = (f"{counts.pop()} runs per setting" if len(counts) == 1 else
            "runs per setting: " + ", ".join(f"{k} {v}" for k, v in n.items()))
    fig.suptitle("\n".join(textwrap.wrap("Recovery envelope, 20 s runs from random starts; " + runs, 160)),
                 fontsize=9, x=0.01, ha="left")
    for fmt in args.formats.split(","):
        fig.savefig(os.path.join(args.out, f"envelope_rates.{fmt}"), dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main())
