"""Recording a demonstration: a teacher's plan executed kinematically on the robot, sampled at 50 Hz.

The iCub recorded its end-effector pose while a person moved its compliant arm. Here the plan is played
through the right arm's differential IK (`icub_drake.robot.diff_ik`), so what is recorded is a motion the
robot can execute: joint position, velocity and acceleration limits hold at every sample. No dynamics are
simulated (only the first image of a demonstration is used for learning, and it is rendered separately).

Timeline (one sample every `dt`):

1. hold at home (arm raised to the side, out of view), then a joint-space minimum-jerk move to the IK
   posture at the plan's approach point, 3 cm above the table. The home posture is far from the table's
   postures (shoulder roll 110° against ~30°), so Cartesian control would wander; a person also swings
   the arm over first. Its duration is stretched if needed to respect the joint speed limit.
2. the plan's sponge-face path through diff IK: glide down, strokes, lift(s); the null-space posture is
   the IK posture at the end of the current segment, which keeps the free yaw near the flat IK's choice.
3. a joint-space minimum-jerk move back home, and a hold.

A recording whose sponge-face tracking error exceeds `TRACKING_TOL`, or whose transfers come within the
contact band of the table, is rejected with `RecordingError` (the dataset then retries slower).

`Recorder(scenario, side="left")` records with the left arm of a both-arm scenario: the teacher plans in
the right arm's frame, so its plan is carried to the left arm's side of the table (mirrored through y = 0)
and executed by the left arm's own kinematics, IK and differential IK; the recording is the left arm's,
in the root frame.
"""

from __future__ import annotations

import copy

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from icub_drake.demonstrations.teacher import Plan
from icub_drake.motion import min_jerk
from icub_drake.learning.postprocess import CONTACT_TOLERANCE, process_recording
from icub_drake.robot.diff_ik import ARM_VELOCITY_LIMIT, SpongeDiffIk
from icub_drake.robot.ik import PALM_DOWN, TABLE_POSTURE_DEG, sponge_ik

RATE_HZ = 50.0
TRACKING_TOL = 0.004  # m: the largest sponge-face error accepted (the iCub tracked a wipe to 1.6 mm)
HOLD_S = 0.2
LIMIT_TOL = 1e-5  # rad
TRANSFER = 0  # phase label of the joint-space moves and holds; the plan's phases are 1-4


class RecordingError(ValueError):
    """A plan the robot could not execute faithfully."""


@dataclass
class Recording:
    """One demonstration as the robot's sensors saw it. T samples at `RATE_HZ`.

    times (T,) s; X_hand (T, 7) r_hand_dh_frame pose, position + quaternion (w, x, y, z); p_face (T, 3)
    sponge-face centre; q (T, 7) arm angles, rad; p_desired (T, 3) the plan's face target (NaN during
    transfers); phase (T,) int8 (0 transfer, else teacher.PHASES); yaw (T,) sponge yaw, rad.
    """

    times: np.ndarray
    X_hand: np.ndarray
    p_face: np.ndarray
    q: np.ndarray
    p_desired: np.ndarray
    phase: np.ndarray
    yaw: np.ndarray

    @property
    def tracking_error(self) -> float:
        """Largest |p_face − p_desired| (m) over the planned part."""
        d = np.linalg.norm(self.p_face - self.p_desired, axis=1)
        return float(np.nanmax(d))

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: getattr(self, k) for k in ("times", "X_hand", "p_face", "q", "p_desired", "phase", "yaw")}


def face_yaw(R: np.ndarray) -> float:
    """Yaw (rad) of a face rotation (3, 3): 0 when the fingers (+x of the hand) point along −x of the root."""
    return float(np.arctan2(-R[1, 0], -R[0, 0]))


def flat_rotation(yaw: float) -> RotationMatrix:
    """The palm-down face orientation turned by `yaw` about the vertical."""
    return RotationMatrix.MakeZRotation(yaw) @ RotationMatrix(PALM_DOWN)


