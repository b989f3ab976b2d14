"""`CleanTableEnv`: the cleaning station as a gymnasium environment, one step per pass.

    import icub_drake
    env = icub_drake.CleanTableEnv(task="sweep")
    image, info = env.reset(seed=3)
    action = {"task": 1, "frames": [[-0.27, 0.05, 0.4], [-0.22, 0.12, 0.6], [-0.165, 0.2, 0.8]]}
    image, reward, terminated, truncated, info = env.step(action)

Observation: the right eye's image (240, 320, 3) uint8, with the arm at home (out of view), as the look
before the next pass sees it. Action: ``{"task": 0 (wipe) or 1 (sweep), "frames": (3, 3)}``, the three
reference frames (x, y, θ) in the robot's root frame (m, rad), executed as every pass is: the TP-GMM's
path for them (moved into the arm's reach if it leaves it; ``info["path_clipped"]``), the press, the
differential-IK controller, the physics. Reward: the gain in the cleaned fraction (ink removed, or
lentils in the bin) over the pass. Terminated when the eye's image shows a clean table (the episodes'
clean check, `clean_table.CleanTableCheck`) or the physics diverged (``info["status"]``); truncated after
`max_passes` passes. ``reset(seed=S)`` draws the dirt as ``icub-drake simulate --task T --seed S`` does
(with a fixed task); ``options={"dirt": spec}`` gives it instead (a DirtSpec, a dict or a path). With
``appearance="random"`` (or families such as ``"texture,light"``) each reset draws the table's look and the
head's pose as ``--appearance`` does, from the reset's seed (or, without one, from the environment's
generator); ``env.scenario`` is the episode's drawn scenario.

A policy is any function image → action; `cnn_policy` wraps the shipped estimator as one.

Registered with gymnasium on ``import icub_drake``: ``gymnasium.make("icub_drake/CleanTable-v0", task="wipe")``
(a `TimeLimit` of the default 3 passes; with ``max_passes=N`` give ``max_episode_steps=N`` too). Learners that
take no `Dict` action (Stable-Baselines3) act through `FlatAction`, one `Box` in [-1, 1]^10.
"""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from icub_drake.tasks import CLEANED_KEY, PAPER_PASSES, TASKS
from icub_drake.systems.tp_gmr_trajectory_source import REACH


