#!/usr/bin/env python3
"""Issue 27's detection experiments: tables (markdown) and the threshold trade-off figure.

    scripts/detection_report.py RESULTS_DIR [--figure FILE.png]

RESULTS_DIR holds one directory per sweep of configs/sweeps/detection_*.json, each with the
results.csv `hexmpc sweep` wrote: fto (a), hover_sets (b) and, if present,
hover_sets_recommended (b with the recommended controller settings), the ESC detector's fto_esc,
hover_sets_esc, hover_sets_esc_fto, partial_esc and false_alarms_esc, partial (c), false_alarms (d),
threshold (e). A sweep that is missing or unfinished is reported as such (its run count).
"""
import argparse
import collections
import csv
import json
import os
import statistics
import sys


def rows(d, name):
    p = os.path.join(d, name, "results.csv")
    return list(csv.DictReader(open(p))) if os.path.exists(p) else []


def ms(values):
    return "%.1f / %.1f" % (1000 * statistics.median(values), 1000 * max(values)) if values else "-"


def flag(x, key):
    return x.get(key) == "true"


def fto_table(r):
    out = ["| switch | runs | isolated correctly | delay median / max [ms] | false alarms | recovered | "
           "diverged | altitude drop median / max [m] |", "|---|---|---|---|---|---|---|---|"]
    by = collections.defaultdict(list)
    for x in r:
        by[x.get("scenario", "fto")].append(x)  # one scenario: no scenario column
    for k in sorted(by):
        v = by[k]
        d = [float(x["detection_delay"]) for x in v if x["detection_delay"]]
        drop = [float(x["after_failure_max_altitude_drop"]) for x in v]
        name = "detector" if k == "fto" else "fixed 0.3 s"
        out.append("| %s | %d | %s | %s | %s | %d | %d | %.3f / %.3f |" % (
            name, len(v), str(sum(flag(x, "detection_correct") for x in v)) if d else "-", ms(d),
            str(sum(int(x["detection_false_alarms"] or 0) for x in v)) if d else "-",
            sum(flag(x, "recovered") for x in v), sum(x["status"] == "diverged" for x in v),
            statistics.median(drop), max(drop)))
    return out


def detected(by_detector):
    """The run of the detector under test (wrench or esc) among a set's runs, beside the oracle's."""
    for name in ("wrench", "esc"):
        if name in by_detector:
            return by_detector[name]
    return None


def sets_table(r):
    tab = collections.defaultdict(dict)
    for x in r:
        f = json.loads(x["failures"])
        kind = "at once" if len(f) == 1 else "one by one, %.1f s apart" % (f[1]["time"] - f[0]["time"])
        rotors = tuple(sorted(sum((e["rotors"] for e in f), [])))
        tab[(kind, len(rotors), rotors)][x["detector"]] = x
    agg = collections.defaultdict(collections.Counter)
    delays = collections.defaultdict(list)
    for (kind, n, _), d in tab.items():
        w, o = detected(d), d.get("oracle")
        if not w or not o:
            continue
        c = agg[(kind, n)]
        c["runs"] += 1
        c["correct"] += flag(w, "detection_correct")
        c["correct_held"] += flag(w, "detection_correct") and w["status"] != "diverged"
        c["last"] += flag(w, "detection_last_correct")
        waited = float(w.get("detection_max_ambiguous_for") or 0.0)
        c["waited"] += waited > 0.0
        c["held"] += w["status"] != "diverged"
        c["rec_w"] += flag(w, "recovered")
        c["rec_o"] += flag(o, "recovered")
        c["div_w"] += w["status"] == "diverged"
        c["div_o"] += o["status"] == "diverged"
        if w["detection_delay"]:
            delays[(kind, n)].append(float(w["detection_delay"]))
    out = ["| failures | rotors | sets | isolated correctly (all / in runs that did not diverge) | "
           "last isolation correct | waited on an ambiguity | "
           "first delay median / max [ms] | recovered: detector / known at once | diverged: detector / known |",
           "|---|---|---|---|---|---|---|---|---|"]
    for k in sorted(agg, key=lambda k: (k[0] != "at once", k[0], k[1])):
        c = agg[k]
        out.append("| %s | %d | %d | %d / %d of %d | %d | %d | %s | %d / %d | %d / %d |" % (
            k[0], k[1], c["runs"], c["correct"], c["correct_held"], c["held"], c["last"], c["waited"],
            ms(delays[k]), c["rec_w"], c["rec_o"], c["div_w"], c["div_o"]))
    return out


