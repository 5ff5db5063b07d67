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
import math
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _plotcommon  # noqa: E402,F401  (finds a python3 with numpy, as the plot scripts do)
from _plotcommon import get, unwrap_finite  # noqa: E402
import numpy as np  # noqa: E402

PAPER_CASES = range(1, 8)
ENDED_NORMALLY = ("recovered", "not_recovered", "completed")
TWO_PI = 2.0 * math.pi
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


# ---------------------------------------------------------------------------------------------
# Formatting


def f(v, fmt="%.3g", none="n/a"):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return none
    return fmt % v


def in_2pi(v):
    return "%.3f rad = %.2f x 2 pi" % (v, v / TWO_PI) if v is not None else "n/a"


def status_of(s):
    st = s.get("status", "?")
    if st in ("recovered", "completed", "not_recovered"):
        return "%s (t = %s s)" % (st, f(get(s, "ended_at", "t")))
    return "%s at t = %s s" % (st, f(get(s, "ended_at", "t"), "%.4g"))


def settings_of(s):
    sc = s.get("scenario", {})
    c = sc.get("controller", {})
    bits = ["%s" % (s.get("scenario_file") or sc.get("name")),
            "%s, kmax %s, precond %s" % (c.get("model"), c.get("kmax"), c.get("preconditioner")),
            "u_max %s N" % f(get(sc, "airframe", "u_max"), "%g"),
            "%s s" % f(get(sc, "simulation", "duration"), "%g")]
    w3 = get(s, "controller", "yaw_rate_reference", "w3bar")
    if isinstance(w3, (int, float)):
        bits.append("w3bar %.3g" % w3)
    sets = get(s, "reproduce_sets")
    if sets:
        bits.append(" ".join(sets))
    return ", ".join(bits)


class Report:
    def __init__(self, runs, quick, load="?", ref_bench=None):
        self.load = load
        self.ref_bench = ref_bench
        self.runs = runs
        self.quick = quick
        self.rows = []

    def run(self, name):
        return self.runs.get(name, (None, None))

    def add(self, claim, source, runs, measured, verdict):
        self.rows.append((claim, source, runs, measured, verdict))

    def best_run(self, k):
        """The paper config's run if it recovered, else the recommended one's (name, summary, stats)."""
        for n in ("paper-case%d" % k, "recommended-case%d" % k):
            s, st = self.run(n)
            if s is not None and s.get("status") == "recovered":
                return n, s, st
        n = "recommended-case%d" % k
        s, st = self.run(n)
        if s is None:
            n = "paper-case%d" % k
            s, st = self.run(n)
        return n, s, st


def recovery_verdict(ps, rs):
    p_ok = ps is not None and ps.get("status") == "recovered"
    r_ok = rs is not None and rs.get("status") == "recovered"
    if p_ok:
        return "**reproduced** with the paper's settings"
    if r_ok:
        return ("**reproduced only with the recommended settings**; with the paper's (kmax 5, no preconditioner) "
                "the run %s" % (status_of(ps) if ps else "was not run"))
    if ps is None and rs is None:
        return "not measured"
    return "**not reproduced** (paper settings: %s; recommended: %s)" % (
        status_of(ps) if ps else "not run", status_of(rs) if rs else "not run")


def case_rows(rep):
    for k in PAPER_CASES:
        ps, pst = rep.run("paper-case%d" % k)
        rs, rst = rep.run("recommended-case%d" % k)
        if ps is None and rs is None:
            continue
        start = ("level, at rest" if k == 7 else "the tilted, falling, rotating start of Sec. 4.2")
        meas = []
        for n, s in (("paper", ps), ("recommended", rs)):
            if s is None:
                meas.append("%s: not run" % n)
                continue
            line = "%s: %s, final position error %s m" % (n, status_of(s), f(get(s, "final", "position_error")))
            if s.get("status") in ENDED_NORMALLY:
                line += ", max tilt in the final window %s deg" % f(get(s, "metrics", "final_window", "max_tilt_deg"))
            meas.append(line)
        rep.add("Case %d: position and attitude are controlled from %s" % (k, start),
                "Sec. 4.2, Figs. %d-%d" % (8 + 2 * k, 9 + 2 * k),
                "; ".join(settings_of(s) for s in (ps, rs) if s is not None),
                "<br>".join(meas), recovery_verdict(ps, rs))


