#!/usr/bin/env python3
"""Tables and figure of the plant-mismatch sweeps (issue 16).

    scripts/robustness_report.py SWEEPS_DIR --out DIR [--formats png]

SWEEPS_DIR holds one output directory per sweep of configs/sweeps/, named after it:
robustness_mass_inertia, robustness_rotor_lag, robustness_mass, robustness_efficiency,
robustness_fto, gyro_saturation (with --traces all; its traces give the peak rates and the
samples the gyro clipped) and no_mismatch. A missing one is left out.

Every run is one of three outcomes:
  recovered      status recovered (the recovery rule of docs/sweeps.md);
  offset         not recovered but under control over the final window: mean drift < 1 m/s and
                 tilt < 60 deg (it hovers, off the target or tilted beyond the case's threshold);
  lost           everything else (including diverged, singular and integrator failures).
Rates carry 95% Wilson score intervals. Writes DIR/robustness_tables.md and DIR/robustness.png;
with --readme FILE also replaces the part of FILE between the lines `<!-- tables: begin -->` and
`<!-- tables: end -->` with the tables (results/robustness/README.md).
"""
import argparse
import csv
import json
import math
import os
import sys
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon as pc  # noqa: E402
from _plotcommon import np, plt  # noqa: E402
from plot_sweep import wilson  # noqa: E402

CASES = ["case%d" % k for k in range(1, 8)]
STOPPED = {1: {6}, 2: {3, 6}, 3: {2, 6}, 4: {1, 6}, 5: {2, 4, 6}, 6: {1, 3, 6}, 7: {1, 5, 6}}
CODE = {"recovered": "R", "offset": "o", "lost": "X"}
COLOURS = {"recovered": "#2ca02c", "offset": "#ffbf00", "lost": "#d62728"}


def outcome(r):
    if r["status"] == "recovered":
        return "recovered"
    drift, tilt = pc.to_float(r.get("window_mean_drift", "")), pc.to_float(r.get("window_tilt_deg", ""))
    if r["status"] in ("not_recovered", "completed") and drift < 1.0 and tilt < 60.0:
        return "offset"
    return "lost"


