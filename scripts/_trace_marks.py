"""Marks and scales shared by the two figures of scripts/plot_trace.py: where the run ended early, the
in-flight failure and controller switch (Sec. 5), non-finite samples, the time axis, the yaw-rate
reference of Eq. (22), the room left below the title and tick labels in multiples of pi.
"""
import sys

import _plotcommon as pc
from _plotcommon import get, np


def mark_end(axes, summary, t, t_dur):
    """Vertical marks: where the run ended early and where values became non-finite."""
    notes = []
    if summary is not None:
        status = summary.get("status", "")
        t_end = get(summary, "ended_at", "t")
        if status not in pc.OK_STATUSES and status != "" and isinstance(t_end, (int, float)):
            for ax in axes:
                ax.axvline(t_end, color="#c0392b", lw=1.0, ls="-", alpha=0.8)
            dur = get(summary, "scenario", "simulation", "duration")
            notes.append("%s at t = %.4g s" % (status, t_end) +
                         (" of %.4g s" % dur if isinstance(dur, (int, float)) else ""))
    return notes


def mark_events(axes, summary):
    """In-flight failure (Sec. 5): the failure time and the controller switch, when the summary has them."""
    ev = get(summary, "events") if summary else None
    if not isinstance(ev, dict):
        return []
    notes = []
    tf = get(ev, "failure", "time")
    if isinstance(tf, (int, float)) and tf > 0:
        rotors = get(ev, "failure", "rotors", default=[])
        for ax in axes:
            ax.axvline(tf, color="k", lw=0.9, ls="-.")
        notes.append("rotor%s %s stop%s at t = %.4g s" % ("s" if len(rotors) > 1 else "",
                                                          ", ".join(str(r) for r in rotors),
                                                          "" if len(rotors) > 1 else "s", tf))
    ts = get(ev, "controller_switch", "switched_at")
    if isinstance(ts, (int, float)):
        for ax in axes:
            ax.axvline(ts, color="#2a6fdb", lw=0.9, ls="-.")
        notes.append("controller switch at t = %.4g s" % ts)
    elif get(ev, "controller_switch") is not None:
        notes.append("no controller switch before the run ended")
    lost = get(ev, "after_failure", "lost_control")
    if lost is True:
        notes.append("lost control (%s)" % get(ev, "after_failure", "lost_control_by", default="?"))
    held = get(ev, "hold", "held")
    if held is not None:
        notes.append("position held" if held else "position not held")
    return notes


def failure_time(summary):
    tf = get(summary, "events", "failure", "time") if summary else None
    if not isinstance(tf, (int, float)):
        tf = get(summary, "scenario", "failure", "time") if summary else None
    return tf if isinstance(tf, (int, float)) and tf > 0 else 0.0


def mark_nonfinite(axes, t, first_bad, summary):
    if first_bad is None:
        return None
    tb = t[first_bad]
    for ax in axes:
        ax.axvspan(tb, max(tb, t[-1]) if t[-1] > tb else tb + 1e-9, color="#c0392b", alpha=0.12, lw=0)
        ax.axvline(tb, color="#c0392b", lw=0.8, ls=":")
    status = summary.get("status") if summary else None
    note = "non-finite values from t = %.4g s" % tb
    if status in pc.OK_STATUSES:
        note += " although the summary says %s: trace and summary disagree" % status
        sys.stderr.write("plot_trace.py: warning: %s\n" % note)
    return note


def xlim_for(t, sc):
    """[0, duration]; a run that ended before half its duration gets [0, 1.05 t_end] (the
    annotation says where it ended), so that its samples are not squeezed into a sliver."""
    dur = get(sc, "simulation", "duration")
    t_last = float(t[-1]) if len(t) else 0.0
    hi = dur if isinstance(dur, (int, float)) and dur > 0 else t_last
    if t_last < 0.5 * hi and t_last > 0:
        hi = 1.05 * t_last
    return 0.0, max(hi, t_last, 1e-3)


def yaw_rate_reference(summary, t):
    w3 = get(summary, "controller", "yaw_rate_reference", "w3bar")
    t_mid = get(summary, "controller", "yaw_rate_reference", "t_mid", default=2.0)
    if not isinstance(w3, (int, float)):
        w3 = get(summary, "scenario", "cost", "yaw_rate_reference", "w3bar")
        t_mid = get(summary, "scenario", "cost", "yaw_rate_reference", "t_mid", default=2.0)
    if not isinstance(w3, (int, float)):
        return None
    return w3 / (1.0 + np.exp(-(t - t_mid)))


def axes_top(title):
    """Top of the axes (figure fraction) below a title of len(title) lines at 8.5 pt in a 10 in figure."""
    return 0.985 - 0.0125 * len(title) - 0.02


def pi_label(k):
    """k (a multiple of 1/2) times pi as tick text."""
    if k == 0:
        return "0"
    n2 = int(round(2 * k))
    if n2 % 2:
        return "%s$\\pi$/2" % ("-" if n2 == -1 else "" if n2 == 1 else str(n2))
    n = n2 // 2
    return "$\\pi$" if n == 1 else "$-\\pi$" if n == -1 else "%d$\\pi$" % n