# The paper case each set of stopped rotors is an image of (src/model/rotor_symmetry.hpp): the
# reflection across body x (rotor r -> 7 - r) first, then the rotation by k x 60 degrees.
CASE_SETS = {1: (6,), 2: (3, 6), 3: (2, 6), 4: (1, 6), 5: (2, 4, 6), 6: (1, 3, 6), 7: (1, 5, 6)}


def case_of(rotors):
    for c, cs in CASE_SETS.items():
        for refl in (False, True):
            for k in range(6):
                if tuple(sorted(((7 - r if refl else r) - 1 - k) % 6 + 1 for r in cs)) == rotors:
                    return c
    return 0


def class_table(r):
    tab = collections.defaultdict(dict)
    for x in r:
        f = json.loads(x["failures"])
        rotors = tuple(sorted(sum((e["rotors"] for e in f), [])))
        tab[(x["failures"], rotors)][x["detector"]] = x
    agg = collections.defaultdict(collections.Counter)
    for (_, rotors), d in tab.items():
        w, o = detected(d), d.get("oracle")
        if not w or not o:
            continue
        c = agg[case_of(rotors)]
        c["runs"] += 1
        c["correct"] += flag(w, "detection_correct")
        for tag, x in (("w", w), ("o", o)):
            c["rec_" + tag] += flag(x, "recovered")
            c["div_" + tag] += x["status"] == "diverged"
            c["held_" + tag] += flag(x, "held")
    out = ["| class (paper case) | runs | isolated correctly | recovered: detector / known at once | "
           "held (altitude within 0.5 m, 1 m across): detector / known | diverged: detector / known |",
           "|---|---|---|---|---|---|"]
    for k in sorted(agg):
        c = agg[k]
        out.append("| %d | %d | %d | %d / %d | %d / %d | %d / %d |" % (
            k, c["runs"], c["correct"], c["rec_w"], c["rec_o"], c["held_w"], c["held_o"], c["div_w"], c["div_o"]))
    return out


def partial_table(r):
    out = ["| threshold | efficiency | rotors | detected | efficiency estimated within 0.1 | delay median / max [ms] |",
           "|---|---|---|---|---|---|"]
    by = collections.defaultdict(list)
    for x in r:
        f = json.loads(x["failures"])[0]
        by[(float(x["threshold"]), f["efficiency"])].append(x)
    for k in sorted(by):
        v = by[k]
        d = [float(x["detection_delay"]) for x in v if x["detection_delay"]]
        out.append("| %g | %g | %d | %d | %d | %s |" % (k[0], k[1], len(v), sum(flag(x, "detected") for x in v),
                                                       sum(flag(x, "detection_correct") for x in v), ms(d)))
    return out


def false_alarm_lines(r, total):
    if not r:
        return ["(not run)"]
    st = sorted(float(x["detection_max_statistic"]) for x in r)
    worst = max(r, key=lambda x: float(x["detection_max_statistic"]))
    hours = len(r) * 20.0 / 3600.0
    return [
        "| runs (of %d) | flight hours | alarms | isolations | largest statistic | its p99 / median | margin to 5 |" % total,
        "|---|---|---|---|---|---|---|",
        "| %d | %.2f | %d | %d | %.3f | %.3f / %.3f | %.2f (x %.2f) |" % (
            len(r), hours, sum(int(x["detection_alarms"]) for x in r), sum(int(x["detection_isolations"]) for x in r),
            st[-1], st[int(0.99 * (len(st) - 1))], statistics.median(st), 5.0 - st[-1], 5.0 / st[-1]),
        "",
        "The largest healthy statistic came from a run with mass x %.3f, inertia x %.3f, a %.1f ms rotor lag "
        "and a start %.2f m from the reference" % (
            float(worst["mass_scale"]), float(worst["inertia_scale"]), 1000 * float(worst["rotor_lag"]),
            sum(float(worst["start/%d" % i]) ** 2 for i in range(3)) ** 0.5)
        + (" and the ESC's k_T x %.3f of the detector's" % (float(worst["esc_thrust_coefficient"]) / 8.54858e-06)
           if "esc_thrust_coefficient" in worst else "")
        + "."]


