"""Shared fixtures of the Python module's tests: the source tree, the CLI built beside the module
(HEXMPC_BINARY, set by ctest), and the CLI's own files to compare the module with."""
import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

SOURCE = Path(os.environ.get("HEXMPC_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("HEXMPC_BINARY", str(SOURCE / "build" / "hexmpc"))

# Columns of measured time: they differ between any two runs.
TIMING_COLUMNS = {"update_us"}


def config(name):
    return str(SOURCE / "configs" / name)


def cli(*args, check=True):
    """Runs the hexmpc command; returns the CompletedProcess (text)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"hexmpc {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def read_trace_csv(path):
    """trace.csv as (columns, rows x columns float array), parsed exactly (shortest round-trip text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def without_timing(summary):
    """A summary without what differs between runs of the same input (timing, wall time) and
    without where its trace went."""
    s = json.loads(json.dumps(summary))
    s.pop("timing", None)
    s.get("trace", {}).pop("file", None)
    return s


@pytest.fixture
def short_case1():
    """Recommended case 1, shortened to 3 s (the rotors stop at t = 0; 3 s covers the start-up and
    the recovery's transient)."""
    return config("recommended/case1.json"), ["/simulation/duration=3"]
