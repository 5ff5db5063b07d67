"""hexmpc.run and hexmpc.validate against the CLI's files for the same scenario."""
import json

import numpy as np
import pytest

import hexmpc
from conftest import TIMING_COLUMNS, cli, config, read_trace_csv, without_timing


def test_run_matches_the_cli_files(tmp_path, short_case1):
    scenario, sets = short_case1
    cli("run", scenario, "--out", tmp_path / "cli", "--quiet", *[a for s in sets for a in ("--set", s)])
    columns, rows = read_trace_csv(tmp_path / "cli" / "trace.csv")
    with open(tmp_path / "cli" / "summary.json") as f:
        cli_summary = json.load(f)

    r = hexmpc.run(scenario, set=sets)
    assert r.status == cli_summary["status"]
    assert r.columns == columns
    assert r.trace_array.shape == rows.shape
    for i, c in enumerate(columns):
        if c not in TIMING_COLUMNS:
            np.testing.assert_array_equal(r.trace[c], rows[:, i], err_msg=c)
    assert without_timing(r.summary) == without_timing(cli_summary)
    assert r.summary["trace"]["file"] is None
    assert r.summary["trace"]["rows"] == rows.shape[0]


def test_run_with_out_writes_what_the_cli_writes(tmp_path, short_case1):
    scenario, sets = short_case1
    cli("run", scenario, "--out", tmp_path / "cli", "--quiet", *[a for s in sets for a in ("--set", s)])
    r = hexmpc.run(scenario, set=sets, out=tmp_path / "py")
    assert r.out_dir == str(tmp_path / "py")
    cli_cols, cli_rows = read_trace_csv(tmp_path / "cli" / "trace.csv")
    py_cols, py_rows = read_trace_csv(tmp_path / "py" / "trace.csv")
    assert py_cols == cli_cols
    keep = [i for i, c in enumerate(cli_cols) if c not in TIMING_COLUMNS]
    np.testing.assert_array_equal(py_rows[:, keep], cli_rows[:, keep])
    # The memory trace is the file's, update_us included.
    np.testing.assert_array_equal(r.trace_array, py_rows)
    with open(tmp_path / "py" / "summary.json") as f:
        py_summary = json.load(f)
    with open(tmp_path / "cli" / "summary.json") as f:
        cli_summary = json.load(f)
    assert without_timing(py_summary) == without_timing(cli_summary)
    assert py_summary["trace"]["file"] == "trace.csv"


def test_a_dict_scenario_runs_as_its_file(short_case1):
    scenario, sets = short_case1
    with open(scenario) as f:
        doc = json.load(f)
    a = hexmpc.run(scenario, set=sets, trace=False)
    b = hexmpc.run(doc, set={"/simulation/duration": 3})
    assert a.summary["final"] == b.summary["final"]
    assert b.summary["scenario_file"] == "<dict>"
    with pytest.raises(ValueError, match="no trace"):
        a.trace


def test_trace_every_keeps_the_cli_rows(tmp_path, short_case1):
    scenario, sets = short_case1
    sets = sets + ["/output/trace_every=7"]
    cli("run", scenario, "--out", tmp_path / "cli", "--quiet", *[a for s in sets for a in ("--set", s)])
    columns, rows = read_trace_csv(tmp_path / "cli" / "trace.csv")
    r = hexmpc.run(scenario, set=sets)
    np.testing.assert_array_equal(r.trace["t"], rows[:, 0])
    assert r.trace["t"][-1] == 3.0  # the last sample is always kept


def test_the_trace_is_a_view_not_a_copy(short_case1):
    scenario, sets = short_case1
    r = hexmpc.run(scenario, set=sets)
    whole = r.trace_array
    z = r.trace["z"]
    assert np.shares_memory(z, whole)
    assert not z.flags.writeable and not whole.flags.writeable
    del r  # the views keep the buffer alive
    assert np.isfinite(z).all() and z.shape == (3001,)


def test_trace_frame(short_case1):
    pandas = pytest.importorskip("pandas")
    scenario, sets = short_case1
    r = hexmpc.run(scenario, set=sets)
    df = r.trace_frame()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == r.columns
    np.testing.assert_array_equal(df["z"].to_numpy(), r.trace["z"])


def test_validate_is_validate_print(short_case1):
    scenario, sets = short_case1
    p = cli("validate", scenario, "--print", *[a for s in sets for a in ("--set", s)])
    assert hexmpc.validate(scenario, set=sets) == json.loads(p.stdout)


def test_equilibrium_is_the_cli_json():
    p = cli("equilibrium", "--case", "4", "--json")
    assert hexmpc.equilibrium(case=4) == json.loads(p.stdout)
    p = cli("equilibrium", "--stopped", "1,6", "--u-max", "9", "--drag", "psidot", "--starts", "16", "--json")
    assert hexmpc.equilibrium(stopped=[1, 6], u_max=9, drag="psidot", starts=16) == json.loads(p.stdout)
