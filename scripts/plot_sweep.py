#!/usr/bin/env python3
"""Figures of a hexmpc sweep (docs/sweeps.md) from its results.csv.

    scripts/plot_sweep.py RESULTS.csv [--out DIR] [--name STEM] [--x COL] [--y COL]
                          [--metric COL] [--formats png,pdf] [--quiet]

Reads RESULTS.csv and the sweep.json beside it (its parameter_columns name the swept columns; without
it, the columns between seed and status are). Writes into DIR (default: the results' directory):

    STEM_heatmap.png/.pdf  when the sweep has at least two grid axes (columns with few distinct
                           values; --x and --y choose them, default the last two axes): per cell the
                           recovery rate (share of rows with status "recovered", over any random
                           samples and scenarios in the cell; single-run cells show their status) and
                           the median of --metric (default final_position_error, log colour scale)
    STEM_recovery.png/.pdf when there is a scenario or case column: per scenario, stacked bars of
                           the statuses with the recovery rate and its 95% Wilson interval; and, when
                           the rows carry initial quaternions (a random attitude axis), the recovery
                           rate against the initial tilt (angle of the body z axis from vertical)

A sweep still running is fine: the figures say how many of the sweep's runs the file holds, and a
torn last line is dropped. Figure sizes are fixed (heatmap 1100 x 500 px, recovery 1100 x 550 px).
"""
import argparse
import math
import os
import sys
from collections import Counter, OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon as pc  # noqa: E402
from _plotcommon import np, plt  # noqa: E402

HEATMAP_SIZE = (11.0, 5.0)
RECOVERY_SIZE = (11.0, 5.5)
GROUP_COLUMNS = ("scenario", "case")
MAX_GRID_VALUES = 25
STATUS_ORDER = ["recovered", "completed", "not_recovered", "diverged", "singular", "integrator_failed",
                "interrupted", "input_error", "output_error", "error"]


def wilson(k, n, z=1.96):
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def sort_key(v):
    f = pc.to_float(v)
    return (0, f, v) if not math.isnan(f) else (1, 0.0, v)


def label_value(v):
    f = pc.to_float(v)
    if math.isnan(f):
        return v
    return "%g" % f


def tick_labels(values):
    """Axis labels: numbers as %g; long values (whole JSON objects swept as one axis) cut to a
    prefix and numbered, so that they stay distinct and readable."""
    out = []
    for k, v in enumerate(values):
        label = label_value(v)
        out.append(label if len(label) <= 16 else "%s... (#%d)" % (label[:12], k + 1))
    return out


def parameter_columns(fields, sweep):
    if sweep and isinstance(sweep.get("parameter_columns"), list):
        return [c for c in sweep["parameter_columns"] if c in fields]
    if "status" in fields:
        start = fields.index("seed") + 1 if "seed" in fields else 1
        return fields[start:fields.index("status")]
    return []


def grid_axes(rows, params):
    """Parameter columns that look like grid axes: not a group column, not a vector component of a
    random axis (name/0, name/1, ...), few distinct values."""
    out = []
    for c in params:
        if c in GROUP_COLUMNS:
            continue
        vals = {r[c] for r in rows}
        base, _, idx = c.rpartition("/")
        if base and idx.isdigit() and len(vals) > MAX_GRID_VALUES:
            continue
        if 1 < len(vals) <= MAX_GRID_VALUES:
            out.append(c)
    return out


def progress_note(rows, sweep):
    total = sweep.get("runs_in_shard", sweep.get("total_runs")) if sweep else None
    if isinstance(total, int) and total > len(rows):
        return "%d of %d runs done (sweep incomplete)" % (len(rows), total)
    return "%d runs" % len(rows)


