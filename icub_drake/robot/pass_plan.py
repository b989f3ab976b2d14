"""One cleaning pass as a timeline of set-points: look, approach, descend, follow the path, lift, return.

The arm's home (raised to the side, out of the eye's view) is far from the table in joint space and
Cartesian interpolation from it gets stuck at the shoulder's limit, so the approach and the return are
joint-space minimum-jerk moves between home and an IK posture above the path's end points; everything
near the table is Cartesian, for differential IK: straight descent into contact, the path at a human
speed, straight lift. The sponge face stays palm-down (`PALM_DOWN`); its rotation about the vertical is
left to the controller.

`PassPlan.at(t)` is pure numpy once built (IK runs in the constructor).
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass

import numpy as np

from icub_drake.motion import min_jerk
from icub_drake.robot.press_motion import sponge_compression


@dataclass(frozen=True)
class PassTiming:
    """Durations (s), the hover height (m) and the path speed (m/s) of a pass."""

    look: float = 0.5  # at home while the eye looks (the arm is out of view)
    approach: float = 2.5
    descend: float = 1.0
    lift: float = 0.6
    ret: float = 2.5
    hover: float = 0.04
    # A person wipes at 10–25 cm/s; 0.12 m/s keeps the arm within its joint-speed limits everywhere.
    speed: float = 0.12
    min_path: float = 1.5
    max_path: float = 5.0
    # How many arms' passes fit one after the other in a period (2 where both arms work: where their paths
    # would meet, the second waits until the first is home).
    turns: int = 1

    @property
    def fixed(self) -> float:
        return self.look + self.approach + self.descend + self.lift + self.ret

    def __post_init__(self):
        if isinstance(self.turns, bool) or not isinstance(self.turns, int) or self.turns < 1:
            raise ValueError(f"turns = {self.turns!r}; expected a whole number of arms' turns, at least 1")

    @property
    def period(self) -> float:
        """The longest pass: every pass is given this much time, so passes start at fixed times."""
        # Written so that one turn gives exactly fixed + max_path, the single arm's period, to the last bit.
        return self.fixed + self.max_path + (self.turns - 1) * (self.fixed - self.look + self.max_path)

    def waiting(self, delay: float) -> "PassTiming":
        """This timing with the arm resting `delay` s longer at home after the look (its turn comes later)."""
        return dataclasses.replace(self, look=self.look + delay)


@dataclass
class Setpoint:
    """What the arm should do at one instant."""

    cartesian: bool  # True: track p_W (and PALM_DOWN) with differential IK; False: follow q
    q: np.ndarray  # (7,) rad, the joint-space set-point (meaningful when not cartesian)
    p_W: np.ndarray  # (3,) m, the sponge-face set-point (meaningful when cartesian)
    press_N: float  # the normal force to press with (feedforward), N


# A model path point within ON_TABLE of the table top is on it (GMR means of sweeps wander by millimetres);
# above that the press fades out linearly over RELEASE_HEIGHT: the point is being lifted off.
ON_TABLE = 0.005
RELEASE_HEIGHT = 0.005


class PassPlan:
    """The set-points of one pass along `path` (n_steps, 3): the model's sponge-face path, z absolute.

    Where the path lies on the table the face is sunk by the compression of the press and pressed with
    `press_N`; where the model lifts it (a demonstrator's lift-off at the end of a sweep) the press fades
    out over `RELEASE_HEIGHT`, so the sponge is not dragged back across the table. ik: p_W (3,) → arm
    angles (7,) putting the sponge face flat at p_W; q_home (7,); table_z: the table top's height;
    modulus: the sponge's (for the compression, see press_motion); clipped: whether the trajectory source
    moved the frames or the path into reach (each pass reports it as ``path_clipped``).
    """

    def __init__(self, path: np.ndarray, ik, q_home: np.ndarray, table_z: float, press_N: float, modulus: float,
                 timing: PassTiming = PassTiming(), clipped: bool = False):
        path = np.asarray(path, dtype=float)
        if path.ndim != 2 or path.shape[1] != 3 or len(path) < 2 or not np.all(np.isfinite(path)):
            raise ValueError(f"path has shape {path.shape}; expected (n_steps ≥ 2, 3) finite points")
        self.timing = timing
        self.clipped = bool(clipped)  # whether the frames or the path were moved into reach to make it
        self.press_N = float(press_N)
        self.q_home = np.asarray(q_home, dtype=float)
        height = np.clip(path[:, 2] - table_z - ON_TABLE, 0.0, timing.hover)
        self.contact = np.clip(1.0 - height / RELEASE_HEIGHT, 0.0, 1.0)  # (n_steps,) 1 on the table, 0 in the air
        sink = self.contact * sponge_compression(press_N, modulus)
        self.path_W = np.c_[path[:, :2], table_z + height - sink]
        self.start_above, self.q_start_above = _above(self.path_W[0], table_z, timing.hover, ik)
        self.end_above, self.q_end_above = _above(self.path_W[-1], table_z, timing.hover, ik)
        # Arc-length timing along the path at the plan's speed.
        seg = np.linalg.norm(np.diff(self.path_W[:, :2], axis=0), axis=1)
        self.arc = np.r_[0.0, np.cumsum(seg)]
        self.path_duration = float(np.clip(self.arc[-1] / timing.speed, timing.min_path, timing.max_path))
        t = timing
        self.t_approach = t.look
        self.t_descend = self.t_approach + t.approach
        self.t_path = self.t_descend + t.descend
        self.t_lift = self.t_path + self.path_duration
        self.t_return = self.t_lift + t.lift
        self.t_home = self.t_return + t.ret

    @property
    def duration(self) -> float:
        return self.t_home

    def waiting(self, delay: float) -> "PassPlan":
        """This plan started `delay` s later: the same set-points, the arm resting at home until then."""
        plan = copy.copy(self)
        plan.timing = self.timing.waiting(delay)
        for name in ("t_approach", "t_descend", "t_path", "t_lift", "t_return", "t_home"):
            setattr(plan, name, getattr(self, name) + delay)
        return plan

    def in_contact(self, t: float) -> bool:
        """Whether the sponge is meant to be on the table (path and its press ramps) at pass time t."""
        return self.t_path <= t <= self.t_lift

    def at(self, t: float) -> Setpoint:
        """The set-point at pass time t (s from the pass start); home before and after the pass."""
        if t < self.t_approach or t >= self.t_home:
            return Setpoint(False, self.q_home, self.start_above, 0.0)
        if t < self.t_descend:
            s = min_jerk((t - self.t_approach) / self.timing.approach)
            return Setpoint(False, self.q_home + s * (self.q_start_above - self.q_home), self.start_above, 0.0)
        if t < self.t_path:
            s = min_jerk((t - self.t_descend) / self.timing.descend)
            p = self.start_above + s * (self.path_W[0] - self.start_above)
            # The press builds over the last fifth of the descent, once the face has touched down.
            return Setpoint(True, self.q_start_above, p, self.press_N * self.contact[0] * min_jerk((s - 0.8) / 0.2))
        if t < self.t_lift:
            # Constant speed along the arc, easing in and out over the first and last tenth.
            s = (t - self.t_path) / self.path_duration
            length = self.arc[-1] * _eased(s)
            p = np.array([np.interp(length, self.arc, self.path_W[:, k]) for k in range(3)])
            return Setpoint(True, self.q_start_above, p, self.press_N * np.interp(length, self.arc, self.contact))
        if t < self.t_return:
            s = min_jerk((t - self.t_lift) / self.timing.lift)
            p = self.path_W[-1] + s * (self.end_above - self.path_W[-1])
            return Setpoint(True, self.q_end_above, p, self.press_N * self.contact[-1] * (1.0 - min_jerk(s / 0.2)))
        s = min_jerk((t - self.t_return) / self.timing.ret)
        return Setpoint(False, self.q_end_above + s * (self.q_home - self.q_end_above), self.end_above, 0.0)


class RestPlan:
    """A pass with nothing to clean: the arm stays at home throughout (the look found the table clean).

    What the trajectory source and the runner read of a `PassPlan`: `at`, `in_contact`, `clipped`,
    `duration` and `t_approach` (0 here: the arm never leaves home), and `path_W` (n_path, 3), NaN here
    (no path); `p_rest` is the Cartesian set-point reported while the arm follows its joint set-point
    (unused by the controller)."""

    clipped = False
    duration = 0.0
    t_approach = 0.0

    def __init__(self, q_home: np.ndarray, p_rest: np.ndarray, n_path: int = 200):
        self.q_home = np.asarray(q_home, dtype=float)
        self.p_rest = np.asarray(p_rest, dtype=float)
        self.path_W = np.full((n_path, 3), np.nan)

    def in_contact(self, t: float) -> bool:
        return False

    def at(self, t: float) -> Setpoint:
        return Setpoint(False, self.q_home, self.p_rest, 0.0)


def track(plan, times: np.ndarray, fk) -> np.ndarray:
    """Where the sponge face is meant to be (len(times), 3) at the pass times `times` (s) of `plan` (a
    PassPlan or a RestPlan): its Cartesian set-point near the table, ``fk(q)`` (q (7,) → (3,)) of its joint
    set-point on the way to and from home."""
    points, known = np.empty((len(times), 3)), {}
    for k, t in enumerate(times):
        setpoint = plan.at(float(t))
        if setpoint.cartesian:
            points[k] = setpoint.p_W
            continue
        key = setpoint.q.tobytes()  # home is reached at most samples: one forward kinematics for all of them
        if key not in known:
            known[key] = np.asarray(fk(setpoint.q), float)
        points[k] = known[key]
    return points


def _above(p_contact: np.ndarray, table_z: float, hover: float, ik) -> tuple[np.ndarray, np.ndarray]:
    """The point to descend from / lift to over `p_contact`, and its arm angles.

    Straight above at `hover` when the arm reaches it; near the robot the flat sponge cannot be raised
    far (the shoulder is at its limit), so then lower and farther back, as a person lifts up and away.
    """
    for back in (0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06):
        for height in (hover, 0.75 * hover, 0.5 * hover):
            p = np.array([p_contact[0] - back, p_contact[1], table_z + height])
            try:
                return p, ik(p)
            except ValueError:
                continue
    raise ValueError(f"no reachable point above the path end {np.round(p_contact, 3).tolist()} to descend from or lift to")


def _eased(s: float) -> float:
    """Progress in [0, 1] along the path for time fraction s: constant speed between short blends."""
    s = float(np.clip(s, 0.0, 1.0))
    a = 0.1  # blend fraction at each end
    v = 1.0 / (1.0 - a)  # cruising speed so that the total is 1
    if s < a:
        return 0.5 * v * s * s / a
    if s > 1 - a:
        r = 1 - s
        return 1.0 - 0.5 * v * r * r / a
    return 0.5 * v * a + v * (s - a)
