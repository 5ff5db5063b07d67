#!/usr/bin/env python3
"""Writes the paper reproduction report (results/paper/README.md) from hexmpc's outputs.

    scripts/paper_report.py --work WORK --out OUT [--meta META.json] [--envelope RESULTS.csv] [--quick]

WORK holds what scripts/reproduce_paper.sh ran: runs/<name>/summary.json and trace.csv (one per
run), equilibrium/case<K>.json (hexmpc equilibrium --json) and bench/bench.json. OUT receives
summaries/<name>.json (the summary, copied), summaries/<name>.stats.json (figures computed here from
the trace: unwrapped roll and yaw, yaw rate over the final window, thrust usage per rotor, a
200-point excerpt of the trajectory) and README.md. When a trace is missing, the stats file of an
earlier run in OUT is used if there is one. Every number in README.md comes from these files;
the verdicts are rules stated beside them.
"""
import argparse
import datetime
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon  # noqa: E402,F401  (finds a python3 with numpy, as the plot scripts do)
from _plotcommon import get, unwrap_finite  # noqa: E402
import numpy as np  # noqa: E402
from _paper_format import Report, f, status_of  # noqa: E402
from _paper_cases import case_rows, dimension_rows, euler_rows, specific_rows  # noqa: E402
from _paper_claims import equilibrium_rows, experiment_rows, timing_rows  # noqa: E402

STATE_COLS = ("t", "x", "y", "z", "roll", "pitch", "yaw")


def read_json(p):
    with open(p) as f:
        return json.load(f)


def write_json(p, d):
    tmp = p + ".tmp"
    with open(tmp, "w") as f:
        json.dump(d, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, p)






def trace_stats(trace, summary):
    with open(trace) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(trace, delimiter=",", skiprows=1, ndmin=2)
    c = {n: data[:, i] for i, n in enumerate(header)}
    t = c["t"]
    ok = np.isfinite(data).all(axis=1)
    sc = summary.get("scenario", {})
    window = get(sc, "simulation", "recovery", "window", default=2.0)
    t_end = float(t[-1])
    w = (t >= t_end - window) & ok
    roll = unwrap_finite(c["roll"])
    yaw = unwrap_finite(c["yaw"])
    st = {"rows": int(len(t)), "t_end": t_end, "finite_rows": int(ok.sum()),
          "first_nonfinite_t": float(t[~ok][0]) if (~ok).any() else None,
          "window_s": window,
          "roll_initial": float(roll[0]), "roll_final": float(roll[ok][-1]) if ok.any() else None,
          "roll_window_mean": float(np.mean(roll[w])) if w.any() else None,
          "yaw_initial": float(yaw[0]), "yaw_final": float(yaw[ok][-1]) if ok.any() else None,
          "pitch_window_mean": float(np.mean(c["pitch"][w])) if w.any() else None,
          "wz_window_mean": float(np.mean(c["wz"][w])) if w.any() else None,
          "wz_window_std": float(np.std(c["wz"][w])) if w.any() else None,
          "position_window_mean": [float(np.mean(c[k][w])) if w.any() else None for k in ("x", "y", "z")],
          "z_min": float(np.nanmin(c["z"])), "z_min_t": float(t[np.nanargmin(c["z"])]),
          "vz_abs_max": float(np.nanmax(np.abs(c["vz"]))),
          "speed_max": float(np.nanmax(np.sqrt(c["vx"] ** 2 + c["vy"] ** 2 + c["vz"] ** 2)))}
    # Tilt (body z from vertical) over the first 3 s, from the quaternion.
    q1, q2 = c["q1"], c["q2"]
    n2 = c["q0"] ** 2 + q1 ** 2 + q2 ** 2 + c["q3"] ** 2
    cos_tilt = np.clip(1.0 - 2.0 * (q1 ** 2 + q2 ** 2) / np.where(n2 > 0, n2, 1.0), -1, 1)
    tilt = np.degrees(np.arccos(cos_tilt))
    early = t <= 3.0
    st["tilt_max_first_3s"] = float(np.nanmax(tilt[early])) if early.any() else None
    st["tilt_initial"] = float(tilt[0])
    air = sc.get("airframe", {})
    u_min, u_max = air.get("u_min", 0.1046), air.get("u_max", 6.0)
    rotors = {}
    for i in range(1, 7):
        u = c.get("u%d" % i)
        if u is None:
            continue
        uf = u[ok]
        rotors[str(i)] = {"mean": float(np.mean(uf)) if uf.size else None,
                          "window_mean": float(np.mean(u[w])) if w.any() else None,
                          "share_at_u_min": float(np.mean(uf <= u_min + 1e-3)) if uf.size else None,
                          "share_at_u_max": float(np.mean(uf >= u_max - 1e-3)) if uf.size else None,
                          "share_above_u_min_plus_0p1": float(np.mean(uf > u_min + 0.1)) if uf.size else None}
    st["rotors"] = rotors
    # A 200-point excerpt of the trajectory (for comparisons between runs).
    idx = np.unique(np.linspace(0, len(t) - 1, 200).astype(int))
    st["excerpt"] = {k: [None if not np.isfinite(v) else float("%.5g" % v) for v in
                         (roll if k == "roll" else yaw if k == "yaw" else c[k])[idx]] for k in STATE_COLS}
    return st