def read(sweeps, name):
    path = os.path.join(sweeps, name, "results.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rate_cell(k, n):
    lo, hi = wilson(k, n)
    return "%d/%d = %.1f%% [%.1f, %.1f]" % (k, n, 100.0 * k / n, 100 * lo, 100 * hi)


def fall_off(rows, key, centre):
    """Per case: the contiguous range of `key` values around `centre` that recover, and the one
    that stays under control (recovered or offset)."""
    out = OrderedDict()
    for c in CASES:
        g = sorted(((float(r[key]), outcome(r)) for r in rows if r["scenario"] == c))
        if not g:
            continue
        vals = [v for v, _ in g]
        i0 = min(range(len(vals)), key=lambda i: abs(vals[i] - centre))

        def span(ok):
            lo = hi = i0
            if not ok(g[i0][1]):
                return None
            while lo > 0 and ok(g[lo - 1][1]):
                lo -= 1
            while hi + 1 < len(g) and ok(g[hi + 1][1]):
                hi += 1
            return vals[lo], vals[hi], (vals[hi + 1] if hi + 1 < len(g) else None)
        out[c] = (span(lambda o: o == "recovered"), span(lambda o: o != "lost"), g)
    return out


def span_text(span, show):
    """A fall_off() span as text: "none" when even the centre value fails."""
    return "none" if span is None else show(span)


def grid_table(title, rows, key, fmt, centre, lines, describe_span):
    f = fall_off(rows, key, centre)
    vals = sorted({float(r[key]) for r in rows})
    lines += ["", "### " + title, "",
              "| case | " + " | ".join(fmt(v) for v in vals) + " | " + describe_span[0] + " |",
              "|---|" + "---|" * len(vals) + "---|"]
    for c, (rec, ctl, g) in f.items():
        d = dict(g)
        lines.append("| %s | %s | %s |" % (c, " | ".join(CODE[d[v]] if v in d else "" for v in vals),
                                           describe_span[1](rec, ctl)))
    return f


def mass_inertia_section(rows, ax, lines):
    """(a) mass +-10%, inertia +-20%: the table of rates per case and the bar chart of recovery rates."""
    lines += ["", "### (a) mass within +-10%, inertia within +-20% (uniform, seeded), the paper's start",
              "", "| case | runs | recovered | under control (R or o) | lost |", "|---|---|---|---|---|"]
    rates, err = [], [[], []]
    for c in CASES:
        g = [r for r in rows if r["scenario"] == c]
        k = sum(outcome(r) == "recovered" for r in g)
        u = sum(outcome(r) != "lost" for r in g)
        lines.append("| %s | %d | %s | %s | %d |" % (c, len(g), rate_cell(k, len(g)), rate_cell(u, len(g)),
                                                    len(g) - u))
        lo, hi = wilson(k, len(g))
        rates.append(k / len(g))
        err[0].append(k / len(g) - lo)
        err[1].append(hi - k / len(g))
    n = len(rows)
    k = sum(outcome(r) == "recovered" for r in rows)
    u = sum(outcome(r) != "lost" for r in rows)
    lines.append("| all | %d | %s | %s | %d |" % (n, rate_cell(k, n), rate_cell(u, n), n - u))
    x = np.arange(len(CASES))
    ax.bar(x, rates, color=COLOURS["recovered"])
    ax.errorbar(x, rates, yerr=err, fmt="none", ecolor="k", capsize=3, lw=0.8)
    ax.set_xticks(x)
    ax.set_xticklabels([c.replace("case", "") for c in CASES])
    ax.set_xlabel("case")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("recovery rate (95% Wilson)")
    ax.set_title("(a) mass +-10%, inertia +-20%, 50 vehicles per case", loc="left", fontsize=10)


def heat(ax, rows, key, title, xlabel, fmt):
    """Outcome per case (rows of the panel) and value of `key` (columns), one coloured square each."""
    vals = sorted({float(r[key]) for r in rows})
    for i, c in enumerate(CASES):
        d = {float(r[key]): outcome(r) for r in rows if r["scenario"] == c}
        for j, v in enumerate(vals):
            if v in d:
                ax.add_patch(plt.Rectangle((j - 0.45, i - 0.45), 0.9, 0.9, color=COLOURS[d[v]]))
    ax.set_xlim(-0.6, len(vals) - 0.4)
    ax.set_ylim(len(CASES) - 0.4, -0.6)
    ax.set_xticks(range(len(vals)))
    ax.set_xticklabels([fmt(v) for v in vals], rotation=60, fontsize=8)
    ax.set_yticks(range(len(CASES)))
    ax.set_yticklabels(CASES)
    ax.set_xlabel(xlabel)
    ax.set_title(title, loc="left", fontsize=10)


def rotor_lag_section(rows, ax, lines):
    """(b) rotor lag: the grid of outcomes per time constant, with the largest tau that recovers."""
    def lag(x):
        return "%g ms%s" % (1e3 * x[1], "" if x[2] is None else " (fails at %g)" % (1e3 * x[2]))

    def lag_span(rec, ctl):
        return "%s; under control to %s" % (span_text(rec, lag), span_text(ctl, lag))
    grid_table("(b) rotor time constant [ms], the paper's start", rows, "rotor_time_constant",
               lambda v: "%g" % (1e3 * v), 0.0, lines, ("largest tau recovered", lag_span))
    heat(ax, rows, "rotor_time_constant", "(b) rotor lag, the paper's start", "tau [ms]",
         lambda v: "%g" % (1e3 * v))


def mass_section(rows, ax, lines):
    """Mass error: the grid of outcomes per true mass / model mass, with the range that recovers."""
    def mass(x):
        return "%+.0f%% to %+.0f%%" % (100 * (x[0] - 1), 100 * (x[1] - 1))

    def mass_span(rec, ctl):
        return "recovered %s; under control %s" % (span_text(rec, mass), span_text(ctl, mass))
    grid_table("Mass error: true mass / model mass, the paper's start", rows, "mass_scale",
               lambda v: "%g" % v, 1.0, lines, ("contiguous range around the model's mass", mass_span))
    heat(ax, rows, "mass_scale", "mass error, the paper's start", "true mass / model mass", lambda v: "%g" % v)


EFFICIENCY_LEVELS = [0.9, 0.8, 0.7]


def efficiency_section(rows, ax, lines):
    """(c) one working rotor at 90, 80, 70%: per case and weakened rotor the outcomes (table and panel),
    then the recovery rate per level over all cases."""
    levels = EFFICIENCY_LEVELS
    lines += ["", "### (c) one working rotor at 90, 80, 70% of its commanded thrust, the paper's start", "",
              "Per case and weakened rotor: the outcome at 90 / 80 / 70%. Rows of stopped rotors are",
              "left out (their efficiency changes nothing).", "",
              "| case | nominal | " + " | ".join("rotor %d" % i for i in range(1, 7)) + " | recovered at 90% | at 80% | at 70% |",
              "|---|---|" + "---|" * 6 + "---|---|---|"]
    for ci, c in enumerate(CASES):
        k = int(c[4:])
        g = [r for r in rows if r["scenario"] == c]
        cells, per_level = [], {lv: [0, 0] for lv in levels}
        nominal = next(outcome(r) for r in g if json.loads(r["efficiency"]) == [1] * 6)
        for rotor in range(1, 7):
            if rotor in STOPPED[k]:
                cells.append("stopped")
                continue
            codes = []
            for lv in levels:
                want = [1] * 6
                want[rotor - 1] = lv
                o = next(outcome(r) for r in g if json.loads(r["efficiency"]) == want)
                codes.append(CODE[o])
                per_level[lv][0] += o == "recovered"
                per_level[lv][1] += 1
                ax.add_patch(plt.Rectangle((rotor - 1 + 0.3 * levels.index(lv) - 0.45, ci - 0.4), 0.28, 0.8,
                                           color=COLOURS[o]))
            cells.append("/".join(codes))
        lines.append("| %s | %s | %s | %s |" % (c, CODE[nominal], " | ".join(cells),
                                                " | ".join(rate_cell(*per_level[lv]) for lv in levels)))
    tot = efficiency_totals(rows)
    lines.append("| all | | " + " | " * 5 + " | " + " | ".join(rate_cell(*tot[lv]) for lv in levels) + " |")
    ax.set_xlim(-0.6, 5.6)
    ax.set_ylim(len(CASES) - 0.4, -0.6)
    ax.set_xticks(range(6))
    ax.set_xticklabels(["rotor %d" % i for i in range(1, 7)])
    ax.set_yticks(range(len(CASES)))
    ax.set_yticklabels(CASES)
    ax.set_title("(c) one rotor at 90 / 80 / 70% (left to right; blank: stopped)", loc="left", fontsize=10)


def efficiency_totals(rows):
    """Per efficiency level: [recovered, runs] over all cases' runs with one working rotor weakened."""
    tot = {lv: [0, 0] for lv in EFFICIENCY_LEVELS}
    for c in CASES:
        k = int(c[4:])
        for r in rows:
            if r["scenario"] != c:
                continue
            v = json.loads(r["efficiency"])
            weak = [i for i in range(6) if v[i] < 1]
            if weak and (weak[0] + 1) not in STOPPED[k]:
                tot[v[weak[0]]][0] += outcome(r) == "recovered"
                tot[v[weak[0]]][1] += 1
    return tot


def fto_section(rows, ax, lines):
    """(d) the FTO experiment on mismatched vehicles: recovered, held and lost per rotor lag."""
    taus = sorted({float(r["rotor_time_constant"]) for r in rows})
    lines += ["", "### (d) the Sec. 5 FTO experiment, mass +-10%, inertia +-20% (40 vehicles per lag), paper's sensor rates",
              "", "| rotor lag [ms] | recovered | held 10 s after the switch | lost control after the failure |",
              "|---|---|---|---|"]
    rr, hh = [], []
    for t in taus:
        g = [r for r in rows if float(r["rotor_time_constant"]) == t]
        k = sum(r["status"] == "recovered" for r in g)
        h = sum(r.get("held") == "true" for r in g)
        lost = sum(r.get("lost_control") == "true" for r in g)
        lines.append("| %g | %s | %s | %d |" % (1e3 * t, rate_cell(k, len(g)), rate_cell(h, len(g)), lost))
        rr.append((k / len(g),) + wilson(k, len(g)))
        hh.append(h / len(g))
    x = [1e3 * t for t in taus]
    ax.errorbar(x, [v[0] for v in rr], yerr=[[v[0] - v[1] for v in rr], [v[2] - v[0] for v in rr]],
                fmt="o-", color=COLOURS["recovered"], capsize=3, label="recovered")
    ax.plot(x, hh, "s--", color="0.3", label="held after the switch")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("rotor time constant [ms]")
    ax.set_ylabel("share of 40 vehicles")
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title("(d) FTO experiment, mismatched vehicle", loc="left", fontsize=10)


def gyro_peaks(sweeps, rows):
    """{run id: (peak true body rate, control samples with a clipped reading)} from the runs' traces
    (gyro_saturation/runs/<id>/trace.csv, when kept)."""
    peaks = {}
    runs = os.path.join(sweeps, "gyro_saturation", "runs")
    for r in rows:
        rid, sat = r["id"], float(r["gyro_range_rad_s"])
        tp = os.path.join(runs, rid, "trace.csv")
        if os.path.exists(tp):
            with open(tp, newline="") as f:
                rd = csv.reader(f)
                h = next(rd)
                iw, im = [h.index(c) for c in ("wx", "wy", "wz")], [h.index(c) for c in ("wx_meas", "wy_meas", "wz_meas")]
                peak, clipped = 0.0, 0
                for row in rd:  # samples whose reading sits at the range: clipped
                    peak = max(peak, max(abs(float(row[i])) for i in iw))
                    clipped += any(abs(float(row[i])) >= sat * (1 - 1e-12) for i in im)
                peaks[rid] = (peak, clipped)
    return peaks


def gyro_section(sweeps, rows, ax, lines):
    """Gyro saturation after the failure (Sec. 5): the table per run and the altitude drop per range."""
    peaks = gyro_peaks(sweeps, rows)
    lines += ["", "### Gyro range after the failure (configs/experiment/no.json and fto.json, the paper's sensor rates)", "",
              "| run | gyro range [deg/s] | status | largest altitude drop after the failure [m] | largest tilt after the failure [deg] | final position error [m] | peak true body rate [rad/s] | control samples with a clipped reading |",
              "|---|---|---|---|---|---|---|---|"]
    series = OrderedDict()
    for r in sorted(rows, key=lambda r: (r["scenario"], -float(r["gyro_range_rad_s"]))):
        rng = float(r["gyro_range_rad_s"])
        deg = "none" if rng > 1e6 else "%.0f" % math.degrees(rng)
        pk = peaks.get(r["id"])
        lines.append("| %s | %s | %s | %.3f | %.1f | %.3f | %s | %s |" % (
            r["scenario"], deg, r["status"], pc.to_float(r["after_failure_max_altitude_drop"]),
            pc.to_float(r["after_failure_max_tilt_deg"]), pc.to_float(r["final_position_error"]),
            "%.2f" % pk[0] if pk else "-", pk[1] if pk else "-"))
        if rng < 1e6:
            series.setdefault(r["scenario"], []).append((math.degrees(rng), pc.to_float(r["after_failure_max_altitude_drop"])))
        else:
            series.setdefault(r["scenario"] + " none", []).append((None, pc.to_float(r["after_failure_max_altitude_drop"])))
    for name, pts in series.items():
        if name.endswith(" none"):
            ax.axhline(pts[0][1], ls=":", color="0.4" if name.startswith("no") else "#1f77b4",
                       label=name.replace(" none", ", unlimited gyro"))
        else:
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color="0.4" if name == "no" else "#1f77b4",
                    label=name.upper() + ", saturating gyro")
    ax.set_xscale("log")
    ax.set_xlabel("gyro range [deg/s]")
    ax.set_ylabel("largest altitude drop after the failure [m]")
    ax.legend(fontsize=8)
    ax.set_title("gyro saturation after the failure (Sec. 5)", loc="left", fontsize=10)


