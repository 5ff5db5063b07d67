"""Shared helpers of scripts/plot_*.py: finding matplotlib, reading hexmpc outputs, saving figures.

Only the Python standard library, numpy and matplotlib (Debian 12: python3-numpy, python3-matplotlib,
installed by scripts/setup.sh). Importing this module makes sure matplotlib can be imported: when the
running interpreter has none (e.g. a pyenv or venv python3 first on PATH) and Debian's /usr/bin/python3
exists, the script re-executes itself with /usr/bin/python3; otherwise it exits with code 77, which the
ctest tests treat as "skipped".
"""
import csv
import json
import math
import os
import sys

EXIT_NO_MATPLOTLIB = 77
SYSTEM_PYTHON = "/usr/bin/python3"


def _ensure_matplotlib():
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
        return
    except ImportError as e:
        missing = str(e)
    here = os.path.realpath(sys.executable or "")
    if (os.path.exists(SYSTEM_PYTHON) and here != os.path.realpath(SYSTEM_PYTHON)
            and not os.environ.get("HEXMPC_PLOT_REEXEC")):
        os.environ["HEXMPC_PLOT_REEXEC"] = "1"
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
    sys.stderr.write("%s: needs numpy and matplotlib (%s); on Debian: apt-get install python3-numpy "
                     "python3-matplotlib (scripts/setup.sh does)\n" % (os.path.basename(sys.argv[0]), missing))
    sys.exit(EXIT_NO_MATPLOTLIB)


_ensure_matplotlib()

import matplotlib  # noqa: E402

matplotlib.use("Agg")
matplotlib.rcParams.update({
    "pdf.fonttype": 42,   # embed TrueType fonts in PDFs (no Type 3)
    "ps.fonttype": 42,
    "savefig.dpi": 100,
    "figure.dpi": 100,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "path.simplify": True,
    "path.simplify_threshold": 0.5,
    "agg.path.chunksize": 10000,
})
import matplotlib.pyplot as plt  # noqa: E402,F401
import numpy as np  # noqa: E402

OK_STATUSES = ("recovered", "completed", "not_recovered")
STATUS_COLOURS = {
    "recovered": "#2a9d3f",
    "completed": "#2a9d3f",
    "not_recovered": "#e0a030",
    "diverged": "#c0392b",
    "singular": "#8e44ad",
    "integrator_failed": "#555555",
    "interrupted": "#999999",
    "input_error": "#cccccc",
    "output_error": "#cccccc",
    "error": "#cccccc",
}


def status_colour(status):
    return STATUS_COLOURS.get(status, "#bbbbbb")


def unwrap_finite(a):
    """np.unwrap over the finite samples; non-finite samples stay NaN."""
    out = np.full_like(a, np.nan)
    ok = np.isfinite(a)
    if ok.any():
        out[ok] = np.unwrap(a[ok])
    return out


def get(d, *keys, default=None):
    """d[k1][k2]... of nested JSON objects, or default where a key is missing."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_csv_rows(path):
    """Rows of a CSV file as dicts (a torn last line, as a killed sweep may leave, is dropped)."""
    with open(path, newline="") as f:
        text = f.read()
    lines = text.splitlines()
    if text and not text.endswith("\n") and len(lines) > 1:
        lines = lines[:-1]
    reader = csv.DictReader(lines)
    rows = [r for r in reader if None not in r.values() and None not in r]
    return reader.fieldnames or [], rows


def to_float(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def save(fig, out_dir, stem, formats, quiet=False):
    """Writes out_dir/stem.<fmt> for each format, at the figure's own size (no tight bbox, so the
    PNG's pixel size is figsize x dpi exactly). Returns the paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for fmt in formats:
        p = os.path.join(out_dir, "%s.%s" % (stem, fmt))
        tmp = p + ".tmp"
        fig.savefig(tmp, format=fmt, metadata=({"CreationDate": None} if fmt == "pdf" else None))
        os.replace(tmp, p)
        paths.append(p)
        if not quiet:
            print("wrote %s" % p)
    plt.close(fig)
    return paths


def png_size(path):
    """(width, height) from a PNG's IHDR chunk."""
    import struct
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise ValueError("%s: not a PNG" % path)
    return struct.unpack(">II", head[16:24])


def parse_formats(s):
    fmts = [f.strip().lower() for f in s.split(",") if f.strip()]
    for f in fmts:
        if f not in ("png", "pdf", "svg"):
            raise SystemExit("--formats: expected png, pdf and/or svg, got %r" % f)
    return fmts
