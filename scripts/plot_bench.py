#!/usr/bin/env python3
"""Figure of `hexmpc bench`: time per C/GMRES update, quaternion against Euler model, per case.

    scripts/plot_bench.py BENCH [--out DIR] [--name STEM] [--formats png,pdf] [--quiet]

BENCH is bench.json, bench.csv or the directory holding them (bench.json is preferred: it has the
quantiles of the per-update times, "quantiles_us"; bench.csv and older bench.json files have only the
median, mean, p99 and max). Writes DIR/STEM.png/.pdf (default DIR: BENCH's directory, STEM: bench):

    left   per case and model, the distribution of the time per update on a log scale: box from
           the 25th to the 75th percentile, whiskers from the 5th to the 95th, a line at the median,
           a dot at the 99th percentile and a cross at the maximum (median, p99 and max only when
           the quantiles are missing); the sample period dt and the paper's times (Sec. 4.2: within
           0.20 ms for the quaternion model, about 0.25 ms for the Euler model, on an i5-5350U)
    right  the ratio of the medians, quaternion / Euler, measured in the same interleaved run,
           with the paper's 0.20 / 0.25 = 0.8 for reference; runs that did not all recover are
           marked, since a run that ends early times fewer (and different) updates

Figure size fixed: 1100 x 500 px.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon as pc  # noqa: E402
from _plotcommon import np, plt  # noqa: E402

SIZE = (11.0, 5.0)
PAPER_US = {"quaternion": 200.0, "euler": 250.0}
COLOURS = {"quaternion": "#1f77b4", "euler": "#ff7f0e"}
ENDED_NORMALLY = ("recovered", "not_recovered", "completed")  # ran to the end (timed every update)


def load(path):
    """(rows, settings, software) from bench.json, bench.csv or their directory."""
    if os.path.isdir(path):
        j = os.path.join(path, "bench.json")
        path = j if os.path.isfile(j) else os.path.join(path, "bench.csv")
    if not os.path.isfile(path):
        raise SystemExit("plot_bench.py: %s: no such file" % path)
    if path.endswith(".json"):
        d = pc.read_json(path)
        return d.get("results", []), d.get("settings", {}), d.get("software", {}), path
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append({"scenario": r["scenario"], "model": r["model"], "runs": int(r["runs"]),
                         "statuses": r["statuses"].split("|"), "updates_timed": int(r["updates"]),
                         "median_us": float(r["median_us"]), "mean_us": float(r["mean_us"]),
                         "p99_us": float(r["p99_us"]), "max_us": float(r["max_us"]),
                         "ratio_quaternion_over_euler_median": pc.to_float(r["ratio_quaternion_over_euler_median"])})
    return rows, {}, {}, path


def quantile(row, p):
    q = row.get("quantiles_us")
    if not q:
        return None
    return float(np.interp(p, q["p"], q["us"]))


def parse_args(argv):
    """The command line (BENCH, --out, --name, --formats, --quiet)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench", help="bench.json, bench.csv or their directory")
    ap.add_argument("--out", help="output directory (default: the bench file's directory)")
    ap.add_argument("--name", default="bench", help="file name stem (default %(default)s)")
    ap.add_argument("--formats", default="png,pdf")
    ap.add_argument("--quiet", "-q", action="store_true")
    return ap.parse_args(argv)


def in_order(rows, key):
    """The distinct values of row[key] in the order they first appear."""
    seen = []
    for r in rows:
        if r[key] not in seen:
            seen.append(r[key])
    return seen


def ended_normally(r):
    """Whether every run of a bench row ran to the end (and so timed every update)."""
    return all(s in ENDED_NORMALLY for s in r.get("statuses", []))


def draw_update_times(ax, r, x, width, col, ok):
    """One case and model on the left panel: box p25-p75 with whiskers p5-p95 and a dot at p99 (or a
    bar from the median to p99 without quantiles), the median line, the max cross, statuses if not ok."""
    if "quantiles_us" in r:
        q25, q75 = quantile(r, 0.25), quantile(r, 0.75)
        q01, q99 = quantile(r, 0.05), quantile(r, 0.95)
        ax.add_patch(plt.Rectangle((x - 0.4 * width, q25), 0.8 * width, q75 - q25, fc=col,
                                   alpha=0.35 if ok else 0.12, ec=col, hatch=None if ok else "///"))
        ax.plot([x, x], [q01, q25], color=col, lw=0.9)
        ax.plot([x, x], [q75, q99], color=col, lw=0.9)
        ax.plot([x - 0.25 * width, x + 0.25 * width], [q01, q01], color=col, lw=0.9)
        ax.plot([x - 0.25 * width, x + 0.25 * width], [q99, q99], color=col, lw=0.9)
        ax.plot([x], [quantile(r, 0.99)], "o", color=col, ms=3)
    else:
        ax.plot([x, x], [r["median_us"], r["p99_us"]], color=col, lw=4, alpha=0.35 if ok else 0.15,
                solid_capstyle="butt")
        ax.plot([x - 0.3 * width, x + 0.3 * width], [r["p99_us"]] * 2, color=col, lw=1)
    ax.plot([x - 0.4 * width, x + 0.4 * width], [r["median_us"]] * 2, color="k", lw=1.4)
    ax.plot([x], [r["max_us"]], "x", color=col, ms=4)
    if not ok:
        ax.text(x, r["max_us"] * 1.3, "|".join(r.get("statuses", [])), ha="center",
                va="bottom", fontsize=6, color="#c0392b", rotation=90)


