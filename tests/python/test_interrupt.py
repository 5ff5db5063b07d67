"""Ctrl-C (SIGINT) stops a run or a sweep as it stops the CLI: soon, and a sweep resumes."""
import os
import signal
import threading
import time
from contextlib import contextmanager

import pytest

import hexmpc
from conftest import config


@contextmanager
def interrupt_after(seconds):
    """Sends SIGINT to this process after `seconds`; yields the time it was sent (a list, filled
    then). The timer is cancelled on the way out, so a call that ended first is not interrupted
    later."""
    sent = []

    def fire():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, fire)
    timer.start()
    try:
        yield sent
    finally:
        timer.cancel()


def test_ctrl_c_stops_a_run():
    with pytest.raises(KeyboardInterrupt):
        with interrupt_after(0.5) as sent:
            # 600 s of flight: about a minute of computing, unless stopped.
            hexmpc.run(config("recommended/case1.json"), set={"/simulation/duration": 600}, trace=False)
    # It stops after the sample in flight; the check runs every 50 ms.
    assert time.perf_counter() - sent[0] < 1.0


def test_ctrl_c_stops_a_sweep_and_it_resumes(tmp_path):
    spec = {"name": "interrupted", "base": config("recommended/case1.json"), "set": {"/simulation/duration": 3.0},
            "grid": [{"name": "kmax", "pointer": "/controller/kmax", "values": list(range(2, 14))}]}
    with pytest.raises(KeyboardInterrupt):
        with interrupt_after(0.3):
            hexmpc.sweep(spec, tmp_path, jobs=1)
    done = hexmpc.sweep(spec, tmp_path, jobs=2)
    # 12 runs of about 0.2 s each on one job: the interrupt came before most of them.
    assert done.skipped < 12 and done.skipped + done.ran == 12 and done.errors == 0
    assert len(done.table["id"]) == 12
