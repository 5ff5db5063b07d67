#!/usr/bin/env python3
"""A weight sweep turned into a pandas pivot table: how the final position error of case 1 depends
on the attitude weights (s11 = s12, Table 2) and the input weights (r, Table 3). The sweep is the
CLI's (`hexmpc sweep`): resumable, so a second call re-runs nothing.

    PYTHONPATH=build/python python3 examples/python/sweep_pivot.py --out out/sweep_pivot
"""
import argparse
from pathlib import Path

import pandas as pd

import hexmpc

ROOT = Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="out/sweep_pivot", help="the sweep's directory (results.csv)")
    ap.add_argument("--duration", type=float, default=8.0, help="seconds per run")
    ap.add_argument("--jobs", type=int, default=None, help="runs in parallel (default: the hardware threads)")
    args = ap.parse_args()

    spec = {
        "name": "case1-weights-pivot",
        "base": str(ROOT / "configs" / "recommended" / "case1.json"),
        "set": {"/simulation/duration": args.duration},
        "grid": [
            {"name": "attitude_weight", "pointer": ["/cost/state_weights/10", "/cost/state_weights/11"],
             "values": [10, 50]},
            {"name": "input_weight",
             "pointer": [f"/cost/input_weights/{i}" for i in range(5)], "values": [0.3, 1, 3]},
        ],
    }
    result = hexmpc.sweep(spec, args.out, jobs=args.jobs)
    print(f"{result}: {result.total} runs in {result.results_file}")
    df = result.frame()
    table = df.pivot_table(index="attitude_weight", columns="input_weight", values="final_position_error")
    print("final position error [m] after", args.duration, "s")
    print(table.to_string(float_format=lambda v: f"{v:.4f}"))
    table.to_csv(Path(args.out) / "pivot_final_position_error.csv")
    if table.shape != (2, 3) or table.isna().any().any():
        raise SystemExit("expected a complete 2 x 3 table")


if __name__ == "__main__":
    main()
