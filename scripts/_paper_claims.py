"""The claims of the paper report beyond the cases' behaviour: the time per update (Sec. 4.2, 6) and the
project's target, the dynamic equilibria (Appendix B) and the hardware experiments (Sec. 5.2).
Used by scripts/paper_report.py."""
from _plotcommon import get
from _paper_format import ENDED_NORMALLY, f, settings_of, status_of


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