def heatmap(rows, xcol, ycol, metric, title):
    xs = sorted({r[xcol] for r in rows}, key=sort_key)
    ys = sorted({r[ycol] for r in rows}, key=sort_key)
    rate = np.full((len(ys), len(xs)), np.nan)
    med = np.full((len(ys), len(xs)), np.nan)
    text = [["" for _ in xs] for _ in ys]
    for j, yv in enumerate(ys):
        for i, xv in enumerate(xs):
            cell = [r for r in rows if r[xcol] == xv and r[ycol] == yv]
            if not cell:
                text[j][i] = "no runs"
                continue
            k = sum(r["status"] == "recovered" for r in cell)
            rate[j, i] = k / len(cell)
            vals = np.array([pc.to_float(r.get(metric)) for r in cell])
            vals = vals[np.isfinite(vals)]
            if vals.size:
                med[j, i] = np.median(vals)
            if len(cell) == 1:
                r = cell[0]
                s = r["status"].replace("_", " ")
                if r["status"] not in ("recovered", "completed", "not_recovered"):
                    s += "\nt = %.3g s" % pc.to_float(r.get("t_end"))
                text[j][i] = s
            else:
                top = Counter(r["status"] for r in cell).most_common(2)
                text[j][i] = "%d/%d\n" % (k, len(cell)) + ", ".join("%s %d" % (s[:8], n) for s, n in top
                                                                     if s != "recovered")[:22]
    fig, axes = plt.subplots(1, 2, figsize=HEATMAP_SIZE)
    fig.subplots_adjust(left=0.08, right=0.93, top=0.83, bottom=0.13, wspace=0.35)
    cmap = plt.get_cmap("RdYlGn").copy()
    cmap.set_bad("#dddddd")
    im = axes[0].imshow(np.ma.masked_invalid(rate), cmap=cmap, vmin=0, vmax=1, origin="lower", aspect="auto")
    fig.colorbar(im, ax=axes[0], fraction=0.046, pad=0.03, label="recovery rate")
    # Narrow cells (many columns) get smaller annotations so neighbours do not overlap.
    cell_font = 7 if len(xs) <= 6 else 5
    for j in range(len(ys)):
        for i in range(len(xs)):
            label = text[j][i] if len(xs) <= 6 else text[j][i].replace("not recovered", "not\nrecovered")
            axes[0].text(i, j, label, ha="center", va="center", fontsize=cell_font,
                         color=text_colour(im, rate[j, i]))
    axes[0].set_title("recovered (status 'recovered')", loc="left")
    finite = med[np.isfinite(med)]
    cmap2 = plt.get_cmap("viridis_r").copy()
    cmap2.set_bad("#dddddd")
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 20:
        from matplotlib.colors import LogNorm
        norm = LogNorm(vmin=finite.min(), vmax=finite.max())
    else:
        norm = None
    im2 = axes[1].imshow(np.ma.masked_invalid(med), cmap=cmap2, norm=norm, origin="lower", aspect="auto")
    fig.colorbar(im2, ax=axes[1], fraction=0.046, pad=0.03, label=metric)
    for j in range(len(ys)):
        for i in range(len(xs)):
            if np.isfinite(med[j, i]):
                axes[1].text(i, j, "%.3g" % med[j, i], ha="center", va="center", fontsize=cell_font,
                             color=text_colour(im2, med[j, i]))
    axes[1].set_title("median %s" % metric, loc="left")
    for ax in axes:
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(tick_labels(xs))
        ax.set_yticks(range(len(ys)))
        ax.set_yticklabels(tick_labels(ys), rotation=90 if max(len(t) for t in tick_labels(ys)) > 8 else 0,
                           va="center")
        ax.set_xlabel(xcol)
        ax.set_ylabel(ycol)
        ax.grid(False)
    fig.suptitle("\n".join(title), fontsize=9, x=0.01, y=0.99, ha="left", va="top")
    return fig


def text_colour(im, v):
    """Black or white, whichever reads better on the cell colour of value v."""
    if not np.isfinite(v):
        return "black"
    r, g, b, _ = im.cmap(im.norm(v))
    return "white" if 0.299 * r + 0.587 * g + 0.114 * b < 0.45 else "black"