def collect(work, out):
    """Copies summaries, computes stats; returns {name: (summary, stats or None)}."""
    runs = {}
    sdir = os.path.join(out, "summaries")
    os.makedirs(sdir, exist_ok=True)
    rdir = os.path.join(work, "runs")
    for name in sorted(os.listdir(rdir)) if os.path.isdir(rdir) else []:
        sp = os.path.join(rdir, name, "summary.json")
        if not os.path.isfile(sp):
            continue
        s = read_json(sp)
        shutil.copyfile(sp, os.path.join(sdir, name + ".json"))
        tp = os.path.join(rdir, name, "trace.csv")
        stp = os.path.join(sdir, name + ".stats.json")
        st = None
        if os.path.isfile(tp):
            st = trace_stats(tp, s)
            write_json(stp, st)
        elif os.path.isfile(stp):
            st = read_json(stp)
        runs[name] = (s, st)
    return runs


def envelope_section(path):
    import csv
    with open(path, newline="") as fh:
        text = fh.read()
    lines = text.splitlines()
    if text and not text.endswith("\n"):
        lines = lines[:-1]
    rows = list(csv.DictReader(lines))
    sw = os.path.join(os.path.dirname(path), "sweep.json")
    total = read_json(sw).get("total_runs") if os.path.isfile(sw) else None
    by = {}
    for r in rows:
        by.setdefault(r.get("scenario", "?"), []).append(r["status"])
    out = ["| scenario | runs | recovered | rate | other statuses |", "|---|---|---|---|---|"]
    for k in sorted(by):
        v = by[k]
        n = sum(x == "recovered" for x in v)
        others = {}
        for x in v:
            if x != "recovered":
                others[x] = others.get(x, 0) + 1
        out.append("| %s | %d | %d | %.0f%% | %s |" % (k, len(v), n, 100.0 * n / len(v),
                                                     ", ".join("%s %d" % kv for kv in sorted(others.items())) or "-"))
    head = "%d of %s runs in the file%s." % (len(rows), total if total else "?",
                                            " (sweep still running when this was written)" if total and
                                            len(rows) < total else "")
    return head, out


def parse_args(argv):
    """The command line: --work, --out, --meta, --envelope, --quick, --reference-bench."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--meta", help="JSON written by reproduce_paper.sh (mode, times, commands)")
    ap.add_argument("--envelope", help="results.csv of the envelope sweep (optional)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reference-bench", help="an earlier bench.json quoted beside the new timing (optional)")
    return ap.parse_args(argv)


def copy_bench(work, out):
    """WORK/bench/bench.json (and bench.csv) copied to OUT/bench/; returns the bench or None."""
    bench_p = os.path.join(work, "bench", "bench.json")
    bench = read_json(bench_p) if os.path.isfile(bench_p) else None
    if bench is not None:
        os.makedirs(os.path.join(out, "bench"), exist_ok=True)
        shutil.copyfile(bench_p, os.path.join(out, "bench", "bench.json"))
        bc = os.path.join(work, "bench", "bench.csv")
        if os.path.isfile(bc):
            shutil.copyfile(bc, os.path.join(out, "bench", "bench.csv"))
    return bench


def copy_equilibria(work, out):
    """WORK/equilibrium/case<K>.json of cases 4, 6 and 7 copied to OUT/equilibrium/; returns {K: json}."""
    eq = {}
    for k in (4, 6, 7):
        p = os.path.join(work, "equilibrium", "case%d.json" % k)
        if os.path.isfile(p):
            eq[k] = read_json(p)
            os.makedirs(os.path.join(out, "equilibrium"), exist_ok=True)
            shutil.copyfile(p, os.path.join(out, "equilibrium", "case%d.json" % k))
    return eq


def judge_claims(runs, quick, meta, bench, eq, ref):
    """The Report with every claim's row, in the order of the table."""
    rep = Report(runs, quick, meta.get("load_start", "?"), ref)
    case_rows(rep)
    specific_rows(rep)
    euler_rows(rep)
    dimension_rows(rep)
    timing_rows(rep, bench)
    equilibrium_rows(rep, eq)
    experiment_rows(rep, bool(meta.get("experiment_available")))
    return rep


