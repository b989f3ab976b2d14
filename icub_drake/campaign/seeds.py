"""Seed lists as scripts take them on the command line."""

from __future__ import annotations


def parse_seeds(text: str) -> list[int]:
    """'0-5', '0,3,7' or both ('2025-2029,2050') → the seeds in that order; '' → [].

    Usable as an argparse ``type``: a bad list is a ValueError naming it, which argparse reports as one line."""
    seeds: list[int] = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        try:
            lo, _, hi = part.partition("-")
            if hi and int(hi) < int(lo):
                raise ValueError
            seeds += list(range(int(lo), int(hi) + 1)) if hi else [int(lo)]
        except ValueError:
            raise ValueError(f"seeds {text!r}: expected integers and ranges A-B (A ≤ B) separated by commas") from None
    return seeds


parse_seeds.__name__ = "seeds"  # argparse's message: "invalid seeds value: '…'"