def update_time_panel(ax, rows, by, cases, models):
    """Left panel: the distribution of the time per update per case and model, log scale, with dt
    and the paper's times."""
    width = 0.8 / max(1, len(models))
    have_q = any("quantiles_us" in r for r in rows)
    for mi, m in enumerate(models):
        for ci, c in enumerate(cases):
            r = by.get((c, m))
            if r is None:
                continue
            x = ci - 0.4 + width * (mi + 0.5)
            draw_update_times(ax, r, x, width, COLOURS.get(m, "#555555"), ended_normally(r))
    for m in models:
        ax.plot([], [], "s", color=COLOURS.get(m, "#555555"), alpha=0.5, ms=8, label=m)
    ax.plot([], [], "-", color="k", lw=1.4, label="median")
    ax.plot([], [], "x", color="#555555", label="max")
    if have_q:
        ax.plot([], [], "o", color="#555555", ms=3, label="p99")
    dt_us = 1e6 * float(rows[0].get("dt", 0.001)) if rows[0].get("dt") else 1000.0
    ax.axhline(dt_us, color="#c0392b", ls=":", lw=1, label="dt = %.0f us" % dt_us)
    for m, us in PAPER_US.items():
        if m in models:
            ax.axhline(us, color=COLOURS[m], ls="--", lw=0.8, label="paper, %s: %.0f us" % (m, us))
    ax.set_yscale("log")
    ax.set_xticks(range(len(cases)))
    ax.set_xticklabels(cases)
    ax.set_xlim(-0.6, len(cases) - 0.4)
    ax.set_ylabel("time per update [us]")
    ax.set_title(("box p25-p75, whiskers p5-p95" if have_q else "bar median-p99 (no quantiles in the file)"),
                 loc="left")
    ax.legend(loc="upper left", fontsize=7, ncol=4, framealpha=0.9)
    ax.grid(axis="x", visible=False)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 6)


def ratio_panel(ax2, by, cases, models):
    """Right panel: median quaternion / median Euler per case against the paper's 0.8; * marks a case
    with a run that ended early."""
    ratios = [pc.to_float(by[(c, models[0])].get("ratio_quaternion_over_euler_median")) if (c, models[0]) in by
              else math.nan for c in cases]
    okcase = [all(ended_normally(by[(c, m)]) for m in models if (c, m) in by) for c in cases]
    x = np.arange(len(cases))
    ax2.bar(x, ratios, 0.6, color=["#2a9d3f" if r < 1 else "#c0392b" for r in np.nan_to_num(ratios, nan=1)],
            alpha=0.75, hatch=None)
    for i, (r, ok) in enumerate(zip(ratios, okcase)):
        if np.isfinite(r):
            ax2.text(i, r + 0.01, "%.2f%s" % (r, "" if ok else "*"), ha="center", va="bottom", fontsize=7.5)
    ax2.axhline(1.0, color="k", lw=0.8)
    ax2.axhline(0.8, color="#555555", ls="--", lw=0.8, label="paper 0.20/0.25 = 0.8")
    ax2.set_xticks(x)
    ax2.set_xticklabels(cases, rotation=0, fontsize=7.5)
    fin = [r for r in ratios if np.isfinite(r)]
    ax2.set_ylim(0, max(1.25, max(fin) * 1.15 if fin else 1.25))
    ax2.set_title("median quaternion / median Euler", loc="left")
    if not all(okcase):
        ax2.set_xlabel("* a run of this case ended early (see its status on the left)", fontsize=7)
    ax2.legend(loc="lower right", fontsize=7)
    ax2.grid(axis="x", visible=False)


def title_lines(settings, software, path):
    """The figure's title: what was timed, the bench settings and machine, the caveat on the paper's times."""
    n = settings.get("repeat")
    return ["hexmpc bench: time per C/GMRES update (steady clock, update() only, plant excluded), "
            "quaternion vs Euler attitude model",
            "%s; %s" % (("%s runs per case and model, interleaved, %s s each, first %s updates discarded" %
                         (n, settings.get("duration"), settings.get("warmup"))) if n else os.path.basename(path),
                        ", ".join(v for v in (software.get("cpu_model"), software.get("compiler"),
                                              software.get("build_type")) if v) or "machine unknown"),
            "the paper's times are from an Intel i5-5350U (AutoGenU code); only the ratio compares across machines"]


def main(argv=None):
    a = parse_args(argv)
    formats = pc.parse_formats(a.formats)
    rows, settings, software, path = load(a.bench)
    if not rows:
        raise SystemExit("plot_bench.py: %s: no results" % path)
    cases = in_order(rows, "scenario")
    models = in_order(rows, "model")
    by = {(r["scenario"], r["model"]): r for r in rows}

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=SIZE, gridspec_kw={"width_ratios": [2.2, 1]})
    fig.subplots_adjust(left=0.07, right=0.98, top=0.8, bottom=0.12, wspace=0.2)
    update_time_panel(ax, rows, by, cases, models)
    ratio_panel(ax2, by, cases, models)
    fig.suptitle("\n".join(title_lines(settings, software, path)), fontsize=8.5, x=0.01, y=0.99, ha="left", va="top")
    out = a.out or os.path.dirname(os.path.abspath(path))
    pc.save(fig, out, a.name, formats, a.quiet)
    return 0


if __name__ == "__main__":
    sys.exit(main())