def intro_lines(quick, meta, runs):
    """The title, the quick-mode warning, what the report is, when and on what it was made, the config
    sets and the recovery rule."""
    L = []
    L.append("# Paper reproduction report")
    L.append("")
    if quick:
        L.append("**QUICK MODE** (`scripts/reproduce_paper.sh --quick`): short runs for CI; the verdicts below "
                 "judge those short runs and are **not** a reproduction of the paper.")
        L.append("")
    L.append("Aoki et al., \"Nonlinear model predictive control for hexacopter with failed rotors based on "
             "quaternions\", Mech. Eng. J. 8(5) 21-00204, 2021: each claim of Sec. 4.2 and 5.2 beside what "
             "hexmpc measured. Written by `scripts/paper_report.py` from the summaries in `summaries/` (every "
             "number below comes from those files or from `bench/` and `equilibrium/`; nothing is typed by "
             "hand). Re-run: `%s`." % meta.get("command", "scripts/reproduce_paper.sh"))
    L.append("")
    sw = next(iter(runs.values()))[0].get("software", {}) if runs else {}
    L.append("- Made: %s; hexmpc %s (%s, %s, `%s`); CPU %s, %s hardware threads; load average at the start %s." % (
        meta.get("finished", datetime.datetime.now().strftime("%Y-%m-%d %H:%M")), sw.get("hexmpc_version", "?"),
        sw.get("build_type", "?"), sw.get("compiler", "?"), (sw.get("cxx_flags") or "").strip(),
        sw.get("cpu_model", "?"), sw.get("hardware_threads", "?"), meta.get("load_start", "?")))
    if meta.get("elapsed_s") is not None:
        L.append("- Wall time of the whole reproduction: %.0f s (runs %s s, bench %s s, plots %s s)." % (
            meta["elapsed_s"], meta.get("runs_s", "?"), meta.get("bench_s", "?"), meta.get("plots_s", "?")))
    L.append("- Two config sets: `configs/paper/` (exactly the paper's Tables 1-5: kmax 5, unpreconditioned GMRES) "
             "and `configs/recommended/` (the same with GMRES preconditioned by the per-stage blocks; case 6 also "
             "with w3bar = -11.2 rad/s). A claim about a case's behaviour is judged on the paper config's run if "
             "it recovered, else on the recommended one's; the run is named in the settings column.")
    wins = sorted({get(s, "recovery", "window_s") for s, _ in runs.values() if get(s, "recovery", "window_s")})
    L.append("- Recovery is hexmpc's rule (summary.json `recovery`): over the last window (%s s) the position, tilt, "
             % "/".join("%g" % w for w in wins) +
             "drift and thrust-bound checks of `configs/README.md` all pass. The paper states no numeric "
             "criterion; it judges by its figures.")
    L.append("")
    return L


def claims_table(rep):
    """## Claims: one row per claim (a | in a cell becomes /)."""
    L = ["## Claims", "",
         "| # | claim (paper) | where | run and settings | measured by hexmpc | verdict |",
         "|---|---|---|---|---|---|"]
    for i, (claim, src, runs_s, meas, verdict) in enumerate(rep.rows, 1):
        L.append("| %d | %s | %s | %s | %s | %s |" % (i, claim, src, runs_s.replace("|", "/"), meas.replace("|", "/"),
                                                    verdict.replace("|", "/")))
    L.append("")
    return L


