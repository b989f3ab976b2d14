"""Run a cleaning episode and write its run folder: metrics, per-pass images, video, Meshcat replay.

The run folder (every file written atomically):

- ``metrics.json`` — the keys of docs/design.md: task_true, task_predicted, passes (one entry per pass),
  final, sim_time_s, wall_time_s, realtime_factor, seed, scenario, package_version; plus status
  ("complete", "interrupted", or "diverged: ..." when the physics blew up) and how the run was made.
- ``pass_<k>.png`` — what the eye saw at the start of pass k with the predicted frames and the planned
  path drawn on it (the paper's Fig. 7), 2× upscaled; ``look_<k>.png`` — the same image as the camera
  gave it (320×240, nothing drawn; a network reads it carried to the canonical view), to probe an estimator with.
- ``episode.mp4`` — 10 frames per simulated second, H.264 (with ``video``): the eye's image with the
  frames and path it planned (Fig. 7 as a video), the overview camera (the robot and the table) and the
  close-up (the sponge on the workspace and the bin's inside); the ink fades in all three.
- ``replay.html`` — a self-contained Meshcat replay (with ``replay``): the robot, the lentils, and the ink
  as patches that fade where the sponge wipes (`MeshcatInkVisualizer`).
- ``scenario.yaml``, ``dirt.json`` — the resolved inputs.

Ctrl-C stops the simulation, and what was simulated so far is written as a valid partial run.
"""

from __future__ import annotations

import datetime
import json
import math
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

import icub_drake
from icub_drake.config import DEFAULT_CHECKPOINT, DEFAULT_TPGMM, Scenario, scenario_to_dict  # noqa: F401 (re-exported)
from icub_drake.dirt.spec import DirtSpec, save_dirt_spec
from icub_drake.episode import NOT_FINITE, Episode, build_episode, eye_image, run_pass, watch_for_divergence
from icub_drake.io import write_atomic, write_png
from icub_drake.station import VIDEO_VIEWS
from icub_drake.systems.press_feedforward import SimulationDiverged
from icub_drake.tasks import CLEANED_KEY, MAX_PASSES

VIDEO_FPS = 10.0
# What `_write_run` writes into a run folder: a reused folder is emptied of these, never mixed with a new run.
RUN_FILES = ("metrics.json", "scenario.yaml", "dirt.json", "episode.mp4", "replay.html", "look_*.png", "pass_*.png")
MAX_AUTO_PASSES = MAX_PASSES  # passes="auto" looks again until the table is clean or this many passes were made


def load_models(path=DEFAULT_TPGMM) -> dict:
    from icub_drake.learning.model_io import load_tp_gmms

    return load_tp_gmms(path)[0]


