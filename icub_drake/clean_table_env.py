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

Both arms (``scenario="both_arms"``, the whole table): the action holds one such action per arm,

    action = {"right": {"task": 0, "frames": [[-0.25, 0.06, 1.2], [-0.22, 0.13, 1.0], [-0.21, 0.19, 1.4]]},
              "left": {"task": 2}}  # 2: this arm rests at home this pass (its frames may be left out)

each arm's task 0 (wipe), 1 (sweep) or 2 (`REST`) and its frames in the root frame, as the user sees the
table: the right arm's in y [0.03, 0.26], the left's in y [−0.26, −0.03] (`ARM_REACH`; x in [−0.28, −0.135]
for both), frames beyond them clipped as one arm's are (``info["arms"][side]["path_clipped"]``). Each arm
cleans its side of y = 0. The left arm works in the mirror image of the root frame (`learning.mirror`), so
its frames reach its TP-GMM as (x, −y, −θ), as the episodes' left-arm estimators hand them over. Both arms
act in the same pass, as in the episodes (`episode.build_episode`): at once where their paths keep apart, in
turns where they would meet. ``reset(seed=S)`` draws whole-table dirt as ``icub-drake simulate --scenario both_arms --seed S`` does
(``info["placement"]``: right, left, middle or both); ``options={"dirt": ...}`` may lie anywhere in
`dirt.whole_table.WHOLE_TABLE`. Reward: the gain in the whole table's cleaned fraction; ``info["arms"]``
holds each arm's task, frames (root frame), ``skipped`` (it rested), ``path_clipped``, tracking, peak force
and ``cleaned``, the fraction cleaned of the dirt that lay on its side at reset (None: none lay there);
``info["arm_contacts"]`` counts the samples in which the arms touched. Terminated when neither arm's half
shows dirt (`clean_table.ArmCleanCheck`).