def rotor_share(st, i, key):
    return get(st, "rotors", str(i), key)


def specific_rows(rep):
    # Case 1: rotors 1, 2, 4, 5 carry it, rotor 3 sometimes used.
    n, s, st = rep.best_run(1)
    if s is not None and st is not None:
        means = {i: rotor_share(st, i, "mean") for i in (1, 2, 3, 4, 5)}
        used = rotor_share(st, 3, "share_above_u_min_plus_0p1")
        others = [means[i] for i in (1, 2, 4, 5) if means[i] is not None]
        ok = (means[3] is not None and others and means[3] < 0.5 * min(others) and used is not None and used > 0)
        rep.add("Case 1: rotors 1, 2, 4 and 5 mainly support the vehicle; rotor 3 is used sometimes",
                "Sec. 4.2, Fig. 11", settings_of(s),
                "mean thrust over the run [N]: " + ", ".join("u%d %s" % (i, f(means[i])) for i in means) +
                "; u3 above u_min + 0.1 N in %s%% of the samples" % f(100 * used if used is not None else None, "%.1f"),
                ("**consistent**" if ok else "**differs**") +
                " (rule: mean u3 below half the smallest of u1, u2, u4, u5, and u3 above u_min + 0.1 N at some time)")
    # Case 2 vs case 1.
    n1, s1, st1 = rep.best_run(1)
    n2, s2, st2 = rep.best_run(2)
    if st1 is not None and st2 is not None:
        e1, e2 = st1["excerpt"], st2["excerpt"]
        def rms_diff(keys):
            a = np.array([[v if v is not None else np.nan for v in e1[k]] for k in keys])
            b = np.array([[v if v is not None else np.nan for v in e2[k]] for k in keys])
            m = min(a.shape[1], b.shape[1])
            d = a[:, :m] - b[:, :m]
            return float(np.sqrt(np.nanmean(np.sum(d ** 2, axis=0)))), float(np.sqrt(np.nanmean(np.sum(a[:, :m] ** 2, axis=0))))
        dp, p1 = rms_diff(("x", "y", "z"))
        da, a1 = rms_diff(("roll", "pitch"))
        dy, _ = rms_diff(("yaw",))
        rel = dp / p1 if p1 > 0 else math.nan
        same_settings = (get(s1, "scenario", "controller", "preconditioner") ==
                         get(s2, "scenario", "controller", "preconditioner"))
        rep.add("Case 2: the closed-loop responses are almost the same as in case 1, except for the yaw angle",
                "Sec. 4.2, Figs. 12-13", "%s vs %s" % (n2, n1),
                "RMS over the run of the position difference %s m (case 1's RMS distance from the origin %s m, "
                "ratio %s); roll/pitch difference %s rad; yaw difference %s rad" % (
                    f(dp), f(p1), f(rel, "%.2f"), f(da), f(dy)),
                ("**consistent**" if rel < 0.3 else "**differs**") +
                " (rule: position RMS difference below 0.3 of case 1's RMS excursion)" +
                ("" if same_settings else "; the two runs use different solver settings"))
    # Cases 3 and 5: yaw spins up and w3 settles to a constant.
    for k, figs in ((3, "Figs. 14-15"), (5, "Figs. 18-19")):
        n, s, st = rep.best_run(k)
        if s is None or st is None:
            continue
        m, sd = st.get("wz_window_mean"), st.get("wz_window_std")
        ok = s.get("status") == "recovered" and m is not None and sd is not None and sd < max(0.1, 0.05 * abs(m))
        rep.add("Case %d: the vehicle rotates about yaw; omega_3 converges to a constant (drag balances the yaw "
                "torque); position converges%s" % (k, " with a slight residual error in z" if k == 5 else ""),
                "Sec. 4.2, %s" % figs, settings_of(s),
                "%s; omega_3 over the last %s s: mean %s rad/s, std %s rad/s; final z %s m; yaw turned by %s rad" % (
                    status_of(s), f(st.get("window_s"), "%g"), f(m), f(sd),
                    f(get(s, "final", "position", default=[None] * 3)[2]),
                    f((st["yaw_final"] - st["yaw_initial"]) if st.get("yaw_final") is not None else None)),
                ("**consistent**" if ok else "**differs**") +
                " (rule: recovered, and the std of omega_3 over the window below max(0.1 rad/s, 5% of its mean))")
    # Cases 4, 6, 7: roll settles at +-2 pi; case 4's altitude transient; yaw rate reference.
    for k, figs, target in ((4, "Figs. 16-17", TWO_PI), (6, "Figs. 20-21", TWO_PI), (7, "Figs. 22-23", -TWO_PI)):
        n, s, st = rep.best_run(k)
        if s is None or st is None:
            continue
        rf = st.get("roll_window_mean")
        ok = s.get("status") == "recovered" and rf is not None and abs(rf - target) < 0.3
        near = round(rf / TWO_PI) if rf is not None else None
        rep.add("Case %d: the roll angle converges not to 0 but to %s2 pi rad" % (k, "-" if target < 0 else ""),
                "Sec. 4.2, %s; Sec. 6" % figs, settings_of(s),
                "%s; roll (ZYX, unwrapped from its initial %s rad) over the last %s s: mean %s; final %s" % (
                    status_of(s), f(st.get("roll_initial")), f(st.get("window_s"), "%g"), in_2pi(rf),
                    in_2pi(st.get("roll_final"))),
                ("**reproduced**" if ok else "**differs**: settles near %d x 2 pi" % near if near is not None
                 else "not measured") + " (rule: recovered and window mean within 0.3 rad of %s2 pi)" % (
                    "-" if target < 0 else ""))
        if k == 4:
            zmin, zt = st.get("z_min"), st.get("z_min_t")
            fz = get(s, "final", "position", default=[None] * 3)[2]
            ok = zmin is not None and -25.0 <= zmin <= -15.0
            rep.add("Case 4: z reaches about -20 m in the transient; the position converges to 0 with a slight "
                    "residual error in z", "Sec. 4.2, Fig. 16", settings_of(s),
                    "lowest z %s m at t = %s s; final z %s m, final horizontal error %s m" % (
                        f(zmin), f(zt), f(fz), f(math.hypot(*get(s, "final", "position", default=[0, 0, 0])[:2]))),
                    ("**reproduced**" if ok else "**differs**") + " (rule: lowest z within -20 +- 5 m)")
        w3 = get(s, "controller", "yaw_rate_reference", "w3bar")
        if isinstance(w3, (int, float)):
            m = st.get("wz_window_mean")
            ok = m is not None and abs(m - w3) < 1.5
            rep.add("Case %d: the yaw rate follows the time-varying reference (22) to w3bar%s" % (
                k, " = -11.2 rad/s" if k == 4 else ""), "Sec. 4.2, Eq. (22)", settings_of(s),
                "w3bar used %s rad/s (%s); omega_3 over the last %s s: mean %s rad/s" % (
                    f(w3, "%.4g"), get(s, "controller", "yaw_rate_reference", "source", default="?"),
                    f(st.get("window_s"), "%g"), f(m)),
                ("**consistent**" if ok else "**differs**") + " (rule: window mean within 1.5 rad/s of w3bar)")
        if k == 7:
            ok = (st.get("tilt_max_first_3s") or 0) > 45 and s.get("status") == "recovered"
            rep.add("Case 7: started level and at rest, the vehicle is largely inclined and falls fast at once, "
                    "then is controlled", "Sec. 4.2, Fig. 22", settings_of(s),
                    "max tilt in the first 3 s %s deg; lowest z %s m at t = %s s; max |vz| %s m/s; %s" % (
                        f(st.get("tilt_max_first_3s")), f(st.get("z_min")), f(st.get("z_min_t")),
                        f(st.get("vz_abs_max")), status_of(s)),
                    ("**consistent**" if ok else "**differs**") + " (rule: tilt above 45 deg in the first 3 s, "
                    "and recovered)")


