"""SIGTERM handled as Ctrl-C, so that `kill` leaves what a command wrote valid and marked interrupted; and
every interrupt remembered, so that one whose KeyboardInterrupt was lost still stops the command."""

from __future__ import annotations

import contextlib
import signal
import threading

# The signals received inside the outermost block. Python ignores an exception raised in a weakref callback
# or a __del__ ("Exception ignored in ..."), and an extension may turn it into an error of its own: a
# KeyboardInterrupt can be lost, the signal that caused it cannot.
_received: list[int] = []


@contextlib.contextmanager
def interrupts_as_keyboard_interrupt():
    """Within the block SIGTERM and SIGINT raise KeyboardInterrupt (by default SIGTERM ends the process at
    once, mid-write, and leaves worker processes orphaned) and are recorded for `interrupted`. A SIGINT that
    the parent set to be ignored stays ignored. Handlers can be set only from the main thread: elsewhere
    this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if signal.getsignal(signal.SIGTERM) is not _interrupt:  # the outermost block
        _received.clear()
    wanted = [signal.SIGTERM] + ([signal.SIGINT] if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN else [])
    previous = {signum: signal.signal(signum, _interrupt) for signum in wanted}
    try:
        yield
    finally:
        # None: the old handler was not installed from Python; the default is what it did.
        for signum, handler in previous.items():
            signal.signal(signum, signal.SIG_DFL if handler is None else handler)


def interrupted() -> bool:
    """Whether SIGTERM or SIGINT arrived inside the outermost block (the last one, once it has ended)."""
    return bool(_received)


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if an interrupt arrived: for the safe points of a long loop (an epoch's end),
    so that one whose KeyboardInterrupt was swallowed still stops it there. Outside a block it does nothing."""
    if _received and signal.getsignal(signal.SIGTERM) is _interrupt:
        raise KeyboardInterrupt(f"signal {_received[0]}")


def _interrupt(signum, frame):
    _received.append(signum)
    raise KeyboardInterrupt(f"signal {signum}")