A policy is any function image → action; `cnn_policy` wraps the shipped estimator as one (for both arms,
each arm's reading of its half).

Registered with gymnasium on ``import icub_drake``: ``gymnasium.make("icub_drake/CleanTable-v0", task="wipe")``
(a `TimeLimit` of the default 3 passes; with ``max_passes=N`` give ``max_episode_steps=N`` too). Learners that
take no `Dict` action (Stable-Baselines3) act through `FlatAction`, one `Box` in [-1, 1]^10 (both arms: ^20).
"""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from icub_drake.dirt.spec import Workspace
from icub_drake.systems.frame_estimator import NOTHING
from icub_drake.systems.tp_gmr_trajectory_source import REACH
from icub_drake.tasks import CLEANED_KEY, PAPER_PASSES, TASKS

# Where both arms work, an arm's task value for a pass in which it rests at home: the looks' NOTHING.
REST = len(TASKS)
ARM_TASKS = (*TASKS, NOTHING)
# The frames (root frame) each arm's sponge centre reaches: the right arm's REACH and its mirror image.
ARM_REACH = {"right": REACH, "left": Workspace(x=REACH.x, y=(-REACH.y[1], -REACH.y[0]))}


def _frame_box(reach: Workspace) -> spaces.Box:
    """The three frames' bounds (3, 3): x and y in `reach`, θ in [−π, π]."""
    low = np.array([[reach.x[0], reach.y[0], -np.pi]] * 3)
    high = np.array([[reach.x[1], reach.y[1], np.pi]] * 3)
    return spaces.Box(low, high, dtype=np.float64)


def _clean_check(scenario):
    """image → True when nothing is left to clean: the table in reach, or where both arms work each arm's half."""
    from icub_drake.clean_table import ArmCleanCheck, CleanTableCheck

    if not scenario.both_arms:
        return CleanTableCheck(scenario)
    checks = [ArmCleanCheck(scenario, side) for side in scenario.arms]
    return lambda image: all(check(image) for check in checks)


class CleanTableEnv(gym.Env):
    """One cleaning pass per step on a table dirty with ink (wipe) or lentils (sweep).

    task: "wipe", "sweep", or "any" (each reset draws one); max_passes: the pass limit (the paper's 3);
    scenario: a scenario name or YAML path ("both_arms": both arms clean the whole table, one action per
    arm; see the module's docstring); tpgmm: TP-GMMs npz (default: the shipped ones); timing: a
    `robot.pass_plan.PassTiming` (default: the episodes' own); appearance: "plain" (the scenario's own
    look), "random" or families (`appearance.FAMILIES`), drawn at each reset.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 1}

    def __init__(self, task: str = "any", *, max_passes: int = PAPER_PASSES, scenario="default", tpgmm=None, timing=None,
                 render_mode: str | None = None, appearance: str = "plain"):
        from icub_drake.appearance import appearance_families
        from icub_drake.config import load_scenario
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
        self.arms = tuple(self.scenario.arms)
        self._models = load_models(DEFAULT_TPGMM if tpgmm is None else tpgmm)
        self._timing = PassTiming() if timing is None else timing
        # A drawn scene gets its own clean check at each reset.
        self._clean = None if self._families else _clean_check(self.scenario)
        cam = self.scenario.camera
        self.observation_space = spaces.Box(0, 255, (cam.height, cam.width, 3), np.uint8)
        if self.scenario.both_arms:
            self.action_space = spaces.Dict({side: spaces.Dict({"task": spaces.Discrete(len(ARM_TASKS)),
                                                                "frames": _frame_box(ARM_REACH[side])})
                                             for side in self.arms})
        else:
            self.action_space = spaces.Dict({"task": spaces.Discrete(len(TASKS)), "frames": _frame_box(REACH)})
        self._episode = self._simulator = self._image = None
        self._action = None

    def _look(self, image):
        """The estimator the episode's FrameEstimator calls at each look: the step's action."""
        return self._action

    def _arm_look(self, side: str, image):
        """Arm `side`'s estimator where both arms work: its part of the step's action, in its own frame."""
        return self._action[side]

    def _observe(self) -> np.ndarray:
        from icub_drake.episode import eye_image

        self._image = eye_image(self._episode, self._simulator.get_context())
        return self._image

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        from functools import partial

        from pydrake.systems.analysis import Simulator

        from icub_drake.appearance import episode_scene
        from icub_drake.dirt.sampling import as_dirt_spec, sample_dirt
        from icub_drake.dirt.whole_table import WHOLE_TABLE, sample_whole_table
        from icub_drake.episode import build_episode, watch_for_divergence

        super().reset(seed=seed)
        options = options or {}
        unknown = sorted(set(options) - {"dirt"})
        if unknown:
            raise ValueError(f"options has {unknown[0]!r}; expected only 'dirt'")
        if options.get("dirt") is not None:
            spec = as_dirt_spec(options["dirt"], WHOLE_TABLE) if self.scenario.both_arms else as_dirt_spec(options["dirt"])
            if self.task != "any" and spec.task != self.task:
                raise ValueError(f"options['dirt'] holds a {spec.task!r} spec but this environment's task is {self.task!r}")
        else:
            task = self.task if self.task != "any" else TASKS[int(self.np_random.integers(len(TASKS)))]
            # As `dirt.sampling.episode_dirt` draws it for `simulate --seed`: the reset's seed seeds np_random alike.
            spec = sample_whole_table(self.np_random, task) if self.scenario.both_arms else sample_dirt(self.np_random, task)
        if self._families:  # the clean check compares with a picture of this scene's clean table
            scene_seed = seed if seed is not None else int(self.np_random.integers(2**31))
            self.scenario = episode_scene(self._base, self.appearance, scene_seed)
            self._clean = _clean_check(self.scenario)
        look = {side: partial(self._arm_look, side) for side in self.arms} if self.scenario.both_arms else self._look
        self._episode = build_episode(self.scenario, spec, look, self._models, uses_dirt=False,
                                      timing=self._timing, skip_clean=False)
        self._simulator = Simulator(self._episode.diagram, self._episode.context)
        watch_for_divergence(self._episode, self._simulator)
        self._pass, self._status, self._last = 0, "running", 0.0
        info = {"task_true": spec.task, "cleaned": 0.0, "pass": 0}
        if self.scenario.both_arms:
            info["placement"] = spec.meta.get("placement")  # None for a given spec
            self._on_side = self._dirt_by_side()
        return self._observe(), info

    def _dirt_by_side(self) -> dict:
        """{side: the dirt of the arm's side of y = 0 (`dirt.whole_table.split`'s sides) still to clean}: the ink
        on that side (in grid cells), or a mask over the lentils: those that lay there at reset and are not in
        the bin."""
        from icub_drake.episode import lentil_places

        context = self._simulator.get_context()
        if self._episode.spec.task == "wipe":
            table_dirt = self._episode.station.table_dirt
            grid = table_dirt.ink_grid(table_dirt.GetMyContextFromRoot(context))
            right = grid.cell_centers()[1] >= 0
            return {"right": float(grid.amount[right].sum(dtype=np.float64)),
                    "left": float(grid.amount[~right].sum(dtype=np.float64))}
        poses = self._episode.diagram.GetOutputPort("plant.body_poses").Eval(context)
        p = np.array([poses[int(b.index())].translation() for b in self._episode.station.lentils])
        in_bin, _ = lentil_places(p, self.scenario)
        right = self._episode.spec.lentils[:, 1] >= 0
        return {"right": right & ~in_bin, "left": ~right & ~in_bin}

    def _cleaned_by_side(self) -> dict:
        """{side: the fraction cleaned of the dirt that lay on the arm's side at reset; None where none lay}."""
        now = self._dirt_by_side()
        at_reset = {side: float(np.sum(dirt)) for side, dirt in self._on_side.items()}
        return {side: None if at_reset[side] <= 0 else 1.0 - float(np.sum(now[side])) / at_reset[side] for side in now}

    def step(self, action):
        from icub_drake.episode import run_pass
        from icub_drake.learning.mirror import mirror_poses
        from icub_drake.systems.press_feedforward import SimulationDiverged

        if self._episode is None:
            raise RuntimeError("call reset() before step()")
        if self._status != "running":
            raise RuntimeError(f"the episode has ended ({self._status}); call reset()")
        if self.scenario.both_arms:
            self._action = {}
            for side, (task, frames) in _arm_actions(action, self.arms).items():
                frames = np.zeros((3, 3)) if frames is None else frames  # a rest's frames are not used
                # The arm's own frame, as run_pass reads it back: the left arm's is the mirror image of the root's.
                self._action[side] = task, mirror_poses(frames) if self._episode.chains[side].mirrored else frames
        else:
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
        if self.scenario.both_arms:
            for side, fraction in self._cleaned_by_side().items():
                info["arms"][side]["cleaned"] = fraction
        return image, float(reward), terminated, truncated, info

    def render(self):
        return None if self.render_mode is None or self._image is None else self._image.copy()

    def close(self):
        self._episode = self._simulator = None


class FlatAction(gym.ActionWrapper):
    """`CleanTableEnv` acting on one flat `Box` action in [-1, 1]^10 (float32), for learners that take no `Dict`
    (Stable-Baselines3): ``a[0]`` the task (< 0 wipe, >= 0 sweep), ``a[1:]`` the three frames (x, y, θ) row by
    row, each mapped linearly from [-1, 1] to the env's frame bounds (x and y of `REACH`, θ in [-π, π]).

    Where both arms work, [-1, 1]^20: the right arm's ten, then the left's, each its task in thirds
    ([-1, −1/3) wipe, [−1/3, 1/3) sweep, [1/3, 1] rest) and its frames mapped to its `ARM_REACH` (root frame).

        env = FlatAction(gymnasium.make("icub_drake/CleanTable-v0", task="wipe"))
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        space = env.action_space
        # None: the one-arm action; else the arms in the flat action's order.
        self._arms = None if "frames" in space.spaces else tuple(side for side in ARM_REACH if side in space.spaces)
        boxes = [space["frames"]] if self._arms is None else [space[side]["frames"] for side in self._arms]
        self._low = np.concatenate([box.low.ravel() for box in boxes])
        self._high = np.concatenate([box.high.ravel() for box in boxes])
        self.action_space = spaces.Box(-1.0, 1.0, (len(boxes) + self._low.size,), np.float32)

    def action(self, action) -> dict:
        """The flat action (10,) as the env's ``{"task", "frames" (3, 3)}`` (both arms: (20,) as
        ``{"right": {...}, "left": {...}}``)."""
        a = np.asarray(action, dtype=float)
        if a.shape != self.action_space.shape or not np.all(np.isfinite(a)):
            per_arm = "" if self._arms is None else f" for each of the arms {list(self._arms)}"
            raise ValueError(f"action has shape {a.shape} or non-finite values; expected {self.action_space.shape[0]} "
                             f"finite numbers in [-1, 1] (the task, then x, y, θ of each frame{per_arm})")
        blocks = a.reshape(-1, 10)
        frames = (self._low + (blocks[:, 1:].ravel() + 1.0) / 2.0 * (self._high - self._low)).reshape(-1, 3, 3)
        if self._arms is None:
            return {"task": int(a[0] >= 0.0), "frames": frames[0]}
        return {side: {"task": int(np.searchsorted([-1 / 3, 1 / 3], t, side="right")), "frames": f}
                for side, t, f in zip(self._arms, blocks[:, 0], frames)}

    def flat(self, action: dict) -> np.ndarray:
        """The env's action (a policy's, such as `cnn_policy`'s) as the flat one (10,) or (20,) that `action`
        maps back (a rest given without frames: its frames at the middle of its bounds)."""
        if self._arms is None:
            task, frames = _task_frames(action)
            codes, arms = [0.5 if task == "sweep" else -0.5], [frames]
        else:
            given = _arm_actions(action, self._arms)
            codes = [2 / 3 * (ARM_TASKS.index(given[side][0]) - 1) for side in self._arms]
            arms = [given[side][1] for side in self._arms]
        scaled = 2.0 * (np.concatenate([np.full(9, np.nan) if f is None else f.ravel() for f in arms]) - self._low) \
            / (self._high - self._low) - 1.0
        scaled = np.nan_to_num(scaled, nan=0.0).reshape(len(arms), 9)
        return np.column_stack([codes, scaled]).ravel().astype(np.float32)


def _task_frames(action, where: str = "action", rest: bool = False) -> tuple[str, np.ndarray | None]:
    """The action as the FrameEstimator's (task, frames (3, 3)); refuses what is not an action. rest: the
    task may be `REST` (where both arms work), whose frames may be left out (then None)."""
    codes = "0 (wipe), 1 (sweep) or 2 (rest)" if rest else "0 (wipe) or 1 (sweep)"
    keys = set(action) if isinstance(action, dict) else None
    if keys != {"task", "frames"} and not (rest and keys == {"task"}):
        tasks = "0 wipe, 1 sweep, 2 rest" if rest else "0 wipe, 1 sweep"
        raise ValueError(f"{where} = {_brief(action)}; expected a dict with 'task' ({tasks}) and 'frames' (3, 3)"
                         + (" (a rest may leave them out)" if rest else ""))
    task = action["task"]
    n_codes = len(ARM_TASKS) if rest else len(TASKS)
    if isinstance(task, (bool, np.bool_)) or not isinstance(task, (int, np.integer)) or not 0 <= task < n_codes:
        raise ValueError(f"{where}['task'] = {task!r}; expected {codes}")
    if "frames" not in action:
        if task != REST:
            raise ValueError(f"{where} = {_brief(action)} has no 'frames'; expected (3, 3) rows (x, y, θ) for a wipe or a sweep")
        return NOTHING, None
    frames = np.asarray(action["frames"], dtype=float)
    if frames.shape != (3, 3) or not np.all(np.isfinite(frames)):
        raise ValueError(f"{where}['frames'] has shape {frames.shape} or non-finite values; expected (3, 3) finite "
                         f"rows (x, y, θ)")
    return ARM_TASKS[int(task)], frames


def _brief(value, limit: int = 160) -> str:
    """`value`'s repr on one line (arrays print over several), cut at `limit` characters."""
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _arm_actions(action, arms) -> dict[str, tuple[str, np.ndarray | None]]:
    """A both-arm action as {side: (task, frames (3, 3) in the root frame, or None for a rest without them)}."""
    if not isinstance(action, dict):
        raise ValueError(f"action = {_brief(action)}; expected a dict with one action per arm {list(arms)}, each "
                         f"{{'task': 0 wipe, 1 sweep or 2 rest, 'frames': (3, 3)}}")
    if set(action) != set(arms):
        raise ValueError(f"action has keys {sorted(action, key=str)}; expected one action per arm {list(arms)}, each "
                         f"{{'task': 0 wipe, 1 sweep or 2 rest, 'frames': (3, 3)}}")
    return {side: _task_frames(action[side], f"action[{side!r}]", rest=True) for side in arms}


