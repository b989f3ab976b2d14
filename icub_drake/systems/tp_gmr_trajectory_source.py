"""`TpGmrTrajectorySource`: the sponge's desired pose along each pass, from the latched task frames.

On new ``task_frames`` it retrieves the task's 200-point GMR path with the four frames (root + the three
predicted) and turns it into a `PassPlan` (look, joint-space approach, descent into a controlled press,
the path at a human speed, lift, joint-space return). The plan is a cache entry of the frames, so it is
computed once per pass, not per port read. Frames or path points the robot cannot reach are clipped to
`REACH` with a warning rather than driving the arm into a limit. A look that found nothing to clean
(task ``"none"``) gives a pass that rests at home (`RestPlan`).
"""

from __future__ import annotations

import warnings

import numpy as np
from pydrake.common.value import AbstractValue, Value
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from icub_drake.config import DEFAULT_TABLE_Z
from icub_drake.reach import clip_to_contact
from icub_drake.dirt.spec import Workspace
from icub_drake.learning.mirror import mirror_points
from icub_drake.learning.postprocess import phase_time
from icub_drake.learning.task_frames import task_frames as frames_to_tp
from icub_drake.robot.ik import PALM_DOWN
from icub_drake.robot.pass_plan import PassPlan, PassTiming, RestPlan, track
from icub_drake.systems.frame_estimator import NOTHING, TASK_FRAMES_SIZE, unpack_task_frames

# Where the sponge centre can follow a path with the face flat (differential IK tracks 20 cm lines
# in it, tests/systems/test_diff_ik_controller.py). Towards the robot it is bounded by the flat sponge's
# reach at the table's edge (`reach.edge_reach_x`: −0.175 in front of the robot, up to −0.135 on the
# right, past the edge, where swept lentils drop into the bin); its far right corner is cut off by the
# flat sponge's reach too (`clip_to_reach`).
REACH = Workspace(x=(-0.28, -0.135), y=(0.03, 0.26))
N_PATH = 200
REST_XY = (-0.23, 0.14)  # the Cartesian set-point reported (not tracked) while a skipped pass rests at home
# Two arms' sponges are kept at least this far apart (m, centre to centre, in the table's plane) at every
# instant: each sponge reaches 7 cm from its centre at the yaws the arms take (13 × 5 cm, turned by up to
# 55°), the wrists and forearms lie farther out, and 2 cm are kept between the two.
ARMS_CLEARANCE = 0.16
# The sampling of the arms' timelines (s) when they are compared: a sponge moves at most 1 cm between two
# samples (at the joint-space approach's peak speed, tests/systems/test_arm_turns.py), within the 2 cm kept.
TRACK_DT = 0.02


def clip_to_reach(points: np.ndarray, reach: Workspace = REACH) -> tuple[np.ndarray, bool]:
    """Points (n, ≥2) with x, y clipped into `reach` and then into the flat sponge's reach
    (`reach.clip_to_contact` without margins: the region the teacher plans in); and whether any was moved.

    The second bound only bites in the far right corner (x < −0.25: y ≤ 0.21 at x = −0.28), where the
    wrist cannot hold the face flat: a wipe the shipped CNN aimed at a faint remnant there (seed 33,
    pass 2) tracked at 7.1 mm RMS within the rectangle, 24.5 mm at its worst sample; clipped to this
    region the same frames track at 3.2 mm (4.0 mm worst; `experiments/reach/reach_corner.py`)."""
    points = np.array(points, dtype=float)
    clipped = points.copy()
    clipped[:, 0] = np.clip(points[:, 0], *reach.x)
    clipped[:, 1] = np.clip(points[:, 1], *reach.y)
    clipped[:, :2] = clip_to_contact(clipped[:, :2], margin=0.0, front_margin=0.0, edge=True)
    return clipped, bool(np.any(np.abs(clipped - points) > 1e-12))


def clear_shift(mine: np.ndarray, other: np.ndarray, clearance: float, latest: int) -> int | None:
    """The smallest shift j ≤ `latest` (samples) for which timeline `mine` (n, 2), delayed by j samples
    (resting at ``mine[0]`` until then), keeps at least `clearance` from timeline `other` (n, 2) at every
    sample; None where none does."""
    for j in range(max(0, latest) + 1):
        delayed = np.concatenate([np.repeat(mine[:1], j, axis=0), mine[:len(mine) - j]])
        if np.min(np.linalg.norm(delayed - other, axis=1)) >= clearance:
            return j
    return None