def euler_rows(rep):
    s, st = rep.run("recommended-case1-euler")
    if s is None:
        return
    ok = s.get("status") == "singular"
    rep.add("The Euler-angle model meets its singularity from the paper's start (pitch close to pi/2); the "
            "quaternion model does not", "Sec. 4.2", settings_of(s),
            "Euler controller: %s%s; quaternion controller, same config: %s" % (
                status_of(s), (" (%s)" % s.get("message")) if s.get("message") else "",
                status_of(rep.run("recommended-case1")[0]) if rep.run("recommended-case1")[0] else "not run"),
            "**reproduced**" if ok else "**differs**: the Euler run did not end singular")


def dimension_rows(rep):
    dims = []
    for k in PAPER_CASES:
        s, _ = rep.run("recommended-case%d" % k)
        if s is None:
            s, _ = rep.run("paper-case%d" % k)
        if s is not None and get(s, "controller", "decision_dimension") is not None:
            dims.append("case %d: %s" % (k, get(s, "controller", "decision_dimension")))
    if dims:
        rep.add("dim U = 900 (12 inputs incl. dummies + 6 multipliers per stage, N = 50)", "Sec. 4.2",
                "every run", "; ".join(dims),
                "**differs by design**: hexmpc optimises only the working rotors' [u, u', mu] (3 per working "
                "rotor per stage; a stopped rotor cannot satisfy (19)); 900 is the six-rotor dimension")