class CleanTableEnv(gym.Env):
    """One cleaning pass per step on a table dirty with ink (wipe) or lentils (sweep).

    task: "wipe", "sweep", or "any" (each reset draws one); max_passes: the pass limit (the paper's 3);
    scenario: a scenario name or YAML path; tpgmm: TP-GMMs npz (default: the shipped ones); timing: a
    `robot.pass_plan.PassTiming` (default: the episodes' own); appearance: "plain" (the scenario's own
    look), "random" or families (`appearance.FAMILIES`), drawn at each reset.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1}

    def __init__(self, task: str = "any", *, max_passes: int = PAPER_PASSES, scenario="default", tpgmm=None, timing=None,
                 render_mode: str | None = None, appearance: str = "plain"):
        from icub_drake.appearance import appearance_families
        from icub_drake.clean_table import CleanTableCheck
        from icub_drake.config import load_scenario, require_one_arm
        from icub_drake.robot.pass_plan import PassTiming
        from icub_drake.simulate import DEFAULT_TPGMM, load_models

        if task not in (*TASKS, "any"):
            raise ValueError(f"task = {task!r}; expected 'wipe', 'sweep' or 'any'")
        if isinstance(max_passes, bool) or not isinstance(max_passes, (int, np.integer)) or max_passes < 1:
            raise ValueError(f"max_passes = {max_passes!r}; expected a whole number of at least 1")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r}; expected None or 'rgb_array'")
        self.task, self.max_passes, self.render_mode = task, int(max_passes), render_mode
        self._families = appearance_families(appearance)
        self.appearance = appearance
        self._base = self.scenario = load_scenario(scenario)
        require_one_arm(self.scenario, "CleanTableEnv")  # its action is one arm's task and frames
        self._models = load_models(DEFAULT_TPGMM if tpgmm is None else tpgmm)
        self._timing = PassTiming() if timing is None else timing
        # A drawn scene gets its own clean check at each reset.
        self._clean = None if self._families else CleanTableCheck(self.scenario)
        cam = self.scenario.camera
        self.observation_space = spaces.Box(0, 255, (cam.height, cam.width, 3), np.uint8)
        low = np.array([[REACH.x[0], REACH.y[0], -np.pi]] * 3)
        high = np.array([[REACH.x[1], REACH.y[1], np.pi]] * 3)
        self.action_space = spaces.Dict({"task": spaces.Discrete(len(TASKS)), "frames": spaces.Box(low, high, dtype=np.float64)})
        self._episode = self._simulator = self._image = None
        self._action = None

    def _look(self, image):
        """The estimator the episode's FrameEstimator calls at each look: the step's action."""
        return self._action

    def _observe(self) -> np.ndarray:
        from icub_drake.episode import eye_image

        self._image = eye_image(self._episode, self._simulator.get_context())
        return self._image

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        from pydrake.systems.analysis import Simulator

        from icub_drake.appearance import episode_scene
        from icub_drake.clean_table import CleanTableCheck
        from icub_drake.dirt.sampling import as_dirt_spec, sample_dirt
        from icub_drake.episode import build_episode, watch_for_divergence

        super().reset(seed=seed)
        options = options or {}
        unknown = sorted(set(options) - {"dirt"})
        if unknown:
            raise ValueError(f"options has {unknown[0]!r}; expected only 'dirt'")
        if options.get("dirt") is not None:
            spec = as_dirt_spec(options["dirt"])
            if self.task != "any" and spec.task != self.task:
                raise ValueError(f"options['dirt'] holds a {spec.task!r} spec but this environment's task is {self.task!r}")
        else:
            task = self.task if self.task != "any" else TASKS[int(self.np_random.integers(len(TASKS)))]
            spec = sample_dirt(self.np_random, task)
        if self._families:  # the clean check compares with a picture of this scene's clean table
            scene_seed = seed if seed is not None else int(self.np_random.integers(2**31))
            self.scenario = episode_scene(self._base, self.appearance, scene_seed)
            self._clean = CleanTableCheck(self.scenario)
        self._episode = build_episode(self.scenario, spec, self._look, self._models, uses_dirt=False,
                                      timing=self._timing, skip_clean=False)
        self._simulator = Simulator(self._episode.diagram, self._episode.context)
        watch_for_divergence(self._episode, self._simulator)
        self._pass, self._status, self._last = 0, "running", 0.0
        return self._observe(), {"task_true": spec.task, "cleaned": 0.0, "pass": 0}

    def step(self, action):
        from icub_drake.episode import run_pass
        from icub_drake.systems.press_feedforward import SimulationDiverged

        if self._episode is None:
            raise RuntimeError("call reset() before step()")
        if self._status != "running":
            raise RuntimeError(f"the episode has ended ({self._status}); call reset()")
        self._action = _task_frames(action)
        info = {"task_true": self._episode.spec.task, "pass": self._pass + 1}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # frames out of reach: clipped, reported below
                if self._pass == 0:
                    self._simulator.Initialize()  # the first look latches at initialization
                info.update(run_pass(self._episode, self._simulator, self._pass))
        except (SimulationDiverged, RuntimeError) as exc:
            if not isinstance(exc, SimulationDiverged) and "not finite" not in str(exc) and "NaN" not in str(exc):
                raise
            self._status = f"diverged: {str(exc).splitlines()[0][:300]}"
            info.update(status=self._status, cleaned=self._last)
            return self._image, 0.0, True, False, info
        self._pass += 1
        cleaned = float(info[CLEANED_KEY[self._episode.spec.task]])  # run_pass measured it
        reward, self._last = cleaned - self._last, cleaned
        image = self._observe()
        terminated = bool(self._clean(image))
        truncated = not terminated and self._pass >= self.max_passes
        if terminated or truncated:
            self._status = "complete"
        info.update(status=self._status, cleaned=cleaned)
        return image, float(reward), terminated, truncated, info

    def render(self):
        return None if self.render_mode is None or self._image is None else self._image.copy()

    def close(self):
        self._episode = self._simulator = None


class FlatAction(gym.ActionWrapper):
    """`CleanTableEnv` acting on one flat `Box` action in [-1, 1]^10 (float32), for learners that take no `Dict`
    (Stable-Baselines3): ``a[0]`` the task (< 0 wipe, >= 0 sweep), ``a[1:]`` the three frames (x, y, θ) row by
    row, each mapped linearly from [-1, 1] to the env's frame bounds (x and y of `REACH`, θ in [-π, π]).

        env = FlatAction(gymnasium.make("icub_drake/CleanTable-v0", task="wipe"))
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        frames = env.action_space["frames"]
        self._low, self._high = frames.low.ravel(), frames.high.ravel()
        self.action_space = spaces.Box(-1.0, 1.0, (1 + self._low.size,), np.float32)

    def action(self, action) -> dict:
        """The flat action (10,) as the env's ``{"task", "frames" (3, 3)}``."""
        a = np.asarray(action, dtype=float)
        if a.shape != self.action_space.shape or not np.all(np.isfinite(a)):
            raise ValueError(f"action has shape {a.shape} or non-finite values; expected {self.action_space.shape[0]} "
                             f"finite numbers in [-1, 1] (the task, then x, y, θ of each frame)")
        frames = self._low + (a[1:] + 1.0) / 2.0 * (self._high - self._low)
        return {"task": int(a[0] >= 0.0), "frames": frames.reshape(3, 3)}

    def flat(self, action: dict) -> np.ndarray:
        """The env's action (a policy's, such as `cnn_policy`'s) as the flat one (10,) that `action` maps back."""
        task, frames = _task_frames(action)
        scaled = 2.0 * (frames.ravel() - self._low) / (self._high - self._low) - 1.0
        return np.r_[0.5 if task == "sweep" else -0.5, scaled].astype(np.float32)


