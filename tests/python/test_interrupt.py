"""Ctrl-C (SIGINT) stops a run or a sweep as it stops the CLI: soon, and a sweep resumes."""
import os
import signal
import threading
import time

import pytest

import hexmpc
from conftest import config


def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_stops_a_run():
    t0 = time.perf_counter()
    interrupt_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        # 60 s of flight: several seconds of computing, unless stopped.
        hexmpc.run(config("recommended/case1.json"), set={"/simulation/duration": 60}, trace=False)
    assert time.perf_counter() - t0 < 1.5


def test_ctrl_c_stops_a_sweep_and_it_resumes(tmp_path):
    spec = {"name": "interrupted", "base": config("recommended/case1.json"), "set": {"/simulation/duration": 3.0},
            "grid": [{"name": "kmax", "pointer": "/controller/kmax", "values": list(range(2, 14))}]}
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        hexmpc.sweep(spec, tmp_path, jobs=1)
    done = hexmpc.sweep(spec, tmp_path, jobs=2)
    # 12 runs of about 0.2 s each on one job: the interrupt came before most of them.
    assert done.skipped < 12 and done.skipped + done.ran == 12 and done.errors == 0
    assert len(done.table["id"]) == 12