def ref_note(ref):
    """The committed earlier benchmark (results/bench/bench.json), for context, when given."""
    if not ref:
        return ""
    q = [r for r in ref.get("results", []) if r.get("model") == "quaternion"]
    if not q:
        return ""
    cpu = ref.get("software", {}).get("cpu_model", "")
    return ("; for comparison, the committed `results/bench/bench.json` (same bench, another run%s) has "
            "quaternion medians %s us and p99 %s us" % (", " + cpu if cpu else "",
                                                       "/".join("%.0f" % r["median_us"] for r in q),
                                                       "/".join("%.0f" % r["p99_us"] for r in q)))


def timing_rows(rep, bench):
    rows = bench.get("results", []) if bench else []
    q = [r for r in rows if r.get("model") == "quaternion"]
    e = {r["scenario"]: r for r in rows if r.get("model") == "euler"}
    if q:
        med = [r["median_us"] for r in q]
        p99 = [r["p99_us"] for r in q]
        mx = [r["max_us"] for r in q]
        n200 = sum(m < 200 for m in med)
        p200 = sum(p < 200 for p in p99)
        m200 = sum(m > 200 for m in mx)
        rt = sum(r.get("realtime_margin_p99", 9) < 1 for r in q)
        cpu = get(bench, "software", "cpu_model", default="?")
        rep.add("Every update solves the OCP within 0.20 ms at dt = 1 ms (quaternion model, all cases)",
                "Sec. 4.2", "hexmpc bench: %s runs x %s s per case and model, interleaved; %s" % (
                    get(bench, "settings", "repeat"), get(bench, "settings", "duration"), cpu),
                "quaternion, per case: median %s us; p99 %s us; max %s us" % (
                    "/".join("%.0f" % v for v in med), "/".join("%.0f" % v for v in p99),
                    "/".join("%.0f" % v for v in mx)),
                "%s: median under 0.20 ms in %d of %d cases, p99 in %d of %d, p99 under dt (real time) in %d "
                "of %d, max above 0.20 ms in %d of %d (this is a shared 2-core VM; load average at the start "
                "%s). A different CPU from the paper's i5-5350U, so only indicative" % (
                    "**reproduced**" if p200 == len(q) else "**partly reproduced**" if n200 > 0 else
                    "**not reproduced**", n200, len(q), p200, len(q), rt, len(q), m200, len(q),
                    rep.load) + ref_note(rep.ref_bench))
    if q and e:
        ratios = [(r["scenario"], r.get("ratio_quaternion_over_euler_median")) for r in q if r["scenario"] in e]
        ratios = [(c, v) for c, v in ratios if isinstance(v, (int, float))]
        faster = [c for c, v in ratios if v < 1]
        notrec = [c for c, _ in ratios if not all(x in ENDED_NORMALLY for x in e[c].get("statuses", []))]
        emed = [e[c]["median_us"] for c, _ in ratios]
        verdict = ("**reproduced**" if len(faster) == len(ratios) else
                   "**partly reproduced**" if len(faster) > len(ratios) / 2 else "**not reproduced**")
        rep.add("The Euler-angle model takes about 0.25 ms under the same conditions: the quaternion model is "
                "faster (0.20 / 0.25 = 0.8)", "Sec. 4.2; Sec. 6",
                "hexmpc bench (as above): both models from a 20 deg roll at rest (case 7 level), preconditioned",
                "Euler median per case %s us; quaternion/Euler median ratio %s" % (
                    "/".join("%.0f" % v for v in emed), ", ".join("%s %.2f" % (c, v) for c, v in ratios)) +
                ("; Euler runs of %s ended early (fewer, different updates timed)" % ", ".join(notrec)
                 if notrec else ""),
                "%s: quaternion faster in %d of %d cases (ratio %.2f-%.2f against the paper's 0.8)" % (
                    verdict, len(faster), len(ratios), min(v for _, v in ratios), max(v for _, v in ratios)))
    # Project target (not the paper's).
    c1 = next((r for r in q if r["scenario"] == "case1"), None)
    ps, _ = rep.run("paper-case1")
    if c1 is not None or ps is not None:
        meas = []
        if c1 is not None:
            meas.append("bench case 1, quaternion, preconditioned: median %.0f us" % c1["median_us"])
        if ps is not None and get(ps, "timing", "update_us", "median") is not None:
            meas.append("paper-case1 run (no preconditioner; %s): median %.0f us" % (
                status_of(ps), get(ps, "timing", "update_us", "median")))
        rep.add("(Project target, not a paper claim) one quaternion update at N = 50, kmax = 5, case 1 takes "
                "about 37 us median in the best public C/GMRES implementation; hexmpc should be under it",
                "issue 4", "as measured", "; ".join(meas),
                "**not met**" if c1 is not None and c1["median_us"] > 37 else "**met**" if c1 is not None else "n/a")


