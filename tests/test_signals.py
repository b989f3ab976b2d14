"""SIGTERM as Ctrl-C within the block, the earlier handler back after it, nothing done off the main thread."""

import os
import signal
import threading

import pytest

from icub_drake.signals import sigterm_as_keyboard_interrupt


def test_sigterm_raises_keyboard_interrupt_inside_and_the_handler_comes_back():
    mine = lambda signum, frame: None  # noqa: E731
    previous = signal.signal(signal.SIGTERM, mine)
    try:
        with pytest.raises(KeyboardInterrupt):
            with sigterm_as_keyboard_interrupt():
                os.kill(os.getpid(), signal.SIGTERM)
        assert signal.getsignal(signal.SIGTERM) is mine
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_off_the_main_thread_it_changes_nothing():
    before = signal.getsignal(signal.SIGTERM)
    seen = []

    def body():
        with sigterm_as_keyboard_interrupt():
            seen.append(signal.getsignal(signal.SIGTERM))

    t = threading.Thread(target=body)
    t.start()
    t.join()
    assert seen == [before] and signal.getsignal(signal.SIGTERM) is before
