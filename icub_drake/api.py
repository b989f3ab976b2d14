"""The Python entry point: `run_episode`, one cleaning episode as ``icub-drake simulate`` runs it.

    import icub_drake
    result = icub_drake.run_episode("sweep", seed=3, frames="truth")
    print(result.cleaned, result.task_predicted, result.success)

`frames` is who reads the image: "cnn" (the shipped estimator), "truth" (the scripted teacher, given the
dirt itself), "blind" (the image ignored), "paper" (with the paper architecture's `checkpoint`) or any
callable image (240, 320, 3) uint8 → (task, frames (3, 3) rows x, y, θ in the root frame). A run folder is written only when `out` is given.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from icub_drake.campaign.summary import SUCCESS_THRESHOLD
from icub_drake.tasks import CLEANED_KEY, TASKS


@dataclass(frozen=True)
class EpisodeResult:
    """What an episode did.

    cleaned: per pass, the fraction cleaned after it (ink removed, or lentils in the bin); task_predicted:
    per pass, the task the look read ("none": it saw a clean table and the pass was skipped); status:
    "complete", "interrupted" or "diverged: ..."; metrics: the whole of metrics.json; looks: per look, the
    right-eye image (240, 320, 3) uint8 the estimator was given; out: the run folder, if one was written.
    """

    task: str
    cleaned: list[float]
    task_predicted: list[str]
    status: str
    metrics: dict
    looks: list[np.ndarray] = field(repr=False)
    out: Path | None = None

    @property
    def success(self) -> bool:
        """Complete, and at least 95 % of the ink removed (wipe) or 90 % of the lentils in the bin (sweep)."""
        return self.status == "complete" and bool(self.cleaned) and self.cleaned[-1] >= SUCCESS_THRESHOLD[self.task]

    @property
    def passes_used(self) -> int:
        """The passes the arm made (a skipped pass rests at home)."""
        return int(self.metrics["passes_used"])


def _estimator(frames, task: str, scenario, seed: int, checkpoint, task_per_look: bool, view: str):
    from icub_drake.estimators import CONDITIONS, make_estimator

    if isinstance(frames, dict) and sorted(frames) == sorted(scenario.arms) and all(map(callable, frames.values())):
        return frames, False  # one reader per working arm, each in its arm's frame
    if callable(frames):
        if scenario.both_arms:
            raise ValueError(f"frames is one callable; scenario {scenario.name!r} works arms {scenario.arms}: expected "
                             f"{{side: callable}} for each, the left's reading the left half as the right arm would")
        return frames, False
    if frames not in CONDITIONS:
        raise ValueError(f"frames = {frames!r}; expected one of {', '.join(CONDITIONS)} or a callable image → (task, frames)")
    return make_estimator(frames, task, scenario, seed, checkpoint, task_per_look=task_per_look, view=view)


def run_episode(task: str, *, seed: int = 0, dirt=None, frames="cnn", passes=3, scenario="default", out=None,
                checkpoint=None, tpgmm=None, video: bool = True, replay: bool = True, overwrite: bool = False,
                progress: bool = False, task_per_look: bool = False, appearance: str = "plain",
                view: str = "canonical") -> EpisodeResult:
    """Simulate one cleaning episode: look, predict, execute, `passes` times (or "auto": until clean, at most 6).

    task: "wipe" or "sweep"; seed: the dirt's draw (when `dirt` is None) and the teacher's; dirt: a DirtSpec,
    a dict in the dirt-spec format or a JSON path; frames: "cnn", "truth", "blind", "paper" or a callable
    image → (task, frames) (where both arms work, {"right": ..., "left": ...}, each in its arm's frame, the
    left's the mirror image of the root frame); scenario: a name in models/scenarios or a YAML path
    ("both_arms": both arms clean the whole table, the dirt drawn anywhere across it, each pass's metrics
    holding each arm's under ``arms``); out: a run folder to write (metrics.json,
    the looks, with `video` the overview video and with `replay` the Meshcat replay), refused if it holds an
    earlier run unless `overwrite`; checkpoint, tpgmm: other model files than the shipped ones; task_per_look:
    a network reads each look's task alone (default: the task under all the episode's looks, `EpisodeTask`);
    appearance: "plain" (the scenario's own look), "random" or families such as "texture,light", drawn from
    `seed` as `icub-drake simulate --appearance` draws them (the run folder's scenario.yaml records the draw);
    view: what a network reads, "canonical" (the image carried to the default head pose and table height) or
    "camera" (the image as it is).
    """
    from icub_drake.appearance import episode_scene
    from icub_drake.commands.simulate import check_out
    from icub_drake.config import load_scenario
    from icub_drake.dirt.sampling import episode_dirt
    from icub_drake.simulate import DEFAULT_TPGMM, load_models, simulate_episode

    if task not in TASKS:
        raise ValueError(f"task = {task!r}; expected one of {', '.join(TASKS)}")
    scenario = episode_scene(load_scenario(scenario), appearance, seed)
    spec = episode_dirt(task, dirt, seed, arms=scenario.arms)
    out = None if out is None else Path(out)
    earlier = check_out(out, overwrite) if out is not None else []
    models = load_models(DEFAULT_TPGMM if tpgmm is None else tpgmm)
    estimator, uses_dirt = _estimator(frames, task, scenario, seed, checkpoint, task_per_look, view)
    looks: list[np.ndarray] = []
    metrics = simulate_episode(scenario, spec, estimator, uses_dirt, models, passes=passes, out=out, seed=seed,
                               video=video, replay=replay, progress=progress, command="icub_drake.run_episode",
                               replace=earlier, looks=looks, skip_clean=frames != "blind")  # blind: never sees the image
    return EpisodeResult(task=task, cleaned=[float(p[CLEANED_KEY[task]]) for p in metrics["passes"]],
                         task_predicted=list(metrics["task_predicted"]), status=metrics["status"], metrics=metrics,
                         looks=looks, out=out)
