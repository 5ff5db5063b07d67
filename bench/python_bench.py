#!/usr/bin/env python3
"""What the Python module costs over the CLI, measured in one process, interleaved (README:
"hexmpc from Python"; issue 17's targets). Prints medians over --rounds of:

  cli       `hexmpc run SCENARIO --no-trace` as a process (its wall time, start-up included)
  python    hexmpc.run(SCENARIO, trace=False) in this process
  trace     hexmpc.run(SCENARIO) with the trace kept in memory, and the time to read it into
            numpy (RunResult.trace: a dict of views) and into pandas (trace_frame())
  threads   two runs in two threads against the same two in sequence (the GIL is released)

    PYTHONPATH=build/python python3 bench/python_bench.py --hexmpc build/hexmpc --rounds 7
"""
import argparse
import statistics
import subprocess
import threading
import time
from pathlib import Path

import hexmpc

ROOT = Path(__file__).resolve().parents[1]


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hexmpc", default=str(ROOT / "build" / "hexmpc"))
    ap.add_argument("--scenario", default=str(ROOT / "configs" / "recommended" / "case1.json"))
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--out", default="/tmp/hexmpc-python-bench")
    args = ap.parse_args()

    cli, py, py_trace, to_numpy, to_pandas, seq, par = [], [], [], [], [], [], []
    rows = 0
    for _ in range(args.rounds):
        cli.append(timed(lambda: subprocess.run(
            [args.hexmpc, "run", args.scenario, "--no-trace", "--quiet", "--out", args.out], check=True))[0])
        py.append(timed(lambda: hexmpc.run(args.scenario, trace=False))[0])
        dt, r = timed(lambda: hexmpc.run(args.scenario))
        py_trace.append(dt)
        to_numpy.append(timed(lambda: r.trace)[0])
        try:
            to_pandas.append(timed(lambda: r.trace_frame())[0])
        except ImportError:
            pass
        rows = len(r.trace["t"])
        seq.append(timed(lambda: [hexmpc.run(args.scenario, trace=False) for _ in range(2)])[0])

        def two_threads():
            ts = [threading.Thread(target=hexmpc.run, args=(args.scenario,), kwargs={"trace": False}) for _ in range(2)]
            for t in ts:
                t.start()
            for t in ts:
                t.join()

        par.append(timed(two_threads)[0])

    m = statistics.median
    print(f"scenario {args.scenario}, {args.rounds} rounds, medians")
    print(f"  hexmpc run --no-trace (process)      {m(cli) * 1e3:9.1f} ms")
    print(f"  hexmpc.run(trace=False)              {m(py) * 1e3:9.1f} ms   ratio to the CLI {m(py) / m(cli):.3f} "
          f"(per round: {', '.join(f'{p / c:.3f}' for p, c in zip(py, cli))})")
    print(f"  hexmpc.run() with the trace          {m(py_trace) * 1e3:9.1f} ms   ({rows} rows)")
    print(f"  RunResult.trace (numpy views)        {m(to_numpy) * 1e3:9.3f} ms")
    if to_pandas:
        print(f"  trace_frame() (pandas)               {m(to_pandas) * 1e3:9.3f} ms")
    print(f"  two runs in sequence                 {m(seq) * 1e3:9.1f} ms")
    print(f"  two runs in two threads              {m(par) * 1e3:9.1f} ms   speed-up {m(seq) / m(par):.2f}x")


if __name__ == "__main__":
    main()
