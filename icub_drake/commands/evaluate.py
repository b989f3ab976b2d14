"""`icub-drake evaluate`: a campaign of seeded episodes per task and condition, resumable, summarised.

    icub-drake evaluate --task both --episodes 20 --conditions cnn,truth,blind --workers 2 --out runs/campaign

Writes DIR/episodes.csv (a row per episode, as each finishes), DIR/campaign.json, DIR/summary.json,
DIR/summary.md and DIR/cleaned_vs_pass.png (see `icub_drake.evaluate`). Rerun the same command to resume.
"""

from __future__ import annotations

import argparse
import os
import shlex
from pathlib import Path

from icub_drake.appearance import FAMILIES_HELP
from icub_drake.campaign.seeds import seed_arg
from icub_drake.commands.simulate import DIVERGED, passes_arg
from icub_drake.tasks import MAX_PASSES

CONDITION_HELP = ("cnn: the shipped estimator (--ckpt); truth: the teacher's frames for the remaining dirt; "
                  "blind: the true task and the mean training frames at the workspace centre, image ignored; "
                  "paper: the paper's two-AlexNet estimator (--paper-ckpt)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--task", choices=("wipe", "sweep", "both"), required=True, help="the task of every episode")
    parser.add_argument("--episodes", type=int, required=True, help="episodes per task and condition")
    parser.add_argument("--seed-start", type=seed_arg, default=0,
                        help="episode e uses seed SEED_START + e for its dirt and estimator (default 0)")
    parser.add_argument("--conditions", default="cnn,truth,blind", help=f"comma-separated (default cnn,truth,blind); {CONDITION_HELP}")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="episodes at once (default: the CPU count); with --ray, tasks in flight")
    parser.add_argument("--ray", metavar="ADDRESS",
                        help="run episodes as Ray tasks on this cluster ('local' starts a local instance); "
                             "needs the 'ray' extra")
    parser.add_argument("--ckpt",
                        help="checkpoint of the cnn condition (default: the shipped one, "
                             "models/estimator/default.safetensors, or whole_table.safetensors where both arms work)")
    parser.add_argument("--paper-ckpt", help="checkpoint of arch 'paper', needed by the paper condition")
    parser.add_argument("--tpgmm", help="TP-GMMs npz (default: models/estimator/tpgmm.npz)")
    parser.add_argument("--task-per-look", action="store_true",
                        help="a network reads each look's task alone, as the paper does (default: the task under all the episode's looks so far)")
    parser.add_argument("--passes", type=passes_arg, default=3, metavar="N|auto",
                        help=f"passes per episode, 1 to {MAX_PASSES} (default 3); auto: until the table looks clean, "
                             f"at most {MAX_PASSES}")
    parser.add_argument("--timing", choices=("default", "short"), default="default",
                        help="pass timing (default default); 'short' (5.7 s passes) is for smoke runs, not comparable figures")
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--appearance", default="plain", metavar="plain|random|FAMILIES",
                        help="each episode's look: the scenario's own (plain), or drawn from its seed, the families "
                             f"named, comma-separated, among {FAMILIES_HELP} (default: plain)")
    parser.add_argument("--view", choices=("canonical", "camera"), default="canonical",
                        help="what a network reads: canonical (default), the image carried to the default head pose and table "
                             "height; camera, the image as the camera gave it")
    parser.add_argument("--episode-timeout", type=float, default=900.0,
                        help="seconds before a running episode is killed and recorded as failed (default 900)")
    parser.add_argument("--retry-failed", action="store_true",
                        help="rerun episodes recorded as failed (diverged ones are results and are kept)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--out", required=True, help="campaign folder (rerun into it to resume)")


def command_line(args) -> str:
    """The canonical command for these arguments (written on top of summary.md)."""
    parts = ["icub-drake", "evaluate", "--task", args.task, "--episodes", str(args.episodes),
             "--seed-start", str(args.seed_start), "--conditions", args.conditions, "--passes", str(args.passes)]
    for flag, value in (("--ckpt", args.ckpt), ("--paper-ckpt", args.paper_ckpt), ("--tpgmm", args.tpgmm),
                        ("--ray", args.ray)):
        if value:
            parts += [flag, value]
    if args.task_per_look:
        parts += ["--task-per-look"]
    if args.timing != "default":
        parts += ["--timing", args.timing]
    if args.scenario != "default":
        parts += ["--scenario", args.scenario]
    if args.appearance != "plain":
        parts += ["--appearance", args.appearance]
    if args.view != "canonical":
        parts += ["--view", args.view]
    parts += ["--workers", str(args.workers), "--out", args.out]
    return shlex.join(parts)


def run(args) -> int:
    from icub_drake.evaluate import DEFAULT_TPGMM, CampaignConfig, run_campaign

    config = CampaignConfig(
        tasks=("wipe", "sweep") if args.task == "both" else (args.task,), episodes=args.episodes,
        conditions=tuple(c.strip() for c in args.conditions.split(",") if c.strip()), seed_start=args.seed_start,
        passes=args.passes, workers=args.workers, ray=args.ray, checkpoint=args.ckpt,
        paper_checkpoint=args.paper_ckpt, tpgmm=args.tpgmm or str(DEFAULT_TPGMM), scenario=args.scenario,
        timing=args.timing, episode_timeout=args.episode_timeout, retry_failed=args.retry_failed,
        task_per_look=args.task_per_look, appearance=args.appearance, view=args.view)
    from icub_drake.appearance import appearance_families

    appearance_families(args.appearance)  # a bad value refused before any work
    result = run_campaign(config, args.out, command=command_line(args), progress=not args.no_progress)
    print(f"{result.ran} episodes ran, {result.skipped} of {result.planned} were already in {args.out}/episodes.csv"
          + ("; interrupted" if result.interrupted else ""))
    print((Path(args.out) / "summary.md").read_text())
    print(f"wrote {args.out}/episodes.csv, summary.md, summary.json, cleaned_vs_pass.png, campaign.json")
    if result.interrupted:
        return 130
    bad = sum(g["diverged"] + g["failed"] for g in result.summaries)
    if bad:
        print(f"{bad} episodes diverged or failed (see episodes.csv); exit status {DIVERGED}")
    return DIVERGED if bad else 0
