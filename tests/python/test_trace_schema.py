"""RunResult.units and .sources: the trace schema of the C++ producers, one entry per column,
matching docs/trace_columns.md."""
import hexmpc
from conftest import SOURCE


def doc_table():
    """{column: (unit, producer)} of docs/trace_columns.md."""
    table = {}
    for line in (SOURCE / "docs" / "trace_columns.md").read_text().splitlines():
        if line.startswith("| `"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            table[cells[0].strip("`")] = (cells[1], cells[2])
    return table


def test_every_column_has_a_unit_and_a_producer_as_documented(short_case1):
    scenario, sets = short_case1
    r = hexmpc.run(scenario, set=sets)
    assert list(r.units) == r.columns
    assert list(r.sources) == r.columns
    assert r.units["t"] == "s" and r.sources["t"] == "clock"
    assert r.units["u1_cmd"] == "N" and r.sources["u1_cmd"] == "controller"
    assert r.units["update_us"] == "us"
    documented = doc_table()
    fb = r.summary["controller"]["bounds"] == "fischer_burmeister"
    for c in r.columns:
        unit, source = documented[c]
        if c.endswith("_dummy") and fb:
            unit = "1/N"  # nu_lo of the Fischer-Burmeister bounds, as the table's note says
        assert (unit, source) == (r.units[c], r.sources[c]), c


def test_no_trace_no_units(short_case1):
    scenario, sets = short_case1
    r = hexmpc.run(scenario, set=sets, trace=False)
    assert r.units == {} and r.sources == {}
