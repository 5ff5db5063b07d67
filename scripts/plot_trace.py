#!/usr/bin/env python3
"""Figures of one hexmpc run, like the paper's Figs. 10-23: states and thrusts against time.

    scripts/plot_trace.py TRACE.csv [--out DIR] [--summary SUMMARY.json] [--name STEM]
                          [--formats png,pdf] [--quiet]

Reads TRACE.csv (hexmpc run's trace: t, x..z, vx..vz, wx..wz, q0..q3, roll, pitch, yaw, u1..u6,
u1_cmd..u6_cmd, controller columns such as opt_error and update_us) and the summary.json beside it
(or --summary), and writes into DIR (default: the trace's directory)

    STEM_states.png/.pdf   position, velocity, ZYX Euler angles (roll and yaw unwrapped, so a roll
                           that settles at 2 pi shows as 2 pi), body rates (with the yaw-rate
                           reference of Eq. (22) when the run had one)
    STEM_inputs.png/.pdf   each rotor's applied thrust with u_min, u_max (dashed) and u_ref (dotted),
                           the commanded thrust where it was clipped, stopped rotors marked; below,
                           the optimality error ||F|| and the time per controller update

STEM defaults to the scenario's name. The titles give the failure case, the controller settings and
the run's status. A run that ended early (diverged, singular, integrator failure, interrupted) is
marked at its last sample; non-finite values are marked from their first sample (a trace holds them
only when the summary reports such an end, otherwise the figure says the trace and summary
disagree). Figure sizes are fixed: states 800 x 1000 px, inputs 900 x 1000 px at 100 dpi.
PDFs embed TrueType fonts (pdf.fonttype 42).
"""
import argparse
import math
import os
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon as pc  # noqa: E402  (re-executes with /usr/bin/python3 when matplotlib is missing)
from _plotcommon import get, np, plt, unwrap_finite  # noqa: E402
from _trace_marks import axes_top, failure_time, mark_end, mark_events, mark_nonfinite, pi_label, xlim_for, yaw_rate_reference  # noqa: E402

STATE_SIZE = (8.0, 10.0)
INPUT_SIZE = (9.0, 10.0)


