"""Cleaned fraction against pass for every condition of several campaigns, in one figure.

    .venv/bin/python docs/figures/make_campaign_figure.py FOLDER[:CONDITIONS]... [--passes 3] [--out docs/figures/campaigns.png]

A campaign folder (`icub-drake evaluate --out FOLDER`) holds the conditions it was run with; the README's
sweep conditions come from three campaigns on different seeds (the network's, the teacher's frames', the
blind baseline's), so this draws the rows of all the folders given, each (task, condition) from exactly one
folder (`FOLDER:truth,blind` takes only those conditions of FOLDER), each line labelled with its seeds.
The panels are those of `cleaned_vs_pass.png` in a campaign folder: the median over complete episodes
with its interquartile band, the success threshold dotted.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def campaign_rows(folders: list[str]) -> list[dict]:
    """The rows of every folder's episodes.csv (of the conditions after its ':', if any); a (task,
    condition) found in two folders is refused."""
    from icub_drake.campaign.results import read_episodes

    rows, source = [], {}
    for given in folders:
        folder, _, wanted = given.partition(":")
        path = Path(folder) / "episodes.csv"
        if not path.is_file():
            raise SystemExit(f"{path}: not found; expected a campaign folder written by `icub-drake evaluate`")
        found = read_episodes(path, None)
        if wanted:
            conditions = wanted.split(",")
            missing = sorted(set(conditions) - {r["condition"] for r in found})
            if missing:
                raise SystemExit(f"{given}: no {', '.join(missing)} episodes in {path}")
            found = [r for r in found if r["condition"] in conditions]
        for group in sorted({(r["task"], r["condition"]) for r in found}):
            if group in source:
                raise SystemExit(f"{group[0]} / {group[1]} is in both {source[group]} and {folder}; expected each "
                                 "task and condition in one folder")
            source[group] = folder
        rows += found
    if not rows:
        raise SystemExit(f"no episodes in {', '.join(folders)}")
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", metavar="FOLDER[:CONDITIONS]",
                        help="campaign folders, each optionally with the conditions to take from it")
    parser.add_argument("--passes", type=int, default=3, help="passes drawn (default: 3)")
    parser.add_argument("--out", default="docs/figures/campaigns.png",
                        help="the picture (default: docs/figures/campaigns.png)")
    args = parser.parse_args(argv)
    if args.passes < 1:
        parser.error(f"--passes {args.passes}: expected at least 1")
    from icub_drake.campaign.summary import cleaned_vs_pass_png
    from icub_drake.io import write_atomic

    write_atomic(args.out, cleaned_vs_pass_png(campaign_rows(args.folders), args.passes))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