def threshold_table(r):
    by = collections.defaultdict(list)
    for x in r:
        by[float(x["threshold"])].append(x)
    out = ["| threshold | runs | isolated correctly | delay median / max [ms] | recovered | altitude drop max [m] |",
           "|---|---|---|---|---|---|"]
    for k in sorted(by):
        v = by[k]
        d = [float(x["detection_delay"]) for x in v if x["detection_delay"]]
        out.append("| %g | %d | %d | %s | %d | %.3f |" % (k, len(v), sum(flag(x, "detection_correct") for x in v), ms(d),
                                                        sum(flag(x, "recovered") for x in v),
                                                        max(float(x["after_failure_max_altitude_drop"]) for x in v)))
    return out, by


def figure(by, path, healthy_max):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    th = sorted(by)
    med = [1000 * statistics.median([float(x["detection_delay"]) for x in by[t] if x["detection_delay"]]) for t in th]
    top = [1000 * max(float(x["detection_delay"]) for x in by[t] if x["detection_delay"]) for t in th]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(th, med, "o-", label="median")
    ax.plot(th, top, "s--", label="max")
    ax.axhline(450, color="r", lw=1, label="FTO limit 0.45 s (switch_delay sweep)")
    ax.axhline(300, color="gray", lw=0.8, ls=":", label="Sec. 5's fixed 0.3 s")
    if healthy_max is not None:
        ax.axvline(healthy_max, color="k", lw=1, ls="-.", label="largest healthy statistic (d): %.2f" % healthy_max)
    ax.set_xlabel("detector threshold (statistic g)")
    ax.set_ylabel("detection delay [ms]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title("FTO with the wrench detector, 10 seeds per threshold")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--figure")
    a = ap.parse_args()
    d = a.results
    print("## (a) The FTO with the detector\n")
    print("\n".join(fto_table(rows(d, "fto"))))
    print("\n## (b) In-flight failures from hover\n")
    print("\n".join(sets_table(rows(d, "hover_sets"))))
    print("\nBy symmetry class (every set, at once and one by one):\n")
    print("\n".join(class_table(rows(d, "hover_sets"))))
    if rows(d, "hover_sets_recommended"):
        print("\n### (b) with the recommended controller settings\n")
        print("\n".join(sets_table(rows(d, "hover_sets_recommended"))))
        print("\nBy symmetry class:\n")
        print("\n".join(class_table(rows(d, "hover_sets_recommended"))))
    print("\n## (c) Partial losses\n")
    print("\n".join(partial_table(rows(d, "partial"))))
    print("\n## (d) False alarms\n")
    print("\n".join(false_alarm_lines(rows(d, "false_alarms"), 1800)))
    t, by = threshold_table(rows(d, "threshold"))
    print("\n## (e) Delay against threshold\n")
    print("\n".join(t))
    if any(rows(d, n) for n in ("fto_esc", "hover_sets_esc", "hover_sets_esc_fto", "partial_esc", "false_alarms_esc")):
        print("\n## The ESC detector\n")
        print("### (a) The FTO with the ESC detector\n")
        print("\n".join(fto_table(rows(d, "fto_esc"))))
        for name, what in (("hover_sets_esc", "recommended controller settings"),
                           ("hover_sets_esc_fto", "hover.json's FTO controller settings")):
            if rows(d, name):
                print("\n### (b) In-flight failures from hover, ESC detector, %s\n" % what)
                print("\n".join(sets_table(rows(d, name))))
                print("\nBy symmetry class:\n")
                print("\n".join(class_table(rows(d, name))))
        print("\n### (c) Partial losses, ESC detector\n")
        print("\n".join(partial_table(rows(d, "partial_esc"))))
        print("\n### (d) False alarms, ESC detector\n")
        print("\n".join(false_alarm_lines(rows(d, "false_alarms_esc"), 1800)))
    if a.figure and by:
        fa = rows(d, "false_alarms")
        figure(by, a.figure, max(float(x["detection_max_statistic"]) for x in fa) if fa else None)


if __name__ == "__main__":
    sys.exit(main())
