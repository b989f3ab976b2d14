"""SIGTERM and SIGINT as Ctrl-C within the block, recorded; the earlier handlers back after it; nothing done off the main thread."""

import os
import signal
import threading

import pytest

from icub_drake.signals import interrupts_as_keyboard_interrupt


@pytest.fixture
def sigint_as_from_a_terminal():
    """SIGINT as Python sets it up under a terminal, however pytest was started: a job that a shell starts in
    the background (`cmd &` in a script, a CI runner's) has SIGINT ignored, and a SIGINT that the parent
    ignores rightly stays ignored (`test_a_sigint_that_the_parent_ignores_stays_ignored`)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, signal.SIG_DFL if previous is None else previous)


def test_sigterm_raises_keyboard_interrupt_inside_and_the_handler_comes_back():
    mine = lambda signum, frame: None  # noqa: E731
    previous = signal.signal(signal.SIGTERM, mine)
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts_as_keyboard_interrupt():
                os.kill(os.getpid(), signal.SIGTERM)
        assert signal.getsignal(signal.SIGTERM) is mine
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_off_the_main_thread_it_changes_nothing():
    before = signal.getsignal(signal.SIGTERM)
    seen = []

    def body():
        with interrupts_as_keyboard_interrupt():
            seen.append(signal.getsignal(signal.SIGTERM))

    t = threading.Thread(target=body)
    t.start()
    t.join()
    assert seen == [before] and signal.getsignal(signal.SIGTERM) is before


def test_an_interrupt_whose_keyboard_interrupt_was_swallowed_still_stops_the_loop_and_is_known(sigint_as_from_a_terminal):
    from icub_drake.signals import interrupted, raise_if_interrupted

    with pytest.raises(KeyboardInterrupt):
        with interrupts_as_keyboard_interrupt():
            assert not interrupted()
            try:
                os.kill(os.getpid(), signal.SIGINT)
            except KeyboardInterrupt:
                pass  # as Python does with one raised in a weakref callback
            assert interrupted()
            raise_if_interrupted()
    assert interrupted()  # for the command's error handler, after the block
    raise_if_interrupted()  # outside a block: nothing
    with interrupts_as_keyboard_interrupt():
        assert not interrupted()  # a new outermost block starts afresh


def test_a_sigint_that_the_parent_ignores_stays_ignored():
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with interrupts_as_keyboard_interrupt():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGINT)
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_command_whose_interrupt_surfaced_as_another_error_exits_as_interrupted(sigint_as_from_a_terminal, monkeypatch,
                                                                                   tmp_path, capsys):
    import icub_drake.commands.summarise as summarise
    from icub_drake.cli import main

    def run(args):
        try:
            os.kill(os.getpid(), signal.SIGINT)
        except KeyboardInterrupt:
            raise RuntimeError("an extension's own error") from None

    monkeypatch.setattr(summarise, "run", run)
    assert main(["summarise", str(tmp_path)]) == 130
    assert "interrupted (RuntimeError after it)" in capsys.readouterr().err
