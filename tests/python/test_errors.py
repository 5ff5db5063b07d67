"""Every exception type, and bad input from Python named as the CLI names it."""
import json
import math
import os
import re
import subprocess
import sys

import pytest

import hexmpc
from conftest import cli, config


def cli_error(tmp_path, doc):
    """The CLI's message for the same document in a file: (file, rest after the file name)."""
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc))
    p = cli("run", f, "--out", tmp_path / "cli-out", check=False)
    assert p.returncode == 2, p.stderr
    assert not (tmp_path / "cli-out").exists()
    prefix = f"hexmpc run: {f}: "
    assert p.stderr.startswith(prefix), p.stderr
    return p.stderr[len(prefix):].strip()


def case1():
    with open(config("recommended/case1.json")) as f:
        return json.load(f)


@pytest.mark.parametrize("edit, path", [
    (lambda d: d["controller"].__setitem__("kmax", "thirty"), "/controller/kmax"),   # a wrong type
    (lambda d: d["controller"].__setitem__("kmaxx", 30), "/controller/kmaxx"),       # an unknown key
    (lambda d: d.__setitem__("failure", {"case": 9}), "/failure/case"),              # out of range
])
def test_bad_dict_gets_the_cli_message_and_path(tmp_path, edit, path):
    doc = case1()
    edit(doc)
    expected = cli_error(tmp_path, doc)
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.run(doc, out=tmp_path / "py-out")
    assert e.value.file == "<dict>"
    assert e.value.path == path
    assert f"{e.value.path}: {e.value.message}" == expected
    assert str(e.value) == f"<dict>: {expected}"
    assert e.value.exit_code == 2
    assert not (tmp_path / "py-out").exists()


def test_nan_is_refused_with_its_path(tmp_path):
    doc = case1()
    doc["controller"]["alpha"] = math.nan
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.run(doc, out=tmp_path / "out")
    assert (e.value.path, e.value.message) == ("/controller/alpha", "expected a finite number, got NaN")
    assert not (tmp_path / "out").exists()
    doc["controller"]["alpha"] = -math.inf
    with pytest.raises(hexmpc.InputError, match="got -inf"):
        hexmpc.validate(doc)


def test_nan_in_set_stays_nan():
    # Given as a value, NaN is a number the reader refuses, not null (which would mean "off" for
    # some sections, e.g. /controller/yaw_rate_reference).
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.validate(config("recommended/case1.json"), set={"/controller/alpha": math.nan})
    assert (e.value.path, e.value.message) == ("/controller/alpha", "expected a finite number, got NaN")


def test_what_json_cannot_hold_is_an_input_error():
    import numpy as np
    doc = case1()
    doc["controller"]["kmax"] = np.int64(5)
    with pytest.raises(hexmpc.InputError, match="not JSON data") as e:
        hexmpc.validate(doc)
    assert e.value.file == "<dict>"


def test_wrong_argument_types_are_type_errors():
    with pytest.raises(TypeError):
        hexmpc.equilibrium(case="four")
    with pytest.raises(TypeError):
        hexmpc.sweep({}, "/tmp/never", ids="one-id")


def test_bad_file_and_bad_set(tmp_path):
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.run(tmp_path / "missing.json")
    assert e.value.file == str(tmp_path / "missing.json")
    assert e.value.message == "no such file"
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.validate(config("recommended/case1.json"), set="controller/kmax=3")
    assert "--set expects /json/pointer=VALUE" in e.value.message


def test_a_run_beyond_the_limits_is_refused_as_by_the_cli(tmp_path):
    sets = ["/simulation/duration=100000", "/controller/dt=0.0001"]
    p = cli("run", config("recommended/case1.json"), "--out", tmp_path / "o",
            *[a for s in sets for a in ("--set", s)], check=False)
    assert p.returncode == 2 and "refused" in p.stderr
    with pytest.raises(hexmpc.InputError, match="refused"):
        hexmpc.run(config("recommended/case1.json"), set=sets)


def test_numerical_error_carries_the_run():
    sets = {"/simulation/duration": 0.5, "/controller/residual_limit": 1e-9}
    r = hexmpc.run(config("recommended/case1.json"), set=sets)
    assert r.status == "diverged" and "residual_limit" in r.message
    with pytest.raises(hexmpc.NumericalError) as e:
        hexmpc.run(config("recommended/case1.json"), set=sets, check=True)
    assert e.value.exit_code == 3
    assert e.value.result.status == "diverged"
    assert e.value.result.trace["t"][-1] == e.value.result.summary["ended_at"]["t"]


def test_integrator_error_carries_the_run():
    sets = {"/simulation/duration": 0.5, "/simulation/integrator/max_steps": 1}
    with pytest.raises(hexmpc.IntegratorError) as e:
        hexmpc.run(config("recommended/case1.json"), set=sets, check=True)
    assert e.value.exit_code == 4
    assert e.value.result.status == "integrator_failed"


