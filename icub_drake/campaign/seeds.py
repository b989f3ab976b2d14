"""Seed lists as scripts take them on the command line."""

from __future__ import annotations

import argparse

# Seeds are refused outside [0, SEED_MAX]: numpy's generators take no negative seed, and 2**32 - 1 is the
# largest numpy's legacy RandomState (and many tools beside it) accepts.
SEED_MAX = 2**32 - 1
SEED_RANGE = f"[0, {SEED_MAX}] (0 to 2**32 - 1)"


def seed_arg(text: str) -> int:
    """An argparse ``type`` for a seed option: an integer in [0, SEED_MAX]; argparse names the option."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 0 <= value <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"expected an integer seed in {SEED_RANGE}, got {text!r}")
    return value


def parse_seeds(text: str) -> list[int]:
    """'0-5', '0,3,7' or both ('2025-2029,2050') → the seeds in that order; '' → [].

    Usable as an argparse ``type``: a bad list is a ValueError naming it, which argparse reports as one line."""
    seeds: list[int] = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        try:
            lo, _, hi = part.partition("-")
            first, last = int(lo), int(hi) if hi else int(lo)
            if not 0 <= first <= last <= SEED_MAX:  # before the list is made: a range may be huge
                raise ValueError
            seeds += list(range(first, last + 1))
        except ValueError:
            raise ValueError(f"seeds {text!r}: expected integers in {SEED_RANGE} and ranges A-B "
                             f"(A ≤ B) separated by commas") from None
    return seeds


parse_seeds.__name__ = "seeds"  # argparse's message: "invalid seeds value: '…'"
