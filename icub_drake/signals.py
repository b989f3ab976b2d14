"""SIGTERM handled as Ctrl-C, so that `kill` leaves what a command wrote valid and marked interrupted."""

from __future__ import annotations

import contextlib
import signal
import threading


@contextlib.contextmanager
def sigterm_as_keyboard_interrupt():
    """Within the block SIGTERM raises KeyboardInterrupt (by default it ends the process at once, mid-write,
    and leaves worker processes orphaned). Handlers can be set only from the main thread: elsewhere this
    does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        yield
    finally:
        # None: the old handler was not installed from Python; the default is what it did.
        signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")