def runs_table(runs, out):
    """## Runs: status, errors and update times of every run, with links to its figures in OUT/figures."""
    L = ["## Runs", "",
         "| run | status | final position error [m] | lowest z [m] | max tilt [deg] | max opt. error | "
         "median / p99 update [us] | figures |",
         "|---|---|---|---|---|---|---|---|"]
    for name, (s, st) in sorted(runs.items()):
        figs = []
        for kind in ("states", "inputs"):
            p = os.path.join("figures", "%s_%s.png" % (name, kind))
            if os.path.isfile(os.path.join(out, p)):
                figs.append("[%s](%s)" % (kind, p))
        L.append("| %s | %s | %s | %s | %s | %s | %s / %s | %s |" % (
            name, status_of(s), f(get(s, "final", "position_error")), f(get(s, "metrics", "min_altitude")),
            f(get(s, "metrics", "max_tilt_deg")), f(get(s, "controller", "max_opt_error")),
            f(get(s, "timing", "update_us", "median"), "%.0f"), f(get(s, "timing", "update_us", "p99"), "%.0f"),
            " ".join(figs) or "-"))
    L.append("")
    return L


def bench_lines(bench):
    """## Benchmark: `hexmpc bench`'s settings and one row per case and model."""
    L = ["## Benchmark", "",
         "`hexmpc bench` (%s); figure: [bench.png](figures/bench.png); data: `bench/bench.json`." % (
             ", ".join("%s %s" % (k, v) for k, v in sorted(bench.get("settings", {}).items()))),
         "",
         "| case | model | runs | statuses | median [us] | p99 [us] | max [us] | q/e median |",
         "|---|---|---|---|---|---|---|---|"]
    for r in bench.get("results", []):
        L.append("| %s | %s | %s | %s | %.0f | %.0f | %.0f | %s |" % (
            r["scenario"], r["model"], r["runs"], "/".join(sorted(set(r.get("statuses", [])))), r["median_us"],
            r["p99_us"], r["max_us"], f(r.get("ratio_quaternion_over_euler_median"), "%.3f")))
    L.append("")
    return L


def envelope_lines(path):
    """## Recovery envelope: the sweep's recovery rate per scenario (envelope_section)."""
    head, tab = envelope_section(path)
    return ["## Recovery envelope (configs/sweeps/envelope.json)", "",
            "Beyond the paper: each recommended config from 200 random initial attitudes and body rates "
            "(|w| <= 3 rad/s). " + head + " Figure: [envelope_recovery.png](figures/envelope_recovery.png).",
            ""] + tab + [""]


def files_lines():
    """## Files: where each file of OUT comes from."""
    return ["## Files", "",
            "- `summaries/<run>.json`: each run's summary.json; `summaries/<run>.stats.json`: figures computed "
            "from its trace by `scripts/paper_report.py` (the traces themselves, ~12 MB each, are not kept here).",
            "- `figures/<run>_states.png`, `figures/<run>_inputs.png`: `scripts/plot_trace.py`; "
            "`figures/bench.png`: `scripts/plot_bench.py`; `figures/envelope_recovery.png`: `scripts/plot_sweep.py`.",
            "- `equilibrium/case<K>.json`: `hexmpc equilibrium --case K --json`; `bench/`: `hexmpc bench`.",
            ""]


def main(argv=None):
    a = parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    runs = collect(a.work, a.out)
    meta = read_json(a.meta) if a.meta and os.path.isfile(a.meta) else {}
    bench = copy_bench(a.work, a.out)
    eq = copy_equilibria(a.work, a.out)
    ref = read_json(a.reference_bench) if a.reference_bench and os.path.isfile(a.reference_bench) else None
    rep = judge_claims(runs, a.quick, meta, bench, eq, ref)

    L = intro_lines(a.quick, meta, runs) + claims_table(rep) + runs_table(runs, a.out)
    if bench is not None:
        L += bench_lines(bench)
    if a.envelope and os.path.isfile(a.envelope):
        L += envelope_lines(a.envelope)
    if meta.get("not_available"):
        L += ["## Not available", ""] + ["- %s" % x for x in meta["not_available"]] + [""]
    L += files_lines()
    with open(os.path.join(a.out, "README.md.tmp"), "w") as fh:
        fh.write("\n".join(L))
    os.replace(os.path.join(a.out, "README.md.tmp"), os.path.join(a.out, "README.md"))
    print("wrote %s (%d claims, %d runs)" % (os.path.join(a.out, "README.md"), len(rep.rows), len(runs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
