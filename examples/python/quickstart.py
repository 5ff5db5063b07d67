#!/usr/bin/env python3
"""Quickstart: run the paper's case 1 (rotor 6 stopped) with the recommended settings and plot the
position. Run from anywhere once the module is built:

    PYTHONPATH=build/python python3 examples/python/quickstart.py --out out/quickstart
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: write a PNG, open no window
import matplotlib.pyplot as plt  # noqa: E402

import hexmpc  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=str(ROOT / "configs" / "recommended" / "case1.json"))
    ap.add_argument("--out", default="out/quickstart", help="directory for position.png")
    args = ap.parse_args()

    r = hexmpc.run(args.scenario)
    m = r.summary["metrics"]["final_window"]
    print(f"{r.name}: {r.status}; over the last 2 s: horizontal error <= {m['max_horizontal_error']:.3f} m, "
          f"vertical <= {m['max_vertical_error']:.3f} m; median update "
          f"{r.summary['timing']['update_us']['median']:.1f} us")

    tr = r.trace  # {column: numpy array}, views of the run's buffer
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for c in ("x", "y", "z"):
        ax.plot(tr["t"], tr[c], label=c)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position [m]")
    ax.set_title(f"{r.name}: {r.status}")
    ax.legend()
    ax.grid(True, alpha=0.3)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out / "position.png", dpi=120)
    print(f"wrote {out / 'position.png'}")
    if r.status != "recovered":
        raise SystemExit(f"expected case 1 to recover, got {r.status}")


if __name__ == "__main__":
    main()