def no_mismatch_section(rows, lines):
    """The NO experiment on a vehicle that is not the model: status and altitude drop per run (table only)."""
    lines += ["", "### NO on a vehicle that is not the model (configs/sweeps/no_mismatch.json)", "",
              "Status after the failure at t = 5 s, and when the run ended; `diverged`: the nominal controller's",
              "solution was lost (||F|| beyond 1e12 or a non-finite prediction) and the run stopped there.", "",
              "| rotor lag [ms] | true mass / model | gyro range [deg/s] | status | ended at t [s] | largest altitude drop after the failure [m] | final position error [m] |",
              "|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (float(r["rotor_time_constant"]), float(r["mass_scale"]),
                                         -float(r["gyro_range_rad_s"]))):
        rng = float(r["gyro_range_rad_s"])
        lines.append("| %g | %g | %s | %s | %.3f | %.3f | %.3f |" % (
            1e3 * float(r["rotor_time_constant"]), float(r["mass_scale"]),
            "none" if rng > 1e6 else "%.0f" % math.degrees(rng), r["status"], pc.to_float(r["t_end"]),
            pc.to_float(r["after_failure_max_altitude_drop"]), pc.to_float(r["final_position_error"])))


def replace_readme_block(readme, lines):
    """Replaces the part of `readme` between `<!-- tables: begin -->` and `<!-- tables: end -->` with lines."""
    if not os.path.isfile(readme):
        raise SystemExit("%s: no such file (--readme)" % readme)
    with open(readme) as f:
        text = f.read()
    begin, end = "<!-- tables: begin -->", "<!-- tables: end -->"
    if begin not in text or end not in text:
        raise SystemExit("%s: expected the lines %s and %s" % (readme, begin, end))
    head, rest = text.split(begin, 1)
    tail = rest.split(end, 1)[1]
    with open(readme, "w") as f:
        f.write(head + begin + "\n" + "\n".join(lines) + "\n" + end + tail)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweeps")
    ap.add_argument("--out", required=True)
    ap.add_argument("--formats", default="png")
    ap.add_argument("--readme", help="a Markdown file whose tables block to replace")
    args = ap.parse_args(argv)
    formats = pc.parse_formats(args.formats)
    os.makedirs(args.out, exist_ok=True)
    lines = ["Plant-mismatch sweeps (made by scripts/robustness_report.py). Outcomes: R recovered (the",
             "recovery rule), o offset (not recovered, but under control over the final window: mean drift",
             "< 1 m/s and tilt < 60 deg), X lost (everything else). 95% intervals: Wilson score."]
    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    fig.subplots_adjust(left=0.06, right=0.99, top=0.93, bottom=0.11, wspace=0.28, hspace=0.42)
    fig.suptitle("hexmpc: the recommended controller on a vehicle that is not its model (issue 16)")
    sections = [("robustness_mass_inertia", lambda rows: mass_inertia_section(rows, axes[0, 0], lines)),
                ("robustness_rotor_lag", lambda rows: rotor_lag_section(rows, axes[0, 1], lines)),
                ("robustness_mass", lambda rows: mass_section(rows, axes[0, 2], lines)),
                ("robustness_efficiency", lambda rows: efficiency_section(rows, axes[1, 0], lines)),
                ("robustness_fto", lambda rows: fto_section(rows, axes[1, 1], lines)),
                ("gyro_saturation", lambda rows: gyro_section(args.sweeps, rows, axes[1, 2], lines)),
                ("no_mismatch", lambda rows: no_mismatch_section(rows, lines))]
    for sweep, section in sections:
        rows = read(args.sweeps, sweep)
        if rows:
            section(rows)

    handles = [plt.Rectangle((0, 0), 1, 1, color=COLOURS[k]) for k in ("recovered", "offset", "lost")]
    fig.legend(handles, ["recovered", "offset (under control, off the recovery thresholds)", "lost"], fontsize=9,
               loc="lower center", ncol=3, frameon=False)
    with open(os.path.join(args.out, "robustness_tables.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    if args.readme:
        replace_readme_block(args.readme, lines)
    print("\n".join(lines))
    pc.save(fig, args.out, "robustness", formats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
