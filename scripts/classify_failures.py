#!/usr/bin/env python3
"""Classify the failed runs of an envelope sweep by cause (issue 15).

Every row of RESULTS (a sweep's results.csv) whose status is not `recovered` is run again, alone,
with its trace and the prediction diagnostics on (/controller/prediction_diagnostics), from the
scenario file SCENARIOS/<scenario>.json and the row's initial quaternion and body rates. Its trace
is then read for the causes issue 15 names, and deleted unless --keep-traces is given:

  startup         it diverged within the first --startup-window seconds (the Newton start-up of
                  (17) and the first continuation updates);
  dummy_crossing  a working rotor's dummy input u' of (19) became negative (the mirror branch of
                  the dummy formulation, where H_uu < 0) before the failure; dummy bounds only;
  quaternion_norm the predicted |q| of (12a) passed --q-norm-limit (1.2) along the horizon in the
                  --window seconds before the failure (forward Euler at a high yaw rate);
  pinned          a working rotor's command sat on a bound (within --pin-tolerance N) for at least
                  80% of the --window seconds before the failure;
  horizon_growing it failed while T(t) of (16) was below 63% of T_f (t < 1/alpha);
  reference_fails the converged reference (--reference, a results.csv of the converged method on
                  the same starts) did not recover this start either: the OCP, not the solver.

A run may carry several flags; its primary cause is the first that applies in the order
reference_fails, startup, dummy_crossing, quaternion_norm, pinned, horizon_growing, other. The table per case is
written to OUT/classes.csv (one row per failed run with all flags and figures) and printed as
Markdown; OUT/summary.md holds the counts.

  scripts/classify_failures.py RESULTS --scenarios DIR --bin build/hexmpc --out OUT
      [--reference converged/results.csv] [--jobs 2] [--keep-traces ID ...]

Runs already in OUT/classes.csv are not run again (a --reference added later only re-flags them).
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
from collections import Counter, defaultdict

CAUSES = ["reference_fails", "startup", "dummy_crossing", "quaternion_norm", "pinned", "horizon_growing", "other"]


def to_float(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def flag(o, args):
    """The flags and the primary cause of one run's figures (fresh or read back from classes.csv)."""
    t_fail, t_ref = to_float(o["t_fail"]), to_float(o["t_ref"])
    cross = to_float(o["first_dummy_crossing_t"])
    flags = {
        "reference_fails": o["id"] in args.reference_failures,
        "startup": t_fail <= args.startup_window,
        "dummy_crossing": cross <= t_ref,
        "quaternion_norm": to_float(o["pred_q_norm_max_window"]) > args.q_norm_limit,
        "pinned": to_float(o["pinned_share"]) >= 0.8,
        "horizon_growing": t_ref < 1.0 / to_float(o["alpha"]),
    }
    for k, v in flags.items():
        o[f"flag_{k}"] = int(bool(v))
    o["primary"] = next((c for c in CAUSES[:-1] if flags[c]), "other")
    return o


def run_one(args, row):
    run_dir = os.path.join(args.out, "runs", row["id"])
    scenario = os.path.join(args.scenarios, row["scenario"] + ".json")
    q = ",".join(row[f"quaternion/{i}"] for i in range(4))
    w = ",".join(row[f"body_rates/{i}"] for i in range(3))
    cmd = [args.bin, "run", scenario, "--out", run_dir, "-q",
           "--set", f"/initial_state/quaternion=[{q}]", "--set", f"/initial_state/angular_velocity=[{w}]",
           "--set", "/controller/prediction_diagnostics=true", "--set", "/output/trace=true"]
    subprocess.run(cmd, capture_output=True, check=False)
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    figures = flag(analyse(args, row, summary, os.path.join(run_dir, "trace.csv")), args)
    if row["id"] not in args.keep_traces:
        shutil.rmtree(run_dir, ignore_errors=True)
    return figures


