"""`icub-drake simulate`: one cleaning episode — look, predict, execute, for each pass."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from icub_drake.appearance import FAMILIES_HELP
from icub_drake.campaign.seeds import seed_arg
from icub_drake.tasks import MAX_PASSES

DIVERGED = 3  # exit status: the episode ran, and its physics diverged (a defect to report, not a result)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--task", choices=("wipe", "sweep"), required=True, help="the task the table is dirtied for")
    parser.add_argument("--dirt", help="dirt spec JSON (default: sampled from --seed)")
    parser.add_argument("--seed", type=seed_arg, default=0, help="seeds the dirt and the ground-truth teacher (default 0)")
    parser.add_argument("--passes", type=passes_arg, default=3, metavar="N|auto",
                        help=f"passes to make, 1 to {MAX_PASSES} (default 3, the paper's); auto: look again after each "
                             f"pass until the table looks clean, at most {MAX_PASSES}")
    parser.add_argument("--frames", choices=("cnn", "truth"), default="cnn",
                        help="cnn (default): the estimator of --ckpt; truth: the frames the teacher would choose")
    parser.add_argument("--ckpt", "--checkpoint", dest="checkpoint",
                        help="estimator checkpoint (default: the shipped one, models/estimator/default.safetensors, "
                             "or whole_table.safetensors where both arms work)")
    parser.add_argument("--tpgmm", help="TP-GMMs npz (default: models/estimator/tpgmm.npz)")
    parser.add_argument("--task-per-look", action="store_true",
                        help="a network reads each look's task alone, as the paper does (default: the task under all the episode's looks so far)")
    parser.add_argument("--scenario", default="default", help="scenario name or YAML path (default: default)")
    parser.add_argument("--appearance", default="plain", metavar="plain|random|FAMILIES",
                        help="the scene's look: the scenario's own (plain), or drawn from --seed, the families "
                             f"named, comma-separated, among {FAMILIES_HELP} (default: plain)")
    parser.add_argument("--view", choices=("canonical", "camera"), default="canonical",
                        help="what a network reads: canonical (default), the image carried to the default head pose and table "
                             "height; camera, the image as the camera gave it")
    parser.add_argument("--no-video", action="store_true", help="skip the overview video")
    parser.add_argument("--no-replay", action="store_true", help="skip the Meshcat replay")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--out", required=True, help="run folder")
    parser.add_argument("--overwrite", action="store_true",
                        help="reuse a run folder that holds an earlier run (its files are removed first)")


def check_out(out: Path, overwrite: bool) -> list[Path]:
    """Refuse an --out that is a file, or a folder holding an earlier run's files unless `overwrite`;
    returns those files (only those, with the hidden temporaries of a run killed while it wrote them), which
    `simulate_episode` removes just before it writes the new run."""
    from icub_drake.simulate import RUN_FILES

    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file; expected a run folder")
    earlier = [path for pattern in RUN_FILES for path in sorted(out.glob(pattern))]
    if earlier and not overwrite:
        # metrics.json is written last, also by a run stopped with Ctrl-C: without it the run was killed outright.
        if not (out / "metrics.json").is_file():
            raise ValueError(f"--out {out} holds an unfinished run ({earlier[0].name}, ... but no metrics.json: it "
                             f"was killed while writing); give --overwrite to replace it, or another --out")
        raise ValueError(f"--out {out} holds an earlier run ({earlier[0].name}, ...); give --overwrite to replace it, "
                         f"or another --out")
    return earlier + [path for pattern in RUN_FILES for path in sorted(out.glob(f".{pattern}.*.tmp"))]


def run(args) -> int:
    from icub_drake.appearance import episode_scene
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.estimators import make_estimator
    from icub_drake.simulate import DEFAULT_TPGMM, load_models, simulate_episode

    earlier_run = check_out(Path(args.out), args.overwrite)
    scenario = episode_scene(load_scenario(args.scenario), args.appearance, args.seed)
    spec = episode_dirt(args.task, args.dirt, args.seed, name=f"--dirt {args.dirt}", task_name="--task", arms=scenario.arms)
    models = load_models(args.tpgmm or DEFAULT_TPGMM)
    estimator, uses_dirt = make_estimator(args.frames, args.task, scenario, args.seed, args.checkpoint,
                                          task_per_look=args.task_per_look, view=args.view)
    metrics = simulate_episode(scenario, spec, estimator, uses_dirt, models, passes=args.passes, out=args.out,
                               seed=args.seed, video=not args.no_video, replay=not args.no_replay,
                               progress=not args.no_progress,
                               command=" ".join(["icub-drake", *sys.argv[1:]]), replace=earlier_run)
    print(summary_line(args.task, metrics))
    print(f"wrote {args.out}/metrics.json and the run folder")
    if metrics["status"] == "interrupted":
        return 130
    return DIVERGED if metrics["status"].startswith("diverged") else 0


def passes_arg(text: str):
    """--passes: a whole number in [1, MAX_PASSES] or 'auto'."""
    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 1 <= value <= MAX_PASSES:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1 or 'auto', and at most {MAX_PASSES} "
                                         f"passes (12 s of simulated time each), got {text!r}")
    return value


def summary_line(task: str, metrics: dict) -> str:
    """The one-line result of an episode's metrics; also for one that ended before its first pass did
    (a diverged or interrupted pass 1 leaves `passes` empty)."""
    passes = metrics["passes"]
    if not passes:
        return f"{task}: no pass completed; {metrics['status']}"
    from icub_drake.tasks import CLEANED_KEY

    key = CLEANED_KEY[task]
    per_pass = ", ".join(f"{p[key]:.0%}" + (" (clean: skipped)" if p.get("skipped") else "") for p in passes)
    arms = ""
    if "arms" in passes[0]:  # both arms worked: which of them cleaned, and whether they ever touched
        worked = [side for side in passes[0]["arms"] if any(not p["arms"][side]["skipped"] for p in passes)]
        arms = f"arms cleaning: {', '.join(worked) or 'none'}; arm contacts {sum(p['arm_contacts'] for p in passes)}; "
    return (f"{task}: {key} after each pass: {per_pass}; {metrics.get('passes_used', len(passes))} passes made; "
            f"peak force {max(p['max_contact_force_N'] for p in passes):.1f} N; {arms}"
            f"{metrics['realtime_factor']:.2f}x real time; {metrics['status']}")