def initial_tilt_deg(r):
    q = [pc.to_float(r.get("quaternion/%d" % k)) for k in range(4)]
    if any(math.isnan(v) for v in q):
        return math.nan
    n = math.sqrt(sum(v * v for v in q)) or 1.0
    q = [v / n for v in q]
    c = 1.0 - 2.0 * (q[1] ** 2 + q[2] ** 2)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def recovery_figure(rows, group, title):
    groups = OrderedDict()
    for g in sorted({r[group] for r in rows}, key=sort_key):
        groups[g] = [r for r in rows if r[group] == g]
    statuses = [s for s in STATUS_ORDER if any(r["status"] == s for r in rows)]
    statuses += sorted({r["status"] for r in rows} - set(statuses))
    has_tilt = all("quaternion/%d" % k in rows[0] for k in range(4))
    fig, axes = plt.subplots(1, 2 if has_tilt else 1, figsize=RECOVERY_SIZE, squeeze=False)
    axes = axes[0]
    fig.subplots_adjust(left=0.07, right=0.98, top=0.84, bottom=0.12, wspace=0.22)
    ax = axes[0]
    x = np.arange(len(groups))
    bottom = np.zeros(len(groups))
    for s in statuses:
        share = np.array([sum(r["status"] == s for r in g) / len(g) for g in groups.values()])
        ax.bar(x, share, 0.7, bottom=bottom, color=pc.status_colour(s), label=s, edgecolor="white", lw=0.5)
        bottom += share
    for i, g in enumerate(groups.values()):
        k = sum(r["status"] == "recovered" for r in g)
        lo, hi = wilson(k, len(g))
        p = k / len(g)
        ax.errorbar([i], [p], yerr=[[p - lo], [hi - p]], color="k", capsize=3, lw=1, fmt="_", ms=12)
        ax.text(i, 1.02, "%.0f%%\n%d/%d" % (100 * p, k, len(g)), ha="center", va="bottom", fontsize=7.5)
    ax.set_xticks(x)
    ax.set_xticklabels(list(groups.keys()))
    ax.set_ylim(0, 1.16)
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_ylabel("share of runs")
    ax.set_title("status per %s; black: recovery rate with 95%% Wilson interval" % group, loc="left")
    ax.legend(loc="lower left", fontsize=7, ncol=min(3, len(statuses)), framealpha=0.9)
    ax.grid(axis="x", visible=False)
    if has_tilt:
        ax2 = axes[1]
        edges = np.linspace(0, 180, 7)
        centres = 0.5 * (edges[:-1] + edges[1:])
        cmap = plt.get_cmap("tab10")
        for gi, (name, g) in enumerate(groups.items()):
            tilt = np.array([initial_tilt_deg(r) for r in g])
            rec = np.array([r["status"] == "recovered" for r in g])
            rates, ns = [], []
            for a, b in zip(edges[:-1], edges[1:]):
                m = (tilt >= a) & (tilt < b) if b < 180 else (tilt >= a) & (tilt <= b)
                ns.append(int(m.sum()))
                rates.append(rec[m].mean() if m.any() else np.nan)
            ax2.plot(centres, rates, "o-", color=cmap(gi % 10), lw=1.2, ms=4, label=str(name))
        ax2.set_xticks(edges)
        ax2.set_xlim(0, 180)
        ax2.set_ylim(-0.03, 1.03)
        ax2.set_xlabel("initial tilt (body z axis from vertical) [deg], 30 degree bins")
        ax2.set_ylabel("recovery rate")
        ax2.set_title("recovery rate against the initial tilt", loc="left")
        ax2.legend(loc="lower left", fontsize=7, ncol=2)
    fig.suptitle("\n".join(title), fontsize=9, x=0.01, y=0.99, ha="left", va="top")
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results.csv written by hexmpc sweep (or merge)")
    ap.add_argument("--out", help="output directory (default: the results' directory)")
    ap.add_argument("--name", help="file name stem (default: the sweep's name)")
    ap.add_argument("--x", help="heat map x axis column (default: the last grid axis)")
    ap.add_argument("--y", help="heat map y axis column (default: the grid axis before it)")
    ap.add_argument("--metric", default="final_position_error", help="heat map's second panel (default %(default)s)")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    ap.add_argument("--quiet", "-q", action="store_true")
    a = ap.parse_args(argv)
    formats = pc.parse_formats(a.formats)
    if not os.path.isfile(a.results):
        raise SystemExit("plot_sweep.py: %s: no such file" % a.results)
    d = os.path.dirname(os.path.abspath(a.results))
    sweep_path = os.path.join(d, "sweep.json")
    sweep = pc.read_json(sweep_path) if os.path.isfile(sweep_path) else None
    fields, rows = pc.read_csv_rows(a.results)
    if "status" not in fields:
        raise SystemExit("plot_sweep.py: %s: no status column; not a hexmpc sweep results file" % a.results)
    if not rows:
        raise SystemExit("plot_sweep.py: %s: no rows yet" % a.results)
    name = a.name or (sweep or {}).get("sweep") or os.path.basename(d) or "sweep"
    out = a.out or d
    params = parameter_columns(fields, sweep)
    axes = grid_axes(rows, params)
    group = next((g for g in GROUP_COLUMNS if g in fields and len({r[g] for r in rows}) >= 1 and g in params), None)
    note = progress_note(rows, sweep)
    wrote = False
    if a.x or a.y or len(axes) >= 2:
        xcol = a.x or axes[-1]
        ycol = a.y or next(c for c in reversed(axes) if c != xcol)
        for c in (xcol, ycol):
            if c not in fields:
                raise SystemExit("plot_sweep.py: no column %r (columns: %s)" % (c, ", ".join(params)))
        k = sum(r["status"] == "recovered" for r in rows)
        title = ["sweep %s: %s against %s" % (name, ycol, xcol),
                 "%s; %d recovered; statuses: %s" % (note, k, ", ".join(
                     "%s %d" % (s, n) for s, n in Counter(r["status"] for r in rows).most_common()))]
        others = [c for c in axes if c not in (xcol, ycol)]
        if others or group or len(rows) > len({(r[xcol], r[ycol]) for r in rows}):
            title.append("each cell pools %s" % (", ".join(others + ([group] if group else [])) or "repeated or random runs"))
        pc.save(heatmap(rows, xcol, ycol, a.metric, title), out, name + "_heatmap", formats, a.quiet)
        wrote = True
    if group:
        k = sum(r["status"] == "recovered" for r in rows)
        title = ["sweep %s: recovery per %s" % (name, group),
                 "%s; %d of %d recovered overall" % (note, k, len(rows))]
        if sweep and sweep.get("spec_file"):
            title[0] += " (%s)" % sweep["spec_file"]
        pc.save(recovery_figure(rows, group, title), out, name + "_recovery", formats, a.quiet)
        wrote = True
    if not wrote:
        raise SystemExit("plot_sweep.py: %s: neither two grid axes nor a scenario/case column to plot "
                         "(parameter columns: %s)" % (a.results, ", ".join(params) or "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