class TpGmrTrajectorySource(LeafSystem):
    """Desired sponge-face pose, joint set-point, mode and press along the passes.

    .. pydrake_system::

        name: TpGmrTrajectorySource
        input_ports:
        - task_frames
        - other_track (optional)
        - other_busy_until (optional)
        output_ports:
        - X_WE_desired
        - q_desired
        - cartesian
        - press_force
        - planned_path
        - planned_track (optional)
        - busy_until

    models: {"wipe": TaskParameterizedGMM, "sweep": ...} fitted on data [t, x, y, z] with frames root +
    3 poses; ik: p_W (3,) → arm angles (7,); q_home (7,); table_z; press_N: {"wipe": N, "sweep": N};
    modulus: the sponge's; timing: a PassTiming; passes start every ``timing.period`` s from t = 0;
    demo_table_z: the table height of the demonstrations the TP-GMMs were fitted on. Their root frame knows
    that height, so on a table at another height the GMR would pull the path towards the old top (7.5 mm
    above a table 3 cm lower): the path is reproduced for the frames at `demo_table_z` and moved with the
    table, as a path on the table plane.
    Outputs: ``X_WE_desired`` RigidTransform, ``q_desired`` (7,), ``cartesian`` (1,), ``press_force``
    (1,) N, ``planned_path`` (600,) the (200, 3) contact path row-major, ``busy_until`` (1,) the pass time
    (s) at which the arm is home again (0 for a pass that rests).

    Where both arms work, each has a source in its own frame (the left arm's is the right arm's mirror
    image, `icub_drake.learning.mirror`: the same models, IK and reach serve it). `fk`: arm angles (7,) →
    the sponge face's position (3,) in this source's frame; with it, ``planned_track`` (3 n,) gives the
    pass's timeline, where the sponge is meant to be (n, 3) in the root frame every `TRACK_DT` s from the
    pass start to its period (n = period / TRACK_DT + 1). `after`: this source's arm times its pass against
    another arm's, whose timeline and ``busy_until`` arrive on ``other_track`` and ``other_busy_until``:
    the pass leaves home after the smallest delay (a multiple of TRACK_DT) that keeps the two sponges
    `clearance` apart (default `ARMS_CLEARANCE`; 0: always at once) at every sample of the pass, so both
    arms clean at once where they keep apart and one waits only as long as their paths would meet; where
    no delay within the period does (infinity), it waits until the other arm is home. `mirrored`: this
    source's frame is the mirror image of the root frame.
    """

    def __init__(self, models: dict, ik, q_home, table_z: float, press_N: dict, modulus: float,
                 timing: PassTiming = PassTiming(), method: str = "product-then-gmr",
                 demo_table_z: float = DEFAULT_TABLE_Z, after: bool = False, mirrored: bool = False,
                 clearance: float = ARMS_CLEARANCE, fk=None):
        super().__init__()
        missing = sorted({"wipe", "sweep"} - set(models))
        if missing:
            raise ValueError(f"models lack a TP-GMM for task {missing[0]!r}; expected one for 'wipe' and 'sweep'")
        self._models, self._ik, self._q_home = models, ik, np.asarray(q_home, float)
        self._table_z, self._press, self._modulus = table_z, press_N, modulus
        self._timing, self._method, self._demo_z = timing, method, float(demo_table_z)
        self._t = phase_time(N_PATH)
        self._mirrored, self._clearance = mirrored, float(clearance)
        if after and fk is None:
            raise ValueError("after=True needs fk (arm angles → sponge position): the pass is timed against the "
                             "other arm's timeline, which joint-space moves are part of")
        self._fk = fk
        self._track_t = TRACK_DT * np.arange(int(round(timing.period / TRACK_DT)) + 1)  # (n,) s
        n_track = len(self._track_t)
        self._frames = self.DeclareVectorInputPort("task_frames", BasicVector(TASK_FRAMES_SIZE))
        plan_inputs = {self.input_port_ticket(self._frames.get_index())}
        self._other_track = self._other_busy = None
        if after:
            self._other_track = self.DeclareVectorInputPort("other_track", BasicVector(3 * n_track))
            self._other_busy = self.DeclareVectorInputPort("other_busy_until", BasicVector(1))
            plan_inputs |= {self.input_port_ticket(p.get_index()) for p in (self._other_track, self._other_busy)}
        self._plan = self.DeclareCacheEntry(
            "pass plan",
            ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_plan),
            plan_inputs,
        )
        n = len(self._q_home)
        deps = {self._plan.ticket(), self.time_ticket()}
        self.DeclareAbstractOutputPort("X_WE_desired", lambda: Value(RigidTransform()), self._calc_pose, deps)
        self.DeclareVectorOutputPort("q_desired", BasicVector(n), self._calc_q, deps)
        self.DeclareVectorOutputPort("cartesian", BasicVector(1), self._calc_mode, deps)
        self.DeclareVectorOutputPort("press_force", BasicVector(1), self._calc_press, deps)
        self.DeclareVectorOutputPort("planned_path", BasicVector(3 * N_PATH), self._calc_path, {self._plan.ticket()})
        if fk is not None:
            self.DeclareVectorOutputPort("planned_track", BasicVector(3 * n_track), self._calc_track, {self._plan.ticket()})
        self.DeclareVectorOutputPort("busy_until", BasicVector(1), self._calc_busy, {self._plan.ticket()})

    @property
    def period(self) -> float:
        return self._timing.period

    def plan(self, context) -> PassPlan:
        """The PassPlan for the task frames latched in `context` (this system's context)."""
        return self._plan.Eval(context)

    def path_for(self, task: str, frames: np.ndarray) -> np.ndarray:
        """The GMR path (200, 3) for frames (3, 3) rows (x, y, θ), before clipping."""
        A, b = frames_to_tp(np.asarray(frames, float)[None], z=self._demo_z)
        mean, _ = self._models[task].reproduce(self._t, A[0], b[0], method=self._method)
        mean[:, 2] += self._table_z - self._demo_z  # adds exactly 0.0 on the demonstrations' own table
        return mean

    def _calc_plan(self, context, value):
        vector = self._frames.Eval(context)
        if not np.all(np.isfinite(vector)):
            raise ValueError(f"task_frames holds non-finite values {vector}; the estimator must latch real frames")
        task, frames = unpack_task_frames(vector)
        if task == NOTHING:  # the look saw a clean table: stay at home
            value.set_value(RestPlan(self._q_home, [*REST_XY, self._table_z + self._timing.hover], N_PATH))
            return
        clipped_frames, moved_frames = clip_to_reach(frames)
        path = self.path_for(task, clipped_frames)
        clipped_path, moved_path = clip_to_reach(path)
        if moved_frames or moved_path:
            warnings.warn(f"predicted frames {np.round(frames[:, :2], 3).tolist()} or their path leave the reachable "
                          f"region x in {REACH.x}, y in {REACH.y} (narrower at x < −0.25); clipped to it", RuntimeWarning,
                          stacklevel=2)
        plan = PassPlan(clipped_path, self._ik, self._q_home, self._table_z, self._press[task], self._modulus,
                        self._timing, clipped=moved_frames or moved_path)
        value.set_value(self._take_turn(context, plan))

    def track(self, plan) -> np.ndarray:
        """The timeline of `plan` (n, 3): where the sponge is meant to be every TRACK_DT s, root frame."""
        points = track(plan, self._track_t, self._fk)
        return mirror_points(points) if self._mirrored else points

    def _take_turn(self, context, plan: PassPlan) -> PassPlan:
        """`plan` started after the smallest delay that keeps this arm's sponge clear of the other's."""
        if self._other_track is None:
            return plan
        other = self._other_track.Eval(context).reshape(-1, 3)
        latest = int(np.floor((self._timing.period - plan.duration) / TRACK_DT + 1e-9))  # the pass must fit
        shift = clear_shift(self.track(plan)[:, :2], other[:, :2], self._clearance, latest)
        if shift is None:
            return plan.waiting(max(0.0, float(self._other_busy.Eval(context)[0]) - plan.t_approach))
        return plan.waiting(shift * TRACK_DT) if shift else plan

    def _setpoint(self, context):
        plan = self._plan.Eval(context)
        t_pass = context.get_time() % self._timing.period
        return plan.at(t_pass)

    def _calc_pose(self, context, output):
        output.set_value(RigidTransform(RotationMatrix(PALM_DOWN), self._setpoint(context).p_W))

    def _calc_q(self, context, output):
        output.SetFromVector(self._setpoint(context).q)

    def _calc_mode(self, context, output):
        output.SetAtIndex(0, float(self._setpoint(context).cartesian))

    def _calc_press(self, context, output):
        output.SetAtIndex(0, self._setpoint(context).press_N)

    def _calc_path(self, context, output):
        """The contact path in the root frame (the mirror image of this source's, for a mirrored one)."""
        path = self._plan.Eval(context).path_W
        output.SetFromVector((mirror_points(path) if self._mirrored else path).ravel())

    def _calc_track(self, context, output):
        output.SetFromVector(self.track(self._plan.Eval(context)).ravel())

    def _calc_busy(self, context, output):
        output.SetAtIndex(0, self._plan.Eval(context).duration)
