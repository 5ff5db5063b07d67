"""The claims of Sec. 4.2 about the seven failure cases, judged on hexmpc's runs: recovery, the rotors'
use, yaw, roll and altitude; the Euler-angle model's singularity and the decision dimension dim U.
Used by scripts/paper_report.py."""
import math

import numpy as np
from _plotcommon import get
from _paper_format import ENDED_NORMALLY, PAPER_CASES, TWO_PI, f, in_2pi, settings_of, status_of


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
    """The claims of Sec. 4.2 about particular cases, in the paper's order."""
    case1_rotor_row(rep)
    case2_vs_case1_row(rep)
    yaw_spin_rows(rep)
    roll_rows(rep)


def case1_rotor_row(rep):
    """Case 1: rotors 1, 2, 4, 5 carry it, rotor 3 sometimes used."""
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


def excerpt_rms_diff(e1, e2, keys):
    """RMS over the excerpts' common samples of the difference (run 1 - run 2) of the vector of columns
    `keys`, and the RMS of run 1's vector."""
    a = np.array([[v if v is not None else np.nan for v in e1[k]] for k in keys])
    b = np.array([[v if v is not None else np.nan for v in e2[k]] for k in keys])
    m = min(a.shape[1], b.shape[1])
    d = a[:, :m] - b[:, :m]
    return float(np.sqrt(np.nanmean(np.sum(d ** 2, axis=0)))), float(np.sqrt(np.nanmean(np.sum(a[:, :m] ** 2, axis=0))))


def case2_vs_case1_row(rep):
    """Case 2 vs case 1: the same closed-loop responses but for yaw (RMS differences of the excerpts)."""
    n1, s1, st1 = rep.best_run(1)
    n2, s2, st2 = rep.best_run(2)
    if st1 is not None and st2 is not None:
        e1, e2 = st1["excerpt"], st2["excerpt"]
        dp, p1 = excerpt_rms_diff(e1, e2, ("x", "y", "z"))
        da, a1 = excerpt_rms_diff(e1, e2, ("roll", "pitch"))
        dy, _ = excerpt_rms_diff(e1, e2, ("yaw",))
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


def yaw_spin_rows(rep):
    """Cases 3 and 5: yaw spins up and w3 settles to a constant."""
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


def roll_rows(rep):
    """Cases 4, 6, 7: roll settles at +-2 pi; case 4's altitude transient; yaw rate reference; case 7's fall."""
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
            case4_altitude_row(rep, s, st)
        yaw_rate_reference_row(rep, k, s, st)
        if k == 7:
            case7_fall_row(rep, s, st)


def case4_altitude_row(rep, s, st):
    """Case 4: z reaches about -20 m in the transient, then the position converges."""
    zmin, zt = st.get("z_min"), st.get("z_min_t")
    fz = get(s, "final", "position", default=[None] * 3)[2]
    ok = zmin is not None and -25.0 <= zmin <= -15.0
    rep.add("Case 4: z reaches about -20 m in the transient; the position converges to 0 with a slight "
            "residual error in z", "Sec. 4.2, Fig. 16", settings_of(s),
            "lowest z %s m at t = %s s; final z %s m, final horizontal error %s m" % (
                f(zmin), f(zt), f(fz), f(math.hypot(*get(s, "final", "position", default=[0, 0, 0])[:2]))),
            ("**reproduced**" if ok else "**differs**") + " (rule: lowest z within -20 +- 5 m)")


def yaw_rate_reference_row(rep, k, s, st):
    """Case k's yaw rate against the reference (22)'s w3bar, when the run had one."""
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


def case7_fall_row(rep, s, st):
    """Case 7: started level and at rest, the vehicle tilts and falls at once, then is controlled."""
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
