"""Formatting of the paper report's numbers and runs, and the claims table it fills (Report); shared by
scripts/paper_report.py, _paper_cases.py and _paper_claims.py."""
import math

from _plotcommon import get

PAPER_CASES = range(1, 8)
ENDED_NORMALLY = ("recovered", "not_recovered", "completed")
TWO_PI = 2.0 * math.pi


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