class _Video:
    """Streams the episode's video frames (`video_frame`), as they are rendered, to an H.264 MP4 (yuv420p,
    the profile browsers and notebooks play) through the ffmpeg that imageio-ffmpeg ships; into a hidden
    file beside `path` that `finish` renames into place and `discard` removes. No frame is kept in memory."""

    def __init__(self, episode: Episode, path: Path, scenario: Scenario):
        self._episode, self._scenario = episode, scenario
        self.path, self._tmp = path, path.with_name(f".{path.stem}.tmp.mp4")
        self._writer = None
        self.count = 0

    def grab(self, context) -> None:
        frame = video_frame(self._episode, context, self._scenario)
        if self._writer is None:
            import imageio_ffmpeg

            self._tmp.parent.mkdir(parents=True, exist_ok=True)
            h, w = frame.shape[:2]
            self._writer = imageio_ffmpeg.write_frames(
                str(self._tmp), (w, h), fps=VIDEO_FPS, codec="libx264", pix_fmt_out="yuv420p", quality=None,
                macro_block_size=2, ffmpeg_log_level="error",
                output_params=["-crf", "23", "-preset", "veryfast", "-movflags", "+faststart"])
            self._writer.send(None)
        self._writer.send(frame)
        self.count += 1

    def finish(self) -> Path | None:
        if self._writer is None:
            return None
        self._writer.close()
        self._writer = None
        self._tmp.replace(self.path)
        return self.path

    def discard(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        self._tmp.unlink(missing_ok=True)


def eye_with_plan(episode: Episode, context, scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """The eye's image now (240, 320, 3) uint8, and a copy with each working arm's latched frames and planned
    path drawn (the paper's Fig. 7), or "clean: pass skipped" where the look saw nothing left to clean."""
    import cv2

    from icub_drake.demonstrations.overlay import draw_overlay
    from icub_drake.learning.mirror import mirror_poses
    from icub_drake.systems.frame_estimator import NOTHING, unpack_task_frames

    diagram = episode.diagram
    rgb = eye_image(episode, context)
    shown, resting = rgb.copy(), []
    for side, chain in episode.chains.items():
        task, frames = unpack_task_frames(diagram.GetOutputPort(f"{chain.prefix}frame_estimator.task_frames").Eval(context))
        if task == NOTHING:
            resting.append(side)
            continue
        path = diagram.GetOutputPort(f"{chain.prefix}trajectory_source.planned_path").Eval(context).reshape(-1, 3)
        shown = draw_overlay(shown, mirror_poses(frames) if chain.mirrored else frames, path, scenario)
    if resting:
        text = "clean: pass skipped" if len(resting) == len(episode.chains) else f"{' and '.join(resting)}: clean, resting"
        cv2.putText(shown, text, (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 120, 0), 1, cv2.LINE_AA)
    return rgb, shown


def _pass_images(episode: Episode, context, scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """The eye's image now (240, 320, 3), and with the latched frames and the planned path drawn, 2× upscaled."""
    import cv2

    rgb, shown = eye_with_plan(episode, context, scenario)
    return rgb, cv2.resize(shown, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)


def video_frame(episode: Episode, context, scenario: Scenario) -> np.ndarray:
    """One frame of the episode video (360, 1440, 3) uint8: the right eye's image with the latched frames and
    the planned path (scaled to the cameras' height), the overview camera and the close-up, side by side;
    captioned with the simulated time and the pass."""
    import cv2

    views = [np.asarray(episode.diagram.GetOutputPort(f"{name}_camera.rgb_image").Eval(context).data[:, :, :3])
             for name in VIDEO_VIEWS]
    _, eye = eye_with_plan(episode, context, scenario)
    h = views[0].shape[0]
    eye = cv2.resize(eye, (round(eye.shape[1] * h / eye.shape[0]), h), interpolation=cv2.INTER_LINEAR)
    frame = np.ascontiguousarray(np.hstack([eye, *views]))
    t = context.get_time()
    k = max(1, math.ceil(t / episode.timing.period - 1e-9))  # a pass's last frame still says that pass
    captions = (f"right eye, pass {k}: frames and path", f"overview  t = {t:5.1f} s", "close-up: workspace and bin")
    x = 0
    for panel, text in zip([eye, *views], captions):  # the views in VIDEO_VIEWS' order: overview, close-up
        cv2.putText(frame, text, (x + 8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (20, 20, 20), 1, cv2.LINE_AA)
        x += panel.shape[1]
    return frame


def simulate_episode(scenario: Scenario, spec: DirtSpec, estimator, uses_dirt: bool, models: dict, *, passes=3,
                     out=None, seed: int = 0, video: bool = True, replay: bool = True, progress: bool = True,
                     command: str = "", timing=None, skip_clean: bool = True, max_passes: int = MAX_AUTO_PASSES,
                     replace=(), looks: list | None = None, rest_lentils: bool = True) -> dict:
    """Simulate the dirt `spec`; write the run folder `out` (if given); return the metrics.

    passes: a number in [1, MAX_PASSES], or "auto": look again after each pass until the eye sees a clean table or
    `max_passes` passes were made. With a number, a look that sees a clean table skips its pass and the
    ones after it (recorded with ``skipped``: the arm rests and nothing moves); `skip_clean` False looks
    and cleans every pass whatever the image shows (the blind baseline). ``passes_used`` in the metrics
    counts the passes the arm made. `replace`: an earlier run's files in `out`, removed just before this
    run is written (so that a failure before then leaves them as they were). `looks`: a list that receives
    each look's image (240, 320, 3) uint8 as the estimator got it. `rest_lentils`: lock the lentils lying
    still away from the sponge between samples (`lentil_rest.LentilRest`; off only to measure what it saves)."""
    from pydrake.systems.analysis import Simulator

    auto = passes == "auto"
    if auto:
        if not skip_clean:
            raise ValueError("passes = 'auto' stops when a look sees a clean table; it needs skip_clean=True")
        passes = max_passes
    if isinstance(passes, bool) or not isinstance(passes, (int, np.integer)) or not 1 <= passes <= MAX_PASSES:
        raise ValueError(f"passes = {passes!r}; expected a whole number of at least 1 and at most {MAX_PASSES}, "
                         f"or 'auto'")
    out = None if out is None else Path(out)
    meshcat = _replay_meshcat() if replay and out is not None else None
    from icub_drake.robot.pass_plan import PassTiming

    episode = build_episode(scenario, spec, estimator, models, uses_dirt=uses_dirt, overview=video and out is not None,
                            meshcat=meshcat, timing=PassTiming() if timing is None else timing, skip_clean=skip_clean,
                            rest_lentils=rest_lentils)
    simulator = Simulator(episode.diagram, episode.context)
    watch_for_divergence(episode, simulator)
    context = simulator.get_mutable_context()
    if meshcat is not None:
        episode.visualizer.StartRecording(False)
    wall0 = time.perf_counter()
    simulator.Initialize()
    clip = _Video(episode, out / "episode.mp4", scenario) if video and out is not None else None
    images = []
    try:
        records, status = _run_passes(episode, simulator, scenario, passes, auto, clip, images, out is not None, looks,
                                      progress)
        wall = time.perf_counter() - wall0
        metrics = _metrics(episode, records, status, context.get_time(), wall, seed, scenario, command)
        metrics["passes_requested"] = f"auto (at most {passes})" if auto else passes
        if out is not None:
            for path in replace:
                path.unlink(missing_ok=True)
            _write_run(out, metrics, images, clip, meshcat, episode, scenario, spec)
    finally:
        if clip is not None:
            clip.discard()  # a finished video was renamed already: nothing left to remove
    return metrics


def _replay_meshcat():
    """The Meshcat the replay is recorded into. Drake's MeshcatVisualizer records its animation into a
    Meshcat and `Meshcat.StaticHtml` writes the self-contained replay from it; Drake has no Meshcat without
    its server, so one starts (on localhost), but its "listening for connections" line is held back: the
    replay is the product, and nothing waits for a browser to connect."""
    import logging

    from pydrake.geometry import Meshcat

    log = logging.getLogger("drake")
    level = log.level
    log.setLevel(logging.WARNING)
    try:
        return Meshcat()
    finally:
        log.setLevel(level)


def _run_passes(episode: Episode, simulator, scenario: Scenario, passes: int, auto: bool, clip, images: list,
                keep_images: bool, looks: list | None, progress: bool) -> tuple[list, str]:
    """Run up to `passes` passes (fewer when a look sees a clean table with `auto`); returns the pass records
    and the status: complete, interrupted or diverged (any other error propagates). Appends each look's
    (image, overlay) to `images` when `keep_images`, and each look's image to `looks` when given. A warning
    raised meanwhile (the trajectory source's frames clipped into reach, say) is one line of its own on
    stderr, "pass k: ...", above the progress bar rather than a Python warning with its source line in it."""
    context = simulator.get_mutable_context()
    records, status = [], "complete"
    bar = _progress(passes * episode.timing.period, progress)

    def notice(message, *_, **__):  # warnings.showwarning's place while the passes run
        bar.write(f"pass {len(records) + 1}: {message}", file=sys.stderr)

    def on_sample(t):
        bar.update(t - bar.n)
        if clip is not None and t >= clip.count / VIDEO_FPS - 1e-9:
            clip.grab(context)

    def on_look(ctx):
        if keep_images:
            images.append(_pass_images(episode, ctx, scenario))
        if looks is not None:
            looks.append(images[-1][0] if keep_images else eye_image(episode, ctx))

    try:
        with warnings.catch_warnings():
            warnings.showwarning = notice
            for k in range(passes):
                records.append(run_pass(episode, simulator, k, on_sample=on_sample, on_look=on_look))
                if records[-1]["skipped"]:
                    # Clean: with "auto" the episode ends here; otherwise the later passes rest too.
                    if not auto:
                        records += [dict(records[-1]) for _ in range(k + 1, passes)]
                    break
    except KeyboardInterrupt:
        status = "interrupted"
    except SimulationDiverged as exc:
        status = f"diverged: {exc}"
    except RuntimeError as exc:
        # The monitor's stop (see watch_for_divergence), or Drake's contact solver meeting a NaN itself.
        if NOT_FINITE not in str(exc) and "NaN" not in str(exc):
            raise
        status = f"diverged: {str(exc).splitlines()[0][:300]}"
    finally:
        bar.close()
    return records, status


def _progress(total: float, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=round(total, 3), unit="sim s", disable=not enabled, mininterval=2.0,
                bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")


def _metrics(episode: Episode, records: list, status: str, sim_time: float, wall: float, seed: int,
             scenario: Scenario, command: str) -> dict:
    key = CLEANED_KEY[episode.spec.task]
    final = records[-1] if records else {}
    return {
        "task_true": episode.spec.task,
        "task_predicted": [r["task_predicted"] for r in records],
        "passes": records,
        "final": final,
        "headline": {key: final.get(key)},
        "passes_used": sum(not r.get("skipped", False) for r in records),
        # The passes (1-based) whose frames or path left the arm's reach and were moved into it (each pass's
        # path_clipped); each also gave a "pass k: ..." line on stderr as it was planned.
        "passes_clipped": [k + 1 for k, r in enumerate(records) if r.get("path_clipped")],
        "status": status,
        "sim_time_s": round(sim_time, 4),
        "wall_time_s": round(wall, 3),
        "realtime_factor": round(sim_time / wall, 4) if wall > 0 else None,
        "seed": seed,
        "scenario": scenario.name,
        "package_version": icub_drake.__version__,
        "command": command,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": platform.platform(),
    }


def _write_run(out: Path, metrics: dict, images: list, clip, meshcat, episode: Episode, scenario: Scenario,
               spec: DirtSpec) -> None:
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / "scenario.yaml", yaml.safe_dump(scenario_to_dict(scenario), sort_keys=False))
    save_dirt_spec(spec, out / "dirt.json")
    for k, (look, overlay) in enumerate(images):
        write_png(out / f"look_{k + 1}.png", look)
        write_png(out / f"pass_{k + 1}.png", overlay)
    if clip is not None:
        clip.finish()
    if meshcat is not None:
        episode.visualizer.StopRecording()
        episode.visualizer.PublishRecording()
        write_atomic(out / "replay.html", meshcat.StaticHtml())
    write_atomic(out / "metrics.json", json.dumps(metrics, indent=1))
