"""`icub-drake summarise DIR`: rewrite a campaign folder's summary from its episodes, running nothing.

    icub-drake summarise benchmarks/campaigns/sweep_foam

Reads DIR/campaign.json (the number of passes, the last command) and DIR/episodes.csv, and writes
DIR/summary.json, summary.md and cleaned_vs_pass.png with the summary code of this version (e.g. the
median intervals added after a campaign ran). It does not touch episodes.csv or campaign.json, and needs
neither the scenario nor the model files the episodes ran with.
"""

from __future__ import annotations

import argparse
import datetime
import json
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", type=Path, metavar="DIR", help="a folder written by `icub-drake evaluate`")


def run(args) -> int:
    import icub_drake
    from icub_drake.campaign import results
    from icub_drake.cli import CommandError
    from icub_drake.config import load_scenario
    from icub_drake.evaluate import column_passes, write_summary

    record_path, csv_path = args.folder / "campaign.json", args.folder / "episodes.csv"
    for path in (record_path, csv_path):
        if not path.is_file():
            raise CommandError(f"{path}: not found; expected a campaign folder written by `icub-drake evaluate`")
    try:
        record = json.loads(record_path.read_text())
        passes, command = int(column_passes(record["settings"]["passes"])), str(record["command"])  # auto: its most
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise CommandError(f"{record_path}: not a campaign record ({type(exc).__name__}: {exc}); "
                           f"expected settings.passes and command") from None
    scenario = args.folder / "scenario.yaml"
    both_arms = scenario.is_file() and load_scenario(scenario).both_arms
    # A bad file, or one of another number of passes, raises ResultsError (a ValueError).
    rows = results.read_episodes(csv_path, results.columns(passes, both_arms=both_arms))
    if not rows:
        raise CommandError(f"{csv_path}: no episodes to summarise")
    ran = record.get("created", "?")[:10], record.get("updated", "?")[:10]
    note = (f"{len(rows)} episodes, run {ran[0]} to {ran[1]} (machines and commits: campaign.json); summarised "
            f"{datetime.date.today()} by `icub-drake summarise` (icub_drake {icub_drake.__version__}).")
    write_summary(args.folder, rows, passes, command, note)
    print((args.folder / "summary.md").read_text())
    print(f"wrote {args.folder}/summary.md, summary.json, cleaned_vs_pass.png ({len(rows)} episodes)")
    return 0
