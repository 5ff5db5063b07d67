"""hexmpc.sweep: the CLI's sweep, its results table and its resume."""
import csv

import numpy as np
import pytest

import hexmpc
from conftest import cli, config

SPEC = {
    "name": "py-sweep",
    "base": config("recommended/case1.json"),
    "set": {"/simulation/duration": 1.0},
    "grid": [{"name": "kmax", "pointer": "/controller/kmax", "values": [2, 4]}],
}
TIMING = {"update_us_median", "update_us_p99", "update_us_max", "update_us_p999", "largest_update_path",
          "wall_s"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_sweep_matches_the_cli_and_resumes(tmp_path):
    spec_file = tmp_path / "spec.json"
    import json
    spec_file.write_text(json.dumps(SPEC))
    cli("sweep", spec_file, "--out", tmp_path / "cli", "--jobs", "2", "--quiet")
    r = hexmpc.sweep(SPEC, tmp_path / "py", jobs=2)
    assert (r.total, r.ran, r.skipped, r.errors) == (2, 2, 0, 0)
    a = sorted(read_csv(tmp_path / "cli" / "results.csv"), key=lambda row: row["id"])
    b = sorted(read_csv(r.results_file), key=lambda row: row["id"])
    assert [k for k in a[0]] == [k for k in b[0]]
    timing = {k for k in a[0] if k in TIMING or "_us" in k or k.endswith("wall_s")}
    for x, y in zip(a, b):
        assert {k: v for k, v in x.items() if k not in timing} == {k: v for k, v in y.items() if k not in timing}

    table = r.table
    assert table["kmax"].dtype == np.float64 and sorted(table["kmax"]) == [2.0, 4.0]
    assert table["status"].dtype == object and set(table["status"]) == {"not_recovered"}  # 1 s runs

    again = hexmpc.sweep(SPEC, tmp_path / "py", jobs=2)
    assert (again.ran, again.skipped) == (0, 2)
    assert len(again.table["id"]) == 2


def test_sweep_frame_and_errors(tmp_path):
    pandas = pytest.importorskip("pandas")
    r = hexmpc.sweep(SPEC, tmp_path / "py", jobs=1, shard=(1, 2))
    assert r.selected == 1 and r.ran == 1
    assert isinstance(r.frame(), pandas.DataFrame) and len(r.frame()) == 1
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.sweep(dict(SPEC, grid=[{"pointer": "/controller/kmax", "values": "x"}]), tmp_path / "bad")
    assert e.value.file == "<dict>" and e.value.path.startswith("/grid/0")
    assert not (tmp_path / "bad").exists()
    with pytest.raises(hexmpc.InputError, match="shard"):
        hexmpc.sweep(SPEC, tmp_path / "bad", shard=(3, 2))