def equilibrium_rows(rep, eq):
    for k in (4, 6, 7):
        d = eq.get(k)
        if d is None:
            continue
        w3 = d.get("w3bar")
        claim = ("Case 4 dynamic equilibrium: w3bar = -11.2 rad/s" if k == 4 else
                 "Case %d: a dynamic equilibrium is used (the paper gives no value)" % k)
        meas = "w3bar %s rad/s, J_de %s N, roll %s deg, pitch %s deg, thrusts %s N (u_max %s N); %s" % (
            f(w3, "%.4g"), f(d.get("j_de"), "%.4g"), f(d.get("phi_deg"), "%.3g"), f(d.get("theta_deg"), "%.3g"),
            "/".join(f(u, "%.3g") for u in d.get("thrusts", [])), f(d.get("u_max"), "%g"), d.get("message", ""))
        if k == 4:
            verdict = ("**close, not equal**: %.2f rad/s from -11.2 (the optimum of Appendix B with drag -gamma "
                       "w3; see the drag note in the paper notes)" % abs(w3 + 11.2)) if isinstance(w3, (int, float)) \
                else "not measured"
        else:
            verdict = "no paper value to compare; recorded for reference"
        rep.add(claim, "Appendix B, Eq. (22)", "hexmpc equilibrium --case %d --json" % k, meas, verdict)