class Recorder:
    """Executes plans on a plant-only station (built once). `record(plan)` -> Recording."""

    def __init__(self, scenario, rate_hz: float = RATE_HZ, side: str = "right"):
        from icub_drake.station import build_station, end_effector_frame, sponge_face_frame

        self.scenario, self.side = scenario, side
        self.station = build_station(scenario, camera=False)
        self.plant = self.station.plant
        self.context = self.plant.CreateDefaultContext()
        self.face = sponge_face_frame(self.station, side)
        self.hand = end_effector_frame(self.station, side)
        self.joints = self.station.robot.arms[side].joints
        self.dt = 1.0 / rate_hz
        self.table_z = float(scenario.table.xyz[2])
        self.q_home = self.station.arm_home(side)
        # The teacher's plans are the right arm's: the left arm executes them on its side of the table.
        self._to_side = np.array([1.0, -1.0, 1.0]) if side == "left" else np.ones(3)
        self.ik = SpongeDiffIk(self.plant, self.joints, self.face, self.dt)

    def on_table(self, scenario) -> "Recorder":
        """This recorder for `scenario`, whose table top stands at another height (and whose head or look may
        differ): the arm's kinematics depend on neither (neither IK looks at the welded table), so only the
        table height that the checks and the contact use moves; the plant is shared, not rebuilt (one
        process, one demonstration at a time). On a higher table the torso leans back
        (`config.torso_pitch_for_table`), which moves the shoulders: a recorder is built for it."""
        def torso(sc):
            return {k: v for k, v in sc.fixed_joints_deg.items() if k.startswith("torso")}

        if scenario.arm != self.scenario.arm:
            raise ValueError("on_table: the scenario moves the arm; expected another table, torso, head or look only")
        if torso(scenario) != torso(self.scenario):
            return Recorder(scenario, 1.0 / self.dt, self.side)
        out = copy.copy(self)
        out.scenario, out.table_z = scenario, float(scenario.table.xyz[2])
        return out

    def posture(self, p_W, q_seed=None) -> np.ndarray:
        """Flat-sponge IK at p_W (3,), trying the given seed, then the table posture."""
        seeds = [q_seed, None] if q_seed is not None else [None]
        for seed in seeds:
            try:
                return sponge_ik(self.plant, self.context, self.face, self.joints, np.asarray(p_W, float), q_seed=seed,
                                 side=self.side)
            except ValueError:
                continue
        raise RecordingError(f"no flat sponge posture at {np.round(p_W, 4).tolist()} m")

    def _transfer(self, q0, q1, min_s) -> np.ndarray:
        """Joint-space minimum-jerk samples (n, 7) from q0 to q1 (q0 excluded), within the speed limit."""
        # Minimum jerk peaks at 1.875 × the mean speed; keep that under 90 % of the limit.
        need = 1.875 * np.max(np.abs(q1 - q0)) / (0.9 * ARM_VELOCITY_LIMIT)
        n = max(1, int(np.ceil(max(min_s, need) / self.dt)))
        s = min_jerk(np.arange(1, n + 1) / n)[:, None]
        return q0 + s * (q1 - q0)

    def record(self, plan: Plan) -> Recording:
        qs, desired, phases = [], [], []

        def add(q_rows, p_rows=None, phase_rows=None):
            q_rows = np.atleast_2d(q_rows)
            qs.append(q_rows)
            desired.append(np.full((len(q_rows), 3), np.nan) if p_rows is None else p_rows)
            phases.append(np.full(len(q_rows), TRANSFER, np.int8) if phase_rows is None else phase_rows)

        n_hold = int(round(HOLD_S / self.dt))
        add(np.repeat(self.q_home[None], n_hold + 1, axis=0))
        q_start = self.posture(plan.approach * self._to_side, np.deg2rad(TABLE_POSTURE_DEG))
        add(self._transfer(self.q_home, q_start, plan.transfer_in_s))

        _, p_plan, phase_plan, ends = plan.sample(self.dt)
        p_plan = p_plan * self._to_side
        # Null-space postures: IK at the end of each segment, applied while moving towards it.
        knot_idx = np.flatnonzero(ends)[1:]
        nominal, q_seed = [], q_start
        for k in knot_idx:
            q_seed = self.posture(p_plan[k], q_seed)
            nominal.append(q_seed)
        q, v = q_start, np.zeros(len(self.joints))
        seg = 0
        q_rows = np.empty((len(p_plan) - 1, len(q)))
        for i in range(1, len(p_plan)):
            while knot_idx[seg] < i:
                seg += 1
            self.ik.set_nominal(nominal[seg])
            yaw = face_yaw(self.ik.pose(q).rotation().matrix())
            q_next, step = self.ik.step(q, RigidTransform(flat_rotation(yaw), p_plan[i]), v)
            if not step.ok:
                raise RecordingError(f"differential IK found no solution at plan sample {i} ({step.status})")
            v, q = (q_next - q) / self.dt, q_next
            q_rows[i - 1] = q
        add(q_rows, p_plan[1:], phase_plan[1:])
        add(self._transfer(q, self.q_home, plan.transfer_out_s))
        add(np.repeat(self.q_home[None], n_hold, axis=0))

        rec = self._measure(np.concatenate(qs), np.concatenate(desired), np.concatenate(phases))
        self.check(rec)
        return rec

    def _measure(self, q, p_desired, phase) -> Recording:
        T = len(q)
        X_hand, p_face, yaw = np.empty((T, 7)), np.empty((T, 3)), np.empty(T)
        for i in range(T):
            self.ik.set_arm(self.ik._context, q[i])
            X_F = self.face.CalcPoseInWorld(self.ik._context)
            X_H = self.hand.CalcPoseInWorld(self.ik._context)
            p_face[i] = X_F.translation()
            yaw[i] = face_yaw(X_F.rotation().matrix())
            X_hand[i, :3] = X_H.translation()
            X_hand[i, 3:] = X_H.rotation().ToQuaternion().wxyz()
        return Recording(np.arange(T) * self.dt, X_hand, p_face, q, p_desired, phase, yaw)

    def check(self, rec: Recording) -> None:
        """Raise RecordingError when the motion is not one the robot executes as planned."""
        # The tolerance absorbs the URDF's rounding (home's −95° lies 3e-6 rad below the −94.99984° limit).
        lo, hi = self.ik.q_limits[0] - LIMIT_TOL, self.ik.q_limits[1] + LIMIT_TOL
        if np.any(rec.q < lo) or np.any(rec.q > hi):
            j = int(np.argmax(np.any((rec.q < lo) | (rec.q > hi), axis=0)))
            raise RecordingError(f"joint {self.joints[j].name()} leaves its limits")
        speed = np.abs(np.diff(rec.q, axis=0)).max() / self.dt
        if speed > ARM_VELOCITY_LIMIT * 1.001:
            raise RecordingError(f"joint speed {speed:.3f} rad/s exceeds the limit {ARM_VELOCITY_LIMIT} rad/s")
        err = rec.tracking_error
        if err > TRACKING_TOL:
            raise RecordingError(f"sponge tracking error {1000 * err:.1f} mm exceeds {1000 * TRACKING_TOL:.0f} mm")
        transfer = rec.phase == TRANSFER
        low = rec.p_face[transfer, 2] - self.table_z <= CONTACT_TOLERANCE + 0.002
        if low.any():
            raise RecordingError("a joint-space transfer brings the sponge within the table's contact band")


def postprocess(rec: Recording, table_z: float):
    """The paper's post-processing of the sponge-face points: -> X (200, 4) [t, x, y, z], poses (3, 3)."""
    return process_recording(rec.times, rec.p_face, table_height=table_z)