def read_trace(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    if not header or header[0] != "t":
        raise SystemExit("%s: not a hexmpc trace (the header does not start with t)" % path)
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(header):
        raise SystemExit("%s: %d columns in the header, %d in the rows" % (path, len(header), data.shape[1]))
    return {name: data[:, i] for i, name in enumerate(header)}, header, data






def fmt_num(v, unit=""):
    if v is None:
        return "?"
    if isinstance(v, float):
        s = "%.4g" % v
    else:
        s = str(v)
    return s + (" " + unit if unit else "")


def describe(summary, trace_path):
    """(name, title lines, settings dict) from the summary; tolerant of a missing summary."""
    if summary is None:
        name = os.path.basename(os.path.dirname(os.path.abspath(trace_path))) or "trace"
        return name, ["%s (no summary.json: settings unknown)" % trace_path], {}
    sc = summary.get("scenario", {})
    name = sc.get("name", "run")
    fail = sc.get("failure", {})
    case = fail.get("case")
    stopped = fail.get("stopped_rotors", [])
    stopped_s = "{" + ", ".join(str(r) for r in stopped) + "}" if stopped else "none"
    head = "%s: %s, stopped rotors %s" % (name, ("case %s" % case) if case is not None else "custom rotor set",
                                          stopped_s)
    if fail.get("stopped_thrust") == "u_min":
        head += " (held at u_min)"
    ctl = sc.get("controller", {})
    air = sc.get("airframe", {})
    if ctl.get("type") == "cgmres":
        alpha = fmt_num(ctl.get("alpha"))
        sw = sc.get("controller_switch") or {}
        if isinstance(sw.get("alpha"), (int, float)) and sw.get("alpha") != ctl.get("alpha"):
            # The controller switched to grows its horizon (16) at controller_switch.alpha.
            alpha = "%s (%s after the switch at t = %s s)" % (alpha, fmt_num(sw["alpha"]), fmt_num(sw.get("time")))
        parts = ["C/GMRES, %s model" % ctl.get("model", "?"),
                 "N = %s, T_f = %s s, alpha = %s" % (ctl.get("N"), fmt_num(ctl.get("T_f")), alpha),
                 "dt = %s ms" % fmt_num(1000.0 * ctl["dt"]) if "dt" in ctl else "dt = ?",
                 "zeta = %s, kmax = %s" % (fmt_num(ctl.get("zeta")), ctl.get("kmax")),
                 "preconditioner %s, bounds %s" % (ctl.get("preconditioner"), ctl.get("bounds"))]
        w3 = get(summary, "controller", "yaw_rate_reference", "w3bar")
        if isinstance(w3, (int, float)):
            parts.append("w3bar = %.3g rad/s" % w3)
    else:
        parts = ["controller %s" % ctl.get("type", "?"), "dt = %s ms" % fmt_num(1000.0 * ctl.get("dt", math.nan))]
    parts.append("u in [%s, %s] N" % (fmt_num(air.get("u_min")), fmt_num(air.get("u_max"))))
    settings = wrap_join(parts, 115)
    status = summary.get("status", "?")
    t_end = get(summary, "ended_at", "t", default=get(summary, "final", "t"))
    st = "status %s at t = %s s" % (status, fmt_num(t_end))
    err = get(summary, "final", "position_error")
    if isinstance(err, (int, float)):
        st += ", final position error %.3g m" % err
    msg = summary.get("message", "")
    if msg:
        st += " (%s)" % (msg if len(msg) < 160 else msg[:157] + "...")
    return name, [head] + settings + textwrap.wrap(st, 115, subsequent_indent="  "), sc


def wrap_join(parts, width):
    """Joins parts with ", " into lines of at most width characters (breaking only between parts)."""
    lines, cur = [], ""
    for p in parts:
        cand = p if not cur else cur + ", " + p
        if cur and len(cand) > width:
            lines.append(cur + ",")
            cur = p
        else:
            cur = cand
    if cur:
        lines.append(cur)
    return lines


def binned(t, v, nbins):
    """Per-bin (centre, median, p99, max) of v over nbins equal-count bins of samples."""
    n = len(v)
    nbins = max(1, min(nbins, n))
    edges = np.linspace(0, n, nbins + 1).astype(int)
    tb, med, p99, mx = [], [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        seg = v[a:b]
        seg = seg[np.isfinite(seg)]
        tb.append(0.5 * (t[a] + t[b - 1]))
        if seg.size:
            med.append(np.median(seg))
            p99.append(np.percentile(seg, 99))
            mx.append(seg.max())
        else:
            med.append(np.nan)
            p99.append(np.nan)
            mx.append(np.nan)
    return np.array(tb), np.array(med), np.array(p99), np.array(mx)


def first_nonfinite_row(data):
    bad = ~np.isfinite(data).all(axis=1)
    idx = np.flatnonzero(bad)
    return int(idx[0]) if idx.size else None


def final_label(label, a):
    fin = a[np.isfinite(a)]
    return "%s (end %.3g)" % (label, fin[-1]) if fin.size else label


def state_figure(cols, data, summary, sc, title, first_bad):
    t = cols["t"]
    fig, axes = plt.subplots(5, 1, figsize=STATE_SIZE, sharex=True)
    fig.subplots_adjust(left=0.1, right=0.97, top=axes_top(title), bottom=0.05, hspace=0.12)
    c3 = ["#1f77b4", "#d62728", "#2ca02c"]
    groups = [
        ("position [m]", [("x", "x"), ("y", "y"), ("z", "z")]),
        ("velocity [m/s]", [("vx", "$\\dot x$"), ("vy", "$\\dot y$"), ("vz", "$\\dot z$")]),
        ("roll, pitch [rad]", [("roll", "roll $\\phi$ (unwrapped)"), ("pitch", "pitch $\\theta$")]),
        ("yaw [rad]", [("yaw", "yaw $\\psi$ (unwrapped)")]),
        ("body rates [rad/s]", [("wx", "$\\omega_1$"), ("wy", "$\\omega_2$"), ("wz", "$\\omega_3$")]),
    ]
    for ax, (ylabel, series) in zip(axes, groups):
        for (col, label), colour in zip(series, c3):
            if col not in cols:
                continue
            y = cols[col]
            if col in ("roll", "yaw"):
                y = unwrap_finite(y)
            ax.plot(t, y, color=colour, lw=1.0, label=final_label(label, y))
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper right", ncol=3, framealpha=0.8)
    ref = yaw_rate_reference(summary, t) if summary else None
    if ref is not None:
        axes[4].plot(t, ref, color="#2ca02c", lw=0.9, ls="--", label="$\\omega_3$ reference (22)")
        axes[4].legend(loc="upper right", ncol=4, framealpha=0.8)
    # Roll/pitch panel: ticks at multiples of pi/2 (roll may settle at +-2 pi).
    lo, hi = axes[2].get_ylim()
    if 1.5 < hi - lo < 12 * math.pi:
        step = 0.5 if hi - lo < 5 * math.pi else 1.0
        ticks = np.arange(math.ceil(lo / (step * math.pi)), math.floor(hi / (step * math.pi)) + 1) * step
        axes[2].set_yticks(ticks * math.pi)
        axes[2].set_yticklabels([pi_label(k) for k in ticks])
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(*xlim_for(t, sc))
    notes = mark_events(axes, summary) + mark_end(axes, summary, t, None)
    n = mark_nonfinite(axes, t, first_bad, summary)
    if n:
        notes.append(n)
    if notes:
        fig.text(0.1, axes_top(title) + 0.004, "; ".join(notes), va="bottom", ha="left", color="#c0392b", fontsize=8)
    fig.suptitle("\n".join(title), fontsize=8.5, x=0.01, y=0.99, ha="left", va="top")
    return fig


def rotor_panel(ax, i, t, u, cmd, bounds, u_ref, stopped, held, tf_fail):
    """Rotor i's thrust panel: applied (and clipped commanded) thrust with u_min, u_max and u_ref, or the
    note that the rotor is stopped (grey from the failure time when it stops in flight)."""
    u_min, u_max = bounds
    if u_min is not None and u_max is not None:
        pad = 0.08 * (u_max - u_min)
        ax.set_ylim(u_min - pad, u_max + pad)
    if i in stopped and tf_fail <= 0:
        ax.set_facecolor("#eeeeee")
        ax.text(0.5, 0.5, "rotor %d stopped\n(thrust %s)" % (i, "held at u_min" if held else "0"),
                transform=ax.transAxes, ha="center", va="center", fontsize=11, color="#555555")
        if u is not None:
            ax.plot(t, u, color="#777777", lw=0.8)
    elif u is not None:
        if i in stopped:
            ax.axvspan(tf_fail, max(t[-1], tf_fail), color="#dddddd", lw=0, zorder=0)
            ax.text(0.98, 0.5, "stopped from t = %.4g s\n(thrust %s)" % (tf_fail, "u_min" if held else "0"),
                    transform=ax.transAxes, ha="right", va="center", fontsize=9, color="#555555")
        if cmd is not None:
            clipped = np.isfinite(cmd) & np.isfinite(u) & (np.abs(cmd - u) > 1e-12)
            if clipped.any():
                ax.plot(t, np.where(clipped | np.roll(clipped, 1) | np.roll(clipped, -1), cmd, np.nan),
                        color="#ff7f0e", lw=0.7, label="commanded (clipped)")
        ax.plot(t, u, color="#1f77b4", lw=0.9, label="applied thrust")
        if u_min is not None:
            ax.axhline(u_min, color="k", lw=0.8, ls="--", label="$u_{min}$, $u_{max}$")
        if u_max is not None:
            ax.axhline(u_max, color="k", lw=0.8, ls="--")
        if u_ref is not None and len(u_ref) >= i:
            ax.axhline(u_ref[i - 1], color="#2ca02c", lw=0.8, ls=":", label="$u_{ref}$")
        if u_min is not None and u_max is not None:
            fin = u[np.isfinite(u)]
            lo = min(u_min - pad, fin.min() if fin.size else u_min)
            hi = max(u_max + pad, fin.max() if fin.size else u_max)
            ax.set_ylim(max(lo, u_min - 4 * (u_max - u_min)), min(hi, u_max + 4 * (u_max - u_min)))
    ax.set_title("rotor %d" % i, loc="left", pad=2)
    ax.set_ylabel("thrust [N]")


def rotor_panels(fig, gs, top, cols, summary, sc):
    """The six thrust panels (rows 0-2 of gs), with the legend of the first working rotor's; returns them."""
    t = cols["t"]
    air = sc.get("airframe", {}) if sc else {}
    bounds = (air.get("u_min"), air.get("u_max"))
    fail = sc.get("failure", {}) if sc else {}
    stopped = set(fail.get("stopped_rotors", []))
    held = fail.get("stopped_thrust") == "u_min"
    u_ref = get(sc, "cost", "input_reference") if sc else None
    tf_fail = failure_time(summary)
    if not sc:
        # No summary: a rotor whose thrust is 0 throughout counts as stopped.
        stopped = {i for i in range(1, 7) if "u%d" % i in cols and np.nanmax(np.abs(cols["u%d" % i])) == 0.0}
    axes = []
    for i in range(1, 7):
        ax = fig.add_subplot(gs[(i - 1) // 2, (i - 1) % 2], sharex=axes[0] if axes else None)
        axes.append(ax)
        rotor_panel(ax, i, t, cols.get("u%d" % i), cols.get("u%d_cmd" % i), bounds, u_ref, stopped, held, tf_fail)
        if i == min(set(range(1, 7)) - stopped, default=0):
            handles, labels = ax.get_legend_handles_labels()
            fig.legend(handles, labels, loc="lower right", bbox_to_anchor=(0.98, top + 0.012), ncol=4, fontsize=7,
                       frameon=False)
    return axes


def opt_error_panel(ax_f, t, cols, sc):
    """The optimality error ||F|| against time (log scale), with residual_limit when it comes close."""
    if "opt_error" in cols:
        f = cols["opt_error"]
        ax_f.semilogy(t, np.where(f > 0, f, np.nan), color="#8e44ad", lw=0.8)
        ax_f.set_title("optimality error $\\|F\\|$", loc="left", pad=2)
        lim = get(sc, "controller", "residual_limit") if sc else None
        if isinstance(lim, (int, float)) and np.nanmax(f, initial=0) > 0.1 * lim:
            ax_f.axhline(lim, color="#c0392b", lw=0.8, ls="--", label="residual_limit")
            ax_f.legend(loc="lower right", fontsize=7)
    else:
        ax_f.text(0.5, 0.5, "no opt_error column", transform=ax_f.transAxes, ha="center", va="center")


def update_time_panel(ax_u, t, cols, sc):
    """The time per controller update in 200 time bins (median, p99, max), its median and dt."""
    if "update_us" in cols:
        us = cols["update_us"]
        tb, b_med, b_p99, b_max = binned(t, us, 200)
        ax_u.fill_between(tb, b_med, b_max, color="#bbbbbb", lw=0, step="mid", label="bin max")
        ax_u.plot(tb, b_p99, color="#7f7f7f", lw=0.7, drawstyle="steps-mid", label="bin p99")
        ax_u.plot(tb, b_med, color="#1f77b4", lw=0.9, drawstyle="steps-mid", label="bin median")
        ax_u.set_yscale("log")
        med = np.nanmedian(us) if np.isfinite(us).any() else math.nan
        ax_u.axhline(med, color="k", lw=0.8, ls="--", label="median %.0f us" % med)
        dt = get(sc, "controller", "dt") if sc else None
        if isinstance(dt, (int, float)):
            ax_u.axhline(dt * 1e6, color="#c0392b", lw=0.8, ls=":", label="dt = %.0f us" % (dt * 1e6))
        ax_u.legend(loc="upper right", fontsize=6.5, ncol=3)
        ax_u.set_title("time per update [us], in %d time bins" % len(tb), loc="left", pad=2)
    else:
        ax_u.text(0.5, 0.5, "no update_us column", transform=ax_u.transAxes, ha="center", va="center")


def input_figure(cols, data, summary, sc, title, first_bad):
    t = cols["t"]
    fig = plt.figure(figsize=INPUT_SIZE)
    top = axes_top(title) - 0.015
    gs = fig.add_gridspec(4, 2, left=0.08, right=0.98, top=top, bottom=0.06, hspace=0.32, wspace=0.18,
                          height_ratios=[1, 1, 1, 0.9])
    axes = rotor_panels(fig, gs, top, cols, summary, sc)
    # Solver panels.
    ax_f = fig.add_subplot(gs[3, 0], sharex=axes[0])
    opt_error_panel(ax_f, t, cols, sc)
    ax_u = fig.add_subplot(gs[3, 1], sharex=axes[0])
    update_time_panel(ax_u, t, cols, sc)
    for ax in (ax_f, ax_u):
        ax.set_xlabel("t [s]")
    axes[0].set_xlim(*xlim_for(t, sc))
    all_axes = axes + [ax_f, ax_u]
    notes = mark_events(all_axes, summary) + mark_end(all_axes, summary, t, None)
    n = mark_nonfinite(all_axes, t, first_bad, summary)
    if n:
        notes.append(n)
    if notes:
        fig.text(0.08, top + 0.017, "; ".join(notes), ha="left", va="bottom", color="#c0392b", fontsize=8)
    fig.suptitle("\n".join(title), fontsize=8.5, x=0.01, y=0.99, ha="left", va="top")
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trace", help="trace.csv written by hexmpc run")
    ap.add_argument("--out", help="output directory (default: the trace's directory)")
    ap.add_argument("--summary", help="summary.json (default: the one beside the trace)")
    ap.add_argument("--name", help="file name stem (default: the scenario's name)")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    ap.add_argument("--quiet", "-q", action="store_true", help="print nothing on success")
    a = ap.parse_args(argv)
    formats = pc.parse_formats(a.formats)
    if not os.path.isfile(a.trace):
        raise SystemExit("plot_trace.py: %s: no such file" % a.trace)
    summary_path = a.summary or os.path.join(os.path.dirname(os.path.abspath(a.trace)), "summary.json")
    summary = pc.read_json(summary_path) if os.path.isfile(summary_path) else None
    if summary is None and not a.quiet:
        sys.stderr.write("plot_trace.py: warning: %s not found; titles without settings\n" % summary_path)
    cols, header, data = read_trace(a.trace)
    if data.shape[0] == 0:
        raise SystemExit("plot_trace.py: %s: no rows" % a.trace)
    name, title, sc = describe(summary, a.trace)
    stem = a.name or name
    out = a.out or os.path.dirname(os.path.abspath(a.trace))
    first_bad = first_nonfinite_row(data)
    paths = []
    paths += pc.save(state_figure(cols, data, summary, sc, title, first_bad), out, stem + "_states", formats, a.quiet)
    paths += pc.save(input_figure(cols, data, summary, sc, title, first_bad), out, stem + "_inputs", formats, a.quiet)
    return 0


if __name__ == "__main__":
    sys.exit(main())
