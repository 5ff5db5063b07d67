"""The GIL is released during a run: runs in threads give the results of runs in sequence."""
import threading

import numpy as np

import hexmpc
from conftest import TIMING_COLUMNS, config, without_timing

SCENARIOS = [(config("recommended/case1.json"), {"/simulation/duration": 2}),
             (config("recommended/case4.json"), {"/simulation/duration": 2})]


def compare(a, b):
    assert a.columns == b.columns
    for i, c in enumerate(a.columns):
        if c not in TIMING_COLUMNS:
            np.testing.assert_array_equal(a.trace_array[:, i], b.trace_array[:, i], err_msg=c)
    assert without_timing(a.summary) == without_timing(b.summary)


def test_runs_in_threads_equal_runs_in_sequence():
    sequential = [hexmpc.run(s, set=o) for s, o in SCENARIOS]
    threaded = [None] * len(SCENARIOS)
    errors = []

    def work(i):
        try:
            threaded[i] = hexmpc.run(SCENARIOS[i][0], set=SCENARIOS[i][1])
        except Exception as e:  # reported by the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(SCENARIOS))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for a, b in zip(sequential, threaded):
        compare(a, b)


def test_the_gil_is_free_during_a_run():
    """While a run flies in one thread, the main thread keeps executing Python: it counts far
    more than it could if the run held the GIL (then it would count only between switches)."""
    done = threading.Event()
    result = []

    def work():
        result.append(hexmpc.run(config("recommended/case1.json"), set={"/simulation/duration": 2}, trace=False))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
    t.join()
    assert result[0].status == "not_recovered"  # 2 s: still in the recovery's transient
    # A held GIL lets the main thread in only every switch interval (5 ms): about 40 times in the
    # run's 0.2 s. Free, it counts millions of times.
    assert ticks > 100_000, ticks