def analyse(args, row, summary, trace_path):
    with open(trace_path) as f:
        reader = csv.DictReader(f)
        cols = reader.fieldnames
        rows = list(reader)
    ctl = summary["scenario"]["controller"] if "scenario" in summary else {}
    bounds = ctl.get("bounds", "dummy")
    alpha = float(ctl.get("alpha", 0.5))
    u_min = float(summary["scenario"]["airframe"]["u_min"])
    u_max = float(summary["scenario"]["airframe"]["u_max"])
    stopped = set(summary["scenario"]["failure"]["stopped_rotors"])
    working = [j for j in range(1, 7) if j not in stopped]
    t = [float(r["t"]) for r in rows]
    status = summary["status"]
    t_fail = float(summary["ended_at"]["t"]) if status != "not_recovered" else None
    t_ref = t_fail if t_fail is not None else float(row["max_opt_error_t"] or t[-1])
    # dummy inputs negative (dummy bounds only; fischer_burmeister's columns hold nu_lo > 0)
    first_cross = None
    if bounds == "dummy":
        for r, tk in zip(rows, t):
            if any(float(r[f"u{j}_dummy"]) < 0.0 for j in working):
                first_cross = tk
                break
    window = [r for r, tk in zip(rows, t) if t_ref - args.window <= tk <= t_ref]
    pinned_share = 0.0
    if window:
        for j in working:
            on = sum(1 for r in window
                     if min(abs(float(r[f"u{j}_cmd"]) - u_min), abs(float(r[f"u{j}_cmd"]) - u_max)) < args.pin_tolerance)
            pinned_share = max(pinned_share, on / len(window))
    q_max = max((float(r["pred_q_norm_max"]) for r in window if r["pred_q_norm_max"] not in ("", "nan")),
                default=float("nan"))
    q_max_run = max((float(r["pred_q_norm_max"]) for r in rows if r["pred_q_norm_max"] not in ("", "nan")),
                    default=float("nan"))
    failed_checks = [k for k, v in summary.get("recovery", {}).get("checks", {}).items() if not v.get("pass", True)]
    return {
        "id": row["id"], "scenario": row["scenario"], "status": status,
        "t_fail": "" if t_fail is None else t_fail, "t_ref": t_ref,
        "initial_opt_error": summary["controller"]["initial_solve"]["optimality_error"],
        "first_dummy_crossing_t": "" if first_cross is None else first_cross,
        "pinned_share": round(pinned_share, 3), "pred_q_norm_max_window": q_max, "pred_q_norm_max_run": q_max_run,
        "failed_checks": ";".join(failed_checks), "alpha": alpha,
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results")
    p.add_argument("--scenarios", required=True, help="directory of the sweep's base scenarios, <scenario>.json")
    p.add_argument("--bin", default="build/hexmpc")
    p.add_argument("--out", required=True)
    p.add_argument("--reference", help="results.csv of the converged reference on (some of) the same starts")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--startup-window", type=float, default=0.05)
    p.add_argument("--window", type=float, default=0.2)
    p.add_argument("--pin-tolerance", type=float, default=0.01)
    p.add_argument("--q-norm-limit", type=float, default=1.2, help="quaternion_norm: predicted |q| above this")
    p.add_argument("--keep-traces", nargs="*", default=[])
    args = p.parse_args()
    with open(args.results) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] != "recovered"]
    args.reference_failures = set()
    reference_ids = set()
    if args.reference:
        # The reference sweep names its runs by its own scenario; pair them by case and start.
        key = lambda r: (r["scenario"],) + tuple(r[f"quaternion/{k}"] for k in range(4)) + tuple(
            r[f"body_rates/{k}"] for k in range(3))
        with open(args.reference) as f:
            ref = {key(r): r for r in csv.DictReader(f)}
        for r in rows:
            if key(r) in ref:
                reference_ids.add(r["id"])
                if ref[key(r)]["status"] != "recovered":
                    args.reference_failures.add(r["id"])
    os.makedirs(args.out, exist_ok=True)
    # Runs already analysed (OUT/classes.csv of an earlier call) are not run again: only their
    # flags are recomputed, so a --reference given later costs nothing.
    cached = {}
    classes_path = os.path.join(args.out, "classes.csv")
    if os.path.exists(classes_path):
        with open(classes_path) as f:
            cached = {r["id"]: r for r in csv.DictReader(f)}

    def figures(r):
        if r["id"] not in cached:
            return run_one(args, r)
        o = {k: v for k, v in cached[r["id"]].items() if not k.startswith("flag_") and k != "primary"}
        o.setdefault("alpha", 0.5)
        return flag(o, args)

    with cf.ThreadPoolExecutor(args.jobs) as ex:
        out = list(ex.map(figures, rows))
    for o in out:
        o["reference_ran"] = int(o["id"] in reference_ids)
    with open(os.path.join(args.out, "classes.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0].keys()) if out else ["id"])
        w.writeheader()
        w.writerows(out)
    by_case = defaultdict(Counter)
    flags_by_case = defaultdict(Counter)
    for o in out:
        by_case[o["scenario"]][o["primary"]] += 1
        for c in CAUSES[:-1]:
            flags_by_case[o["scenario"]][c] += o[f"flag_{c}"]
    lines = ["| case | failed | " + " | ".join(CAUSES) + " |", "|---" * (len(CAUSES) + 2) + "|"]
    for case in sorted(by_case):
        n = sum(by_case[case].values())
        cells = [f"{by_case[case][c]} ({flags_by_case[case][c]})" if c != "other" else str(by_case[case][c])
                 for c in CAUSES]
        lines.append(f"| {case} | {n} | " + " | ".join(cells) + " |")
    total = Counter(o["primary"] for o in out)
    lines.append(f"| all | {len(out)} | " + " | ".join(str(total[c]) for c in CAUSES) + " |")
    text = ("Primary cause per failed run (in brackets: runs with that flag at all).\n\n" + "\n".join(lines) + "\n")
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