def _task_frames(action) -> tuple[str, np.ndarray]:
    """The action as the FrameEstimator's (task, frames (3, 3)); refuses what is not an action."""
    if not isinstance(action, dict) or set(action) != {"task", "frames"}:
        raise ValueError(f"action = {action!r}; expected a dict with 'task' (0 wipe, 1 sweep) and 'frames' (3, 3)")
    task = action["task"]
    if isinstance(task, (bool, np.bool_)) or not isinstance(task, (int, np.integer)) or not 0 <= task < len(TASKS):
        raise ValueError(f"action['task'] = {task!r}; expected 0 (wipe) or 1 (sweep)")
    frames = np.asarray(action["frames"], dtype=float)
    if frames.shape != (3, 3) or not np.all(np.isfinite(frames)):
        raise ValueError(f"action['frames'] has shape {frames.shape} or non-finite values; expected (3, 3) finite "
                         f"rows (x, y, θ)")
    return TASKS[int(task)], frames


def cnn_policy(checkpoint=None, env=None):
    """The shipped estimator (or `checkpoint`) as a policy: image (240, 320, 3) uint8 → action. A policy of
    the observation alone, it reads each look's task by itself (as the paper does); `run_episode` and the
    CLI read the task under all of an episode's looks (`icub_drake.estimators.EpisodeTask`).

    env: the `CleanTableEnv` the policy acts in, or a wrapper of it (as `gymnasium.make` gives); the network
    then reads each image carried to the default head pose and table height from those of the env's present
    scene (`CanonicalView`), as an episode's estimator does. Without it the image is read as it is: right for
    the default head and table only."""
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.simulate import DEFAULT_CHECKPOINT

    estimator = load_estimator(DEFAULT_CHECKPOINT if checkpoint is None else checkpoint, num_threads=1)
    seen: list = [None, None]  # the scene the view was built for, and the view (a reset draws a new scene)

    def policy(image: np.ndarray) -> dict:
        if env is not None:
            scene = env.unwrapped.scenario  # gymnasium's wrappers forward no attribute
            if seen[0] is not scene:
                seen[:] = scene, CanonicalView.of(scene)
            image = seen[1](image)
        task, frames = estimator(image)
        return {"task": TASKS.index(task), "frames": np.asarray(frames, dtype=np.float64)}

    return policy