def experiment_rows(rep, available):
    if not available:
        rep.add("Hardware experiment NO: with the six-rotor controller kept after a rotor stops (t ~ 5 s), the "
                "vehicle falls", "Sec. 5.2, Figs. 26-27", "configs/experiment/no.json", "not available "
                "(configs/experiment/no.json was not there when this report was made)", "not measured")
        rep.add("Hardware experiment FTO: switching 0.3 s after the failure, the vehicle keeps its altitude with "
                "yaw rotation and a small circular motion near the target", "Sec. 5.2, Figs. 28-29",
                "configs/experiment/fto.json", "not available", "not measured")
        return
    for name, claim, figs, want_lost in (
            ("experiment-no", "Hardware experiment NO: with the six-rotor controller kept after a rotor stops "
             "(t ~ 5 s), the vehicle falls", "Figs. 26-27", True),
            ("experiment-fto", "Hardware experiment FTO: switching 0.3 s after the failure, the vehicle keeps its "
             "altitude with yaw rotation and a small circular motion near the target", "Figs. 28-29", False)):
        s, st = rep.run(name)
        if s is None:
            rep.add(claim, "Sec. 5.2, " + figs, "configs/experiment/%s.json" % name.split("-")[1],
                    "not available (no summary)", "not measured")
            continue
        ev = s.get("events")
        if not isinstance(ev, dict):
            rep.add(claim, "Sec. 5.2, " + figs, settings_of(s),
                    "%s; the summary has no in-flight failure events (`events`), so the failure response was not "
                    "judged" % status_of(s), "not measured (run: %s)" % status_of(s))
            continue
        lost = get(ev, "after_failure", "lost_control")
        held = get(ev, "hold", "held")
        meas = "%s; failure at t = %s s%s; lost control: %s%s; after it: max altitude drop %s m, max tilt %s deg; " \
               "hold window: held %s, max vertical error %s m, max horizontal error %s m" % (
                   status_of(s), f(get(ev, "failure", "time"), "%g"),
                   ("; switch at t = %s s" % f(get(ev, "controller_switch", "switched_at"), "%g"))
                   if get(ev, "controller_switch") is not None else "",
                   lost, (" (%s)" % get(ev, "after_failure", "lost_control_by")) if lost else "",
                   f(get(ev, "after_failure", "max_altitude_drop")), f(get(ev, "after_failure", "max_tilt_deg")),
                   held, f(get(ev, "hold", "max_vertical_error")), f(get(ev, "hold", "max_horizontal_error")))
        if st is not None and st.get("wz_window_mean") is not None and s.get("status") in ENDED_NORMALLY:
            meas += "; omega_3 over the last %s s %s rad/s" % (f(st.get("window_s"), "%g"), f(st["wz_window_mean"]))
        if want_lost:
            verdict = ("**reproduced** in simulation" if lost is True else
                       "**partly**: control was not lost by hexmpc's limits, but the position was not held"
                       if held is False else "**differs**: control was not lost and the position was held") + \
                " (rule: after_failure.lost_control; else hold.held)"
        else:
            ok = held is True and not lost
            verdict = ("**reproduced** in simulation" if ok else "**differs**") + \
                " (rule: hold.held and not lost_control)"
        rep.add(claim, "Sec. 5.2, " + figs, settings_of(s), meas, verdict)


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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--meta", help="JSON written by reproduce_paper.sh (mode, times, commands)")
    ap.add_argument("--envelope", help="results.csv of the envelope sweep (optional)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reference-bench", help="an earlier bench.json quoted beside the new timing (optional)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    runs = collect(a.work, a.out)
    meta = read_json(a.meta) if a.meta and os.path.isfile(a.meta) else {}
    bench_p = os.path.join(a.work, "bench", "bench.json")
    bench = read_json(bench_p) if os.path.isfile(bench_p) else None
    if bench is not None:
        os.makedirs(os.path.join(a.out, "bench"), exist_ok=True)
        shutil.copyfile(bench_p, os.path.join(a.out, "bench", "bench.json"))
        bc = os.path.join(a.work, "bench", "bench.csv")
        if os.path.isfile(bc):
            shutil.copyfile(bc, os.path.join(a.out, "bench", "bench.csv"))
    eq = {}
    for k in (4, 6, 7):
        p = os.path.join(a.work, "equilibrium", "case%d.json" % k)
        if os.path.isfile(p):
            eq[k] = read_json(p)
            os.makedirs(os.path.join(a.out, "equilibrium"), exist_ok=True)
            shutil.copyfile(p, os.path.join(a.out, "equilibrium", "case%d.json" % k))
    experiment = bool(meta.get("experiment_available"))

    ref = read_json(a.reference_bench) if a.reference_bench and os.path.isfile(a.reference_bench) else None
    rep = Report(runs, a.quick, meta.get("load_start", "?"), ref)
    case_rows(rep)
    specific_rows(rep)
    euler_rows(rep)
    dimension_rows(rep)
    timing_rows(rep, bench)
    equilibrium_rows(rep, eq)
    experiment_rows(rep, experiment)

    L = []
    L.append("# Paper reproduction report")
    L.append("")
    if a.quick:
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
    L.append("## Claims")
    L.append("")
    L.append("| # | claim (paper) | where | run and settings | measured by hexmpc | verdict |")
    L.append("|---|---|---|---|---|---|")
    for i, (claim, src, runs_s, meas, verdict) in enumerate(rep.rows, 1):
        L.append("| %d | %s | %s | %s | %s | %s |" % (i, claim, src, runs_s.replace("|", "/"), meas.replace("|", "/"),
                                                    verdict.replace("|", "/")))
    L.append("")
    L.append("## Runs")
    L.append("")
    L.append("| run | status | final position error [m] | lowest z [m] | max tilt [deg] | max opt. error | "
             "median / p99 update [us] | figures |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name, (s, st) in sorted(runs.items()):
        figs = []
        for kind in ("states", "inputs"):
            p = os.path.join("figures", "%s_%s.png" % (name, kind))
            if os.path.isfile(os.path.join(a.out, p)):
                figs.append("[%s](%s)" % (kind, p))
        L.append("| %s | %s | %s | %s | %s | %s | %s / %s | %s |" % (
            name, status_of(s), f(get(s, "final", "position_error")), f(get(s, "metrics", "min_altitude")),
            f(get(s, "metrics", "max_tilt_deg")), f(get(s, "controller", "max_opt_error")),
            f(get(s, "timing", "update_us", "median"), "%.0f"), f(get(s, "timing", "update_us", "p99"), "%.0f"),
            " ".join(figs) or "-"))
    L.append("")
    if bench is not None:
        L.append("## Benchmark")
        L.append("")
        L.append("`hexmpc bench` (%s); figure: [bench.png](figures/bench.png); data: `bench/bench.json`." % (
            ", ".join("%s %s" % (k, v) for k, v in sorted(bench.get("settings", {}).items()))))
        L.append("")
        L.append("| case | model | runs | statuses | median [us] | p99 [us] | max [us] | q/e median |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in bench.get("results", []):
            L.append("| %s | %s | %s | %s | %.0f | %.0f | %.0f | %s |" % (
                r["scenario"], r["model"], r["runs"], "/".join(sorted(set(r.get("statuses", [])))), r["median_us"],
                r["p99_us"], r["max_us"], f(r.get("ratio_quaternion_over_euler_median"), "%.3f")))
        L.append("")
    if a.envelope and os.path.isfile(a.envelope):
        head, tab = envelope_section(a.envelope)
        L.append("## Recovery envelope (configs/sweeps/envelope.json)")
        L.append("")
        L.append("Beyond the paper: each recommended config from 200 random initial attitudes and body rates "
                 "(|w| <= 3 rad/s). " + head + " Figure: [envelope_recovery.png](figures/envelope_recovery.png).")
        L.append("")
        L.extend(tab)
        L.append("")
    if meta.get("not_available"):
        L.append("## Not available")
        L.append("")
        for x in meta["not_available"]:
            L.append("- %s" % x)
        L.append("")
    L.append("## Files")
    L.append("")
    L.append("- `summaries/<run>.json`: each run's summary.json; `summaries/<run>.stats.json`: figures computed "
             "from its trace by `scripts/paper_report.py` (the traces themselves, ~12 MB each, are not kept here).")
    L.append("- `figures/<run>_states.png`, `figures/<run>_inputs.png`: `scripts/plot_trace.py`; "
             "`figures/bench.png`: `scripts/plot_bench.py`; `figures/envelope_recovery.png`: `scripts/plot_sweep.py`.")
    L.append("- `equilibrium/case<K>.json`: `hexmpc equilibrium --case K --json`; `bench/`: `hexmpc bench`.")
    L.append("")
    with open(os.path.join(a.out, "README.md.tmp"), "w") as fh:
        fh.write("\n".join(L))
    os.replace(os.path.join(a.out, "README.md.tmp"), os.path.join(a.out, "README.md"))
    print("wrote %s (%d claims, %d runs)" % (os.path.join(a.out, "README.md"), len(rep.rows), len(runs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