def cnn_policy(checkpoint=None, env=None):
    """The shipped estimator for the env's scenario (or `checkpoint`) as a policy: image (240, 320, 3) uint8
    → action. A policy of the observation alone, it reads each look's task by itself (as the paper does);
    `run_episode` and the CLI read the task under all of an episode's looks (`icub_drake.estimators.EpisodeTask`).

    env: the `CleanTableEnv` the policy acts in, or a wrapper of it (as `gymnasium.make` gives); the network
    then reads each image carried to the default head pose and table height from those of the env's present
    scene (`CanonicalView`), as an episode's estimator does. Without it the image is read as it is: right for
    the default head and table only.

    Where the env's scenario works both arms (it needs `env` then) the action is each arm's, read as the
    episodes' both-arm estimators read it (`estimators.make_estimator`): the network reads the arm's view
    (`CanonicalView.of(scene, side=...)`: the left half mirrored into the right arm's), its frames handed
    back in the root frame; an arm whose half shows no dirt rests (`REST`), as an episode's look skips its
    pass (`clean_table.ArmCleanCheck`)."""
    from icub_drake.clean_table import ArmCleanCheck
    from icub_drake.config import DEFAULT_CHECKPOINT, default_checkpoint
    from icub_drake.learning.mirror import mirror_poses
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator

    if checkpoint is None:  # the shipped network for the env's scenario (the whole table's where both arms work)
        checkpoint = DEFAULT_CHECKPOINT if env is None else default_checkpoint(env.unwrapped.scenario)
    estimator = load_estimator(checkpoint, num_threads=1)
    # The scene the views were built for, and its view (both arms: {side: the arm's ArmCleanCheck, which holds
    # its view}); a reset may draw a new scene.
    seen: list = [None, None]

    def arm_action(episode, side: str, check: ArmCleanCheck, image: np.ndarray) -> dict:
        task, frames = estimator(check.view(image))  # in the arm's own frame
        frames = np.asarray(frames, dtype=np.float64)
        frames = mirror_poses(frames) if episode.chains[side].mirrored else frames
        return {"task": REST if check(image) else TASKS.index(task), "frames": frames}

    def policy(image: np.ndarray) -> dict:
        if env is not None:
            scene = env.unwrapped.scenario  # gymnasium's wrappers forward no attribute
            if seen[0] is not scene:
                view = {side: ArmCleanCheck(scene, side) for side in scene.arms} if scene.both_arms else CanonicalView.of(scene)
                seen[:] = scene, view
            if scene.both_arms:
                episode = env.unwrapped._episode
                if episode is None:
                    raise RuntimeError("call the env's reset() before its policy: both arms' frames need its episode")
                return {side: arm_action(episode, side, check, image) for side, check in seen[1].items()}
            image = seen[1](image)
        task, frames = estimator(image)
        return {"task": TASKS.index(task), "frames": np.asarray(frames, dtype=np.float64)}

    return policy