def test_output_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(hexmpc.OutputError) as e:
        hexmpc.run(config("recommended/case1.json"), set={"/simulation/duration": 0.1}, out=blocker / "out")
    assert e.value.exit_code == 5


def test_no_solution_error():
    p = cli("equilibrium", "--case", "7", "--u-max", "5.3", "--json", check=False)
    assert p.returncode == 6
    with pytest.raises(hexmpc.NoSolutionError) as e:
        hexmpc.equilibrium(case=7, u_max=5.3)
    assert e.value.exit_code == 6
    assert e.value.result == json.loads(p.stdout)
    assert e.value.result["status"] == "no_equilibrium_within_bounds"


def test_equilibrium_options_are_named_by_keyword():
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.equilibrium(case=4, stopped=[1])
    assert e.value.message == "give exactly one of case= or stopped="
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.equilibrium(case=4, u_max=0.05)
    assert e.value.path == "u_max"
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.equilibrium(case=9)
    assert e.value.path == "case"
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.equilibrium(case=4, airframe={"mass": -1})
    assert (e.value.file, e.value.path) == ("<airframe>", "/mass")


def test_every_error_is_a_hexmpc_error():
    for t, code in [(hexmpc.InputError, 2), (hexmpc.NumericalError, 3), (hexmpc.IntegratorError, 4),
                    (hexmpc.OutputError, 5), (hexmpc.NoSolutionError, 6)]:
        assert issubclass(t, hexmpc.Error) and t.exit_code == code
    assert re.fullmatch(r"\d+\.\d+\.\d+", hexmpc.__version__)


# Issue 25: set= through an index beyond an array's end padded the array with nulls before
# anything checked it (1.36 GB and seconds for /cost/state_weights/20000000/x). Every form of set=
# and a sweep's "set" and axis pointers go through the same walk: an InputError naming the pointer.
THROUGH = ("--set: index out of range of an array of 13 at /cost/state_weights "
           "(a pointer passes only through an existing element, 0..12)")


@pytest.mark.parametrize("form", ["dict", "str", "list"])
def test_set_through_a_missing_element_is_refused(form):
    pointer = "/cost/state_weights/20000000/x"
    sets = {"dict": {pointer: 1}, "str": f"{pointer}=1", "list": [f"{pointer}=1"]}[form]
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.validate(config("recommended/case1.json"), set=sets)
    assert (e.value.path, e.value.message) == (pointer, THROUGH)
    assert e.value.exit_code == 2


def test_set_appends_at_the_end_only():
    with pytest.raises(hexmpc.InputError) as e:  # appended, then validated: one too many
        hexmpc.validate(config("recommended/case1.json"), set={"/cost/state_weights/-": 1})
    assert (e.value.path, e.value.message) == ("/cost/state_weights", "expected 13 numbers, got 14")
    with pytest.raises(hexmpc.InputError) as e:
        hexmpc.validate(config("recommended/case1.json"), set={"/cost/state_weights/14": 1})
    assert e.value.message.startswith("--set: index out of range of an array of 13 at /cost/state_weights (an override")


def test_sweep_set_and_axis_through_a_missing_element_are_refused(tmp_path):
    base = config("recommended/case1.json")
    for spec in ({"base": base, "set": {"/cost/state_weights/20000000/x": 1}},
                 {"base": base, "grid": [{"pointer": "/cost/state_weights/20000000/x", "values": [1, 2]}]}):
        with pytest.raises(hexmpc.InputError) as e:
            hexmpc.sweep(spec, tmp_path / "out")
        assert e.value.path == "/cost/state_weights/20000000/x"
        assert e.value.message.startswith(THROUGH + "; in run 0 (scenario case1")
    assert not (tmp_path / "out").exists()


def test_set_through_a_missing_element_takes_no_memory(tmp_path):
    """In a child python, whose peak resident memory wait4 reports (the padded array took 1.36 GB)."""
    code = ("import sys, hexmpc\n"
            "try:\n"
            "    hexmpc.validate(sys.argv[1], set={sys.argv[2]: 1})\n"
            "except hexmpc.InputError as e:\n"
            "    print(e.message)\n"
            "    sys.exit(e.exit_code)\n")
    with open(tmp_path / "out.txt", "w") as out:
        p = subprocess.Popen([sys.executable, "-c", code, config("recommended/case1.json"),
                              "/cost/state_weights/20000000/x"], stdout=out, env=os.environ)
        _, status, usage = os.wait4(p.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 2
    assert (tmp_path / "out.txt").read_text() == THROUGH + "\n"
    assert usage.ru_maxrss < 300 * 1024  # KiB
