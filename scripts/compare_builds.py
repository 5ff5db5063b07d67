#!/usr/bin/env python3
"""Time two builds of hexmpc against each other, interleaved in one run, and report ratios.

Speed comparisons on a shared machine only mean something as ratios measured side by side: this
runs the baseline and the candidate alternately (A B, B A, A B, ...) for a number of rounds and
reports, per benchmark, the median over rounds of each build and candidate / baseline, and the
same for the fastest round of each (best of): on a machine whose speed switches between phases
(this VM runs either about 1.4x slower or not, for seconds to minutes), the medians may compare a
slow phase of one build with a fast phase of the other; the best-of ratio compares fast with fast.

  # Google Benchmark microbenchmarks (bench/microbench.cpp) of two build trees:
  scripts/compare_builds.py microbench OLD/hexmpc_microbench NEW/hexmpc_microbench \\
      --filter 'BM_Update/quaternion' --rounds 5 --out out/compare/micro

  # hexmpc bench (closed-loop time per update) of two binaries on the same scenarios:
  scripts/compare_builds.py bench OLD/hexmpc NEW/hexmpc --rounds 3 --out out/compare/bench \\
      -- configs/recommended/case1.json --models quaternion --duration 20

Writes OUT/comparison.csv (one row per benchmark) and OUT/comparison.md, and prints the table.
The raw output of every run is kept under OUT/raw/.
"""
import argparse
import csv
import json
import os
import platform
import statistics
import subprocess
import sys


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def run_microbench(binary, flt, min_time, path):
    cmd = [binary, "--benchmark_format=json", f"--benchmark_min_time={min_time}", f"--benchmark_out={path}"]
    if flt:
        cmd.append(f"--benchmark_filter={flt}")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        data = json.load(f)
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
    out = {}
    for b in data["benchmarks"]:
        if b.get("error_occurred"):
            continue
        out[b["name"]] = b["real_time"] * scale[b["time_unit"]]
    return out


def run_bench(binary, args, path, notes):
    subprocess.run([binary, "bench", *args, "--repeat", "1", "--out", path], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(path, "bench.json")) as f:
        data = json.load(f)
    out = {}
    for r in data["results"]:
        name = f'{r["scenario"]} {r["model"]}'
        out[name] = r["median_us"]
        notes.setdefault(name, set()).add(f'{"|".join(r["statuses"])}, {r["updates_run"]} updates')
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                usage="%(prog)s {microbench,bench} BASELINE CANDIDATE [options] [-- BENCH_ARGS...]")
    p.add_argument("kind", choices=["microbench", "bench"], help="what to run")
    p.add_argument("baseline", help="the baseline binary")
    p.add_argument("candidate", help="the candidate binary")
    p.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    p.add_argument("--filter", default="", help="microbench: --benchmark_filter regex")
    p.add_argument("--min-time", type=float, default=0.2, help="microbench: --benchmark_min_time per benchmark [s]")
    p.add_argument("--out", required=True, help="output directory")
    argv = sys.argv[1:]
    bench_args = []
    if "--" in argv:  # bench: everything after -- goes to hexmpc bench
        i = argv.index("--")
        argv, bench_args = argv[:i], argv[i + 1:]
    a = p.parse_args(argv)
    a.bench_args = bench_args
    if a.kind == "bench" and not bench_args:
        p.error("bench: give the arguments of hexmpc bench after --")
    if a.rounds < 1:
        p.error("--rounds must be at least 1")
    for b in (a.baseline, a.candidate):
        if not os.access(b, os.X_OK):
            p.error(f"{b}: not an executable file")
    os.makedirs(os.path.join(a.out, "raw"), exist_ok=True)
    times = {"baseline": {}, "candidate": {}}
    notes = {"baseline": {}, "candidate": {}}  # bench: status and updates run, per benchmark
    builds = [("baseline", a.baseline), ("candidate", a.candidate)]
    for r in range(a.rounds):
        for label, binary in builds if r % 2 == 0 else builds[::-1]:
            raw = os.path.join(a.out, "raw", f"round{r + 1}-{label}")
            if a.kind == "microbench":
                got = run_microbench(binary, a.filter, a.min_time, raw + ".json")
            else:
                got = run_bench(binary, a.bench_args, raw, notes[label])
            for name, t in got.items():
                times[label].setdefault(name, []).append(t)
            print(f"round {r + 1}/{a.rounds} {label}: {len(got)} results", file=sys.stderr)
    names = sorted(set(times["baseline"]) | set(times["candidate"]))
    rows = []
    for n in names:
        base, cand = times["baseline"].get(n, []), times["candidate"].get(n, [])
        mb = statistics.median(base) if base else float("nan")
        mc = statistics.median(cand) if cand else float("nan")
        bb = min(base) if base else float("nan")
        bc = min(cand) if cand else float("nan")
        rows.append({"benchmark": n, "baseline_us": mb, "candidate_us": mc, "ratio": mc / mb if base and cand else float("nan"),
                     "baseline_best_us": bb, "candidate_best_us": bc,
                     "best_ratio": bc / bb if base and cand else float("nan"),
                     "rounds_baseline": len(base), "rounds_candidate": len(cand),
                     "runs_baseline": "; ".join(sorted(notes["baseline"].get(n, []))),
                     "runs_candidate": "; ".join(sorted(notes["candidate"].get(n, [])))})
    with open(os.path.join(a.out, "comparison.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["benchmark"])
        w.writeheader()
        w.writerows(rows)
    lines = [f"{a.kind}: {a.rounds} interleaved rounds; baseline `{a.baseline}`, candidate `{a.candidate}`; "
             f"CPU {cpu_model()}; load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}.", "",
             "| benchmark | baseline median [us] | candidate median [us] | candidate / baseline |"
             " baseline best [us] | candidate best [us] | best / best |"
             + (" baseline runs | candidate runs |" if a.kind == "bench" else ""),
             "|---|---|---|---|---|---|---|" + ("---|---|" if a.kind == "bench" else "")]
    for r in rows:
        line = (f'| {r["benchmark"]} | {r["baseline_us"]:.3f} | {r["candidate_us"]:.3f} | {r["ratio"]:.3f} |'
                f' {r["baseline_best_us"]:.3f} | {r["candidate_best_us"]:.3f} | {r["best_ratio"]:.3f} |')
        if a.kind == "bench":
            line += f' {r["runs_baseline"]} | {r["runs_candidate"]} |'
        lines.append(line)
    with open(os.path.join(a.out, "comparison.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
