#!/usr/bin/env python3
"""Tests of scripts/plot_trace.py, plot_sweep.py and plot_bench.py on small generated inputs, of the
robustness and detection reports on the committed results (and, given
a hexmpc binary, on a real 50 ms trace): each writes non-empty PNGs of the documented pixel size and
PDFs with TrueType (not Type 3) fonts; diverged, NaN-holding and summary-less traces are handled.

    python3 tests/scripts/test_plot_scripts.py SOURCE_DIR [HEXMPC_BINARY]

Prints 'N passed, N failed' and exits 1 on any failure (77 if matplotlib is missing).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

src = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
hexmpc = sys.argv[2] if len(sys.argv) > 2 else None
sys.path.insert(0, os.path.join(src, "scripts"))
import _plotcommon as pc  # noqa: E402  (exits 77 without matplotlib)

np = pc.np
passed, failed = 0, 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print("ok   %s" % name)
    else:
        failed += 1
        print("FAIL %s %s" % (name, detail))


def run(script, *args, expect=0):
    p = subprocess.run([sys.executable, os.path.join(src, "scripts", script)] + list(args),
                       capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout)
        print(p.stderr)
    return p


def png_ok(name, path, size):
    ok = os.path.isfile(path) and os.path.getsize(path) > 5000
    dims = pc.png_size(path) if ok else None
    check(name + ": " + os.path.basename(path) + " is a %dx%d PNG" % size, ok and dims == size, "got %s" % (dims,))


def pdf_ok(name, path):
    ok = os.path.isfile(path) and os.path.getsize(path) > 2000
    data = open(path, "rb").read() if ok else b""
    # pdf.fonttype 42: fonts embedded as TrueType (FontFile2 streams), no Type 3 fonts.
    check(name + ": " + os.path.basename(path) + " is a PDF with embedded TrueType fonts",
          ok and data.startswith(b"%PDF") and b"/FontFile2" in data and b"/Type3" not in data)


COLS = ["t", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "q0", "q1", "q2", "q3", "roll", "pitch", "yaw"] + \
    ["u%d" % i for i in range(1, 7)] + ["u%d_cmd" % i for i in range(1, 7)] + \
    ["u%d_dummy" % i for i in range(1, 7)] + ["opt_error", "update_us"]


def make_trace(d, n=2001, status="recovered", nan_from=None, case=4, stopped=(1, 6), summary=True, events=None):
    os.makedirs(d, exist_ok=True)
    t = np.arange(n) * 1e-3
    a = np.zeros((n, len(COLS)))
    c = {k: i for i, k in enumerate(COLS)}
    a[:, c["t"]] = t
    a[:, c["x"]] = np.sin(t)
    a[:, c["z"]] = -20 * np.sin(t) * np.exp(-t)
    ang = 3 * math.pi * t / t[-1]          # roll turns through 3 pi (wraps twice)
    a[:, c["q0"]] = np.cos(ang / 2)
    a[:, c["q1"]] = np.sin(ang / 2)
    a[:, c["roll"]] = np.arctan2(np.sin(ang), np.cos(ang))
    a[:, c["yaw"]] = np.arctan2(np.sin(-5 * t), np.cos(-5 * t))
    a[:, c["wz"]] = -5
    for i in range(1, 7):
        if i in stopped:
            continue
        u = 4 + 3 * np.sin(3 * t + i)
        a[:, c["u%d_cmd" % i]] = u
        a[:, c["u%d" % i]] = np.clip(u, 0.1046, 6.5)
    a[:, c["opt_error"]] = 1e-3 * np.exp(-t)
    a[:, c["update_us"]] = 150 + 20 * np.random.default_rng(1).random(n)
    if nan_from is not None:
        a[nan_from:, c["x"]:] = np.nan
    with open(os.path.join(d, "trace.csv"), "w") as f:
        f.write(",".join(COLS) + "\n")
        np.savetxt(f, a, delimiter=",", fmt="%.17g")
    if summary:
        s = {"status": status, "message": "" if status == "recovered" else "C/GMRES update at t = 1.5: residual_limit",
             "ended_at": {"t": float(t[-1])}, "final": {"position_error": 0.5, "t": float(t[-1])},
             "controller": {"yaw_rate_reference": {"w3bar": -11.2, "t_mid": 2.0}},
             "scenario": {"name": "synthetic-case%d" % case,
                          "failure": {"case": case, "stopped_rotors": list(stopped), "stopped_thrust": "zero"},
                          "airframe": {"u_min": 0.1046, "u_max": 12},
                          "controller": {"type": "cgmres", "model": "quaternion", "N": 50, "T_f": 1.0, "alpha": 0.5,
                                         "dt": 0.001, "zeta": 1000, "kmax": 5, "preconditioner": "stage_block",
                                         "bounds": "dummy", "residual_limit": 1000},
                          "cost": {"input_reference": [0, 3.9, 3.9, 3.9, 3.9, 0]},
                          "simulation": {"duration": 2.0, "recovery": {"window": 0.5}}}}
        if events:
            s["events"] = events
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(s, f)
    return os.path.join(d, "trace.csv")


def test_trace(tmp):
    tr = make_trace(os.path.join(tmp, "ok"))
    p = run("plot_trace.py", tr, "--out", os.path.join(tmp, "figs"))
    check("plot_trace: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_trace", os.path.join(tmp, "figs", "synthetic-case4_states.png"), (800, 1000))
    png_ok("plot_trace", os.path.join(tmp, "figs", "synthetic-case4_inputs.png"), (900, 1000))
    pdf_ok("plot_trace", os.path.join(tmp, "figs", "synthetic-case4_states.pdf"))
    pdf_ok("plot_trace", os.path.join(tmp, "figs", "synthetic-case4_inputs.pdf"))
    # Ended early with NaN rows, as a diverged run's summary says.
    tr = make_trace(os.path.join(tmp, "div"), n=1501, status="diverged", nan_from=1400, case=1, stopped=(6,))
    p = run("plot_trace.py", tr, "--formats", "png", "--name", "div")
    check("plot_trace diverged+NaN: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_trace diverged", os.path.join(tmp, "div", "div_states.png"), (800, 1000))
    check("plot_trace diverged: no PDF when --formats png", not os.path.exists(os.path.join(tmp, "div", "div_states.pdf")))
    # NaN although the summary says recovered: plotted, with a warning.
    tr = make_trace(os.path.join(tmp, "bad"), n=800, status="recovered", nan_from=700)
    p = run("plot_trace.py", tr, "--formats", "png")
    check("plot_trace NaN vs summary: exit 0 and a warning", p.returncode == 0 and "disagree" in p.stderr, p.stderr)
    # No summary: still plotted, stopped rotors inferred.
    tr = make_trace(os.path.join(tmp, "nosum"), n=500, summary=False)
    p = run("plot_trace.py", tr, "--formats", "png", "--name", "x")
    check("plot_trace without summary: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_trace without summary", os.path.join(tmp, "nosum", "x_inputs.png"), (900, 1000))
    # In-flight failure events (Sec. 5).
    ev = {"failure": {"time": 0.5, "rotors": [6]}, "controller_switch": {"switched_at": 0.8},
          "after_failure": {"lost_control": False}, "hold": {"held": True}}
    tr = make_trace(os.path.join(tmp, "ev"), n=1200, case=1, stopped=(6,), events=ev)
    p = run("plot_trace.py", tr, "--formats", "png")
    check("plot_trace with failure events: exit 0", p.returncode == 0, p.stderr)
    # The title gives the switched-to controller's alpha (controller_switch.alpha), not only /controller/alpha.
    import plot_trace  # noqa: E402
    with open(os.path.join(tmp, "ev", "summary.json")) as f:
        summary = json.load(f)
    summary["scenario"]["controller_switch"] = {"time": 0.8, "delay": 0.3, "alpha": 5}
    _, lines, _ = plot_trace.describe(summary, tr)
    title = " ".join(lines)
    check("plot_trace title: the switch's alpha", "alpha = 0.5 (5 after the switch at t = 0.8 s)" in title, title)
    summary["scenario"]["controller_switch"]["alpha"] = 0.5
    _, lines, _ = plot_trace.describe(summary, tr)
    check("plot_trace title: one alpha when the switch keeps it", "after the switch" not in " ".join(lines), " ".join(lines))
    # Errors: a missing file, a file that is not a trace.
    p = run("plot_trace.py", os.path.join(tmp, "none.csv"), expect=1)
    check("plot_trace missing file: non-zero exit", p.returncode != 0)
    with open(os.path.join(tmp, "junk.csv"), "w") as f:
        f.write("a,b\n1,2\n")
    p = run("plot_trace.py", os.path.join(tmp, "junk.csv"), expect=1)
    check("plot_trace not a trace: non-zero exit", p.returncode != 0)


def test_real_trace(tmp):
    if not hexmpc:
        return
    d = os.path.join(tmp, "real")
    r = subprocess.run([hexmpc, "run", os.path.join(src, "configs", "recommended", "case1.json"), "--out", d,
                        "--quiet", "--set", "/simulation/duration=0.05"], capture_output=True, text=True)
    check("hexmpc run (50 ms) for a real trace", r.returncode == 0, r.stderr)
    p = run("plot_trace.py", os.path.join(d, "trace.csv"), "--formats", "png")
    check("plot_trace on a real trace: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_trace real", os.path.join(d, "recommended-case1_states.png"), (800, 1000))
    png_ok("plot_trace real", os.path.join(d, "recommended-case1_inputs.png"), (900, 1000))


def test_sweep(tmp):
    d = os.path.join(tmp, "grid")
    os.makedirs(d)
    head = "id,seed,attitude_weight,input_weight,status,message,t_end,final_position_error,recovered\n"
    with open(os.path.join(d, "results.csv"), "w") as f:
        f.write(head)
        k = 0
        for a in (5, 25, 100):
            for b in (0.3, 1, 3):
                st = ["recovered", "diverged", "not_recovered"][k % 3]
                f.write("%016x,1,%s,%s,%s,,%s,%s,%s\n" % (k, a, b, st, 2.0 if st != "diverged" else 0.7,
                                                         0.01 * (k + 1), "true" if st == "recovered" else "false"))
                k += 1
        f.write("torn,1,5")  # a torn last line, as a killed sweep leaves
    with open(os.path.join(d, "sweep.json"), "w") as f:
        json.dump({"sweep": "grid", "parameter_columns": ["attitude_weight", "input_weight"], "total_runs": 9,
                   "runs_in_shard": 9}, f)
    p = run("plot_sweep.py", os.path.join(d, "results.csv"))
    check("plot_sweep grid: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_sweep", os.path.join(d, "grid_heatmap.png"), (1100, 500))
    pdf_ok("plot_sweep", os.path.join(d, "grid_heatmap.pdf"))
    # Envelope-like: scenarios x random quaternions, incomplete.
    d = os.path.join(tmp, "env")
    os.makedirs(d)
    rng = np.random.default_rng(2)
    with open(os.path.join(d, "results.csv"), "w") as f:
        f.write("id,seed,scenario,quaternion/0,quaternion/1,quaternion/2,quaternion/3,status,message,t_end\n")
        for s in ("case1", "case2", "case3"):
            for k in range(40):
                q = rng.normal(size=4)
                q /= np.linalg.norm(q)
                st = "recovered" if rng.random() < 0.8 else "diverged"
                f.write("%s%d,1,%s,%s,%s,,%s\n" % (s, k, s, ",".join("%.6f" % v for v in q), st, 20))
    with open(os.path.join(d, "sweep.json"), "w") as f:
        json.dump({"sweep": "env", "parameter_columns": ["scenario", "quaternion/0", "quaternion/1", "quaternion/2",
                                                         "quaternion/3"], "total_runs": 200}, f)
    p = run("plot_sweep.py", os.path.join(d, "results.csv"), "--formats", "png")
    check("plot_sweep envelope: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_sweep", os.path.join(d, "env_recovery.png"), (1100, 550))


def test_bench(tmp):
    d = os.path.join(tmp, "bench")
    os.makedirs(d)
    rows = []
    for c in ("case1", "case2"):
        for m, base in (("quaternion", 150.0), ("euler", 170.0)):
            ps = [0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99, 0.999, 1.0]
            us = [base * (0.8 + 0.6 * p) for p in ps]
            us[-1] = 3000.0
            rows.append({"scenario": c, "model": m, "runs": 1, "statuses": ["recovered"], "updates_timed": 100,
                         "median_us": us[6], "mean_us": us[6], "p99_us": us[10], "max_us": us[-1], "dt": 0.001,
                         "ratio_quaternion_over_euler_median": 150.0 / 170.0,
                         "quantiles_us": {"p": ps, "us": us}})
    with open(os.path.join(d, "bench.json"), "w") as f:
        json.dump({"results": rows, "settings": {"repeat": 1, "duration": 1, "warmup": 10}, "software": {}}, f)
    p = run("plot_bench.py", d)
    check("plot_bench json: exit 0", p.returncode == 0, p.stderr)
    png_ok("plot_bench", os.path.join(d, "bench.png"), (1100, 500))
    pdf_ok("plot_bench", os.path.join(d, "bench.pdf"))
    # The committed bench.csv (no quantiles).
    csvp = os.path.join(src, "results", "bench", "bench.csv")
    if os.path.isfile(csvp):
        p = run("plot_bench.py", csvp, "--out", os.path.join(tmp, "bench_csv"), "--formats", "png")
        check("plot_bench csv: exit 0", p.returncode == 0, p.stderr)
        png_ok("plot_bench csv", os.path.join(tmp, "bench_csv", "bench.png"), (1100, 500))


def test_robustness(tmp):
    # The committed plant-mismatch sweeps (results/robustness), without their traces.
    sweeps = os.path.join(src, "results", "robustness")
    if not os.path.isfile(os.path.join(sweeps, "robustness_mass_inertia", "results.csv")):
        return
    out = os.path.join(tmp, "robustness")
    readme = os.path.join(tmp, "README.md")
    with open(readme, "w") as f:
        f.write("before\n<!-- tables: begin -->\nold\n<!-- tables: end -->\nafter\n")
    p = run("robustness_report.py", sweeps, "--out", out, "--readme", readme)
    check("robustness_report: exit 0", p.returncode == 0, p.stderr)
    png_ok("robustness_report", os.path.join(out, "robustness.png"), (1600, 950))
    text = open(readme).read()
    check("robustness_report --readme: replaces the block only",
          text.startswith("before\n<!-- tables: begin -->\n") and text.endswith("<!-- tables: end -->\nafter\n")
          and "old" not in text and "### (a)" in text)
    # The (a) totals agree with a count of the CSV.
    with open(os.path.join(sweeps, "robustness_mass_inertia", "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    k = sum(r["status"] == "recovered" for r in rows)
    check("robustness_report: (a) total is the CSV's count", "| all | %d | %d/%d = " % (len(rows), k, len(rows)) in text,
          "expected %d/%d" % (k, len(rows)))
    p = run("robustness_report.py", sweeps, "--out", out, "--readme", os.path.join(tmp, "missing.md"), expect=1)
    check("robustness_report: a missing README is an error", p.returncode != 0)


def test_detection(tmp):
    # The committed detection sweeps (results/detection): every table the report prints from them
    # is the one results/detection/README.md shows, and the ESC (b) count agrees with the CSV.
    d = os.path.join(src, "results", "detection")
    if not os.path.isfile(os.path.join(d, "hover_sets_esc", "results.csv")):
        return
    p = run("detection_report.py", d)
    check("detection_report: exit 0", p.returncode == 0, p.stderr)
    readme = open(os.path.join(d, "README.md")).read()
    tables, block = [], []
    for line in p.stdout.splitlines() + [""]:
        if line.startswith("|"):
            block.append(line)
        elif block:
            tables.append("\n".join(block))
            block = []
    stale = [t.splitlines()[2] for t in tables if t not in readme]
    check("detection_report: its %d tables are the README's" % len(tables), tables and not stale,
          "not in the README: %s" % stale[:3])
    with open(os.path.join(d, "hover_sets_esc", "results.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["detector"] == "esc"]
    right = sum(r["detection_correct"] == "true" for r in rows)
    check("detection_report: the ESC detector's (b) isolations are the CSV's", right == 111 and len(rows) == 111,
          "%d of %d" % (right, len(rows)))


def main():
    tmp = tempfile.mkdtemp(prefix="hexmpc-plot-test.")
    try:
        test_trace(tmp)
        test_real_trace(tmp)
        test_sweep(tmp)
        test_bench(tmp)
        test_robustness(tmp)
        test_detection(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
