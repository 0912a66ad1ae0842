"""Ctrl-C stops a long run: the sampler's observer asks Python for pending signals at
every iteration and the run ends with the signal's exception."""

import threading
import time

import pytest

import powerpack


def test_ctrl_c_interrupts_a_run():
    # 3000 paper iterations past the freeze take several seconds; interrupt after 0.5 s.
    timer = threading.Timer(0.5, lambda: __import__("_thread").interrupt_main())
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        powerpack.sample("bunny", method="paper", run_frozen=True)
    timer.join()
    assert time.perf_counter() - t0 < 3.0
    # The module still works afterwards.
    assert len(powerpack.sample("teapot", method="front")) > 100
