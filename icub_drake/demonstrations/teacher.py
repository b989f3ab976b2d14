"""The scripted teacher: what a person guiding the iCub's arm does to clean a given dirt spec (pure numpy).

A plan is the sponge-face path of one kinesthetic demonstration, from the approach point above the first
contact to the point the sponge is lifted to (the transfers between the raised home posture and those two
points are joint-space moves, made by the recorder):

- **wipe**: strokes there, back and there again along the scribble's main direction (PCA of its points),
  starting at the scribble's end on the robot's left (smaller y) so that the image decides where a wipe
  starts and ends; when the scribble is wider than the sponge's reach across that direction, parallel
  lanes (farthest from the robot first) joined by short shifts, an odd number of strokes in all.
- **sweep**: one stroke from behind the lentils to the table's front edge, where the bin stands, on the
  robot's right (y 0.20–0.25), where the arm reaches past the edge with the flat sponge turned by ~30°:
  there its long side leads and pushes what it carries over the edge. Near the robot's midline the wrist
  turns the sponge by 70–80° and stops its centre 2.5 cm short of the edge, so a straight stroke there
  pushed the lentils aside along the turned sponge and left them on the table (first pass of seeds 0–2,
  teacher's frames: 45 % in the bin; `experiments/sweeping/sweep_diagnosis.py`). The stroke comes in at 20–65° from
  straight, through the swath (the sponge's reach across the stroke) that holds the most lentils, so the
  sponge's long side lies across it (`sweep_line`); steeper, along the edge, for lentils at the front on
  the left; where the lentils lie in separate groups, the leftmost group first. Lentils outside the swath
  are left for the next pass (look, predict, execute: the robot looks again).

Human variability, drawn from the generator: overshoot past the dirt, the glide-in direction (up to ±15°
from the first stroke), a sweep's sideways bend, per-demo speed (mean 7–14 cm/s, minimum-jerk segments, so
peaks of 13–26 cm/s) and per-stroke speed changes, lateral jitter of a few mm. What a person decides from
what they see — where to start, how many strokes, which lane — follows fixed rules: the paper's CNN learns
the frames from one image, and a choice the image cannot tell (a coin flip for the start end, or 2, 3 or 4
strokes) puts a floor under its error (measured on the first data set: 0.042 m / 0.82 rad, against the
targets of 0.02 m / 0.35 rad).

The sponge's yaw is not planned: the arm takes what its wrist allows (diff IK leaves rotation about the
vertical free). Measured with ``sponge_ik`` it lies in YAW_RANGE; the teacher plans lane spacing for the
sponge's smallest reach over that range, so coverage holds whatever yaw the arm takes.

Root frame: x backward, y to the robot's right, z up; the sponge's 13 cm side lies along the hand's y.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from icub_drake.dirt.spec import DirtSpec
from icub_drake.motion import min_jerk
from icub_drake.reach import (  # noqa: F401 (the teacher's names for its workspace, re-exported)
    CONTACT_X,
    LIFTED_MIN_X,
    SPONGE_HALF,
    TABLE_EDGE_X,
    YAW_RANGE,
    clip_to_contact,
    edge_reach_x,
    reachable,
    sponge_reach,
    y_bounds,
)

HOVER = 0.03  # m above the table: approach and lift height

_TURNS = np.deg2rad([0, 30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180])
PHASES = {"descend": 1, "stroke": 2, "lift": 3, "air": 4}


@dataclass
class Segment:
    """One piece of the path: `kind` in PHASES; `shape(s)` -> (n, 3) for s (n,) in [0, 1]."""

    kind: str
    duration: float
    shape: object
    end: np.ndarray


@dataclass
class Plan:
    """A demonstration plan. Sampled fields (see `sample`) are created on demand."""

    task: str
    segments: list
    table_z: float
    transfer_in_s: float
    transfer_out_s: float
    params: dict = field(default_factory=dict)

    @property
    def approach(self) -> np.ndarray:
        """(3,) the first point, where the joint-space transfer from home ends."""
        return self.segments[0].shape(np.zeros(1))[0]

    @property
    def duration(self) -> float:
        return float(sum(s.duration for s in self.segments))

    def sample(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """times (n,), p_W (n, 3), phase (n,) int8, segment end flags (n,) bool, at step `dt` from 0."""
        times, points, phase, ends = [np.zeros(1)], [self.approach[None]], [np.int8([PHASES[self.segments[0].kind]])], [np.ones(1, bool)]
        t0 = 0.0
        for seg in self.segments:
            n = max(1, int(round(seg.duration / dt)))
            s = np.arange(1, n + 1) / n
            points.append(seg.shape(min_jerk(s)))
            times.append(t0 + s * n * dt)
            phase.append(np.full(n, PHASES[seg.kind], np.int8))
            e = np.zeros(n, bool)
            e[-1] = True
            ends.append(e)
            t0 += n * dt
        return np.concatenate(times), np.concatenate(points), np.concatenate(phase), np.concatenate(ends)


def _line(p0, p1, jitter=(0.0, 0.0)):
    """Straight line p0 -> p1 (3,) with a lateral wobble jitter[0]·sin(πs) + jitter[1]·sin(2πs)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1[:2] - p0[:2]
    n = np.array([-d[1], d[0], 0.0]) / max(np.linalg.norm(d), 1e-9)

    def shape(s):
        s = np.asarray(s, float)[:, None]
        wobble = jitter[0] * np.sin(np.pi * s) + jitter[1] * np.sin(2 * np.pi * s)
        return p0 + s * (p1 - p0) + wobble * n

    return shape


def _bezier(p0, c, p1):
    """Quadratic Bézier p0 -> p1 through control point c (all (3,))."""
    p0, c, p1 = (np.asarray(v, float) for v in (p0, c, p1))
    return lambda s: ((1 - np.asarray(s)[:, None]) ** 2 * p0 + 2 * (1 - np.asarray(s)[:, None]) * np.asarray(s)[:, None] * c
                      + np.asarray(s)[:, None] ** 2 * p1)


def _within_reach(shape):
    """`shape` with its table points moved into the flat sponge's reach towards the robot: a stroke to
    the edge on the right runs close to where the arm stops short of it, and follows that border."""

    def clipped(s):
        p = shape(s)
        p[:, :2] = clip_to_contact(p[:, :2], margin=0.0, front_margin=0.0, edge=True)
        return p

    return clipped


def _glide(p_air, p_table, down: bool):
    """From p_air to p_table (down) or back (up): xy linear, height ∝ (1−s)² / s², so the sponge lands
    and leaves tangentially, moving along the table while within a centimetre of it."""
    p_air, p_table = np.asarray(p_air, float), np.asarray(p_table, float)
    h = p_air[2] - p_table[2]

    def shape(s):
        s = np.asarray(s, float)[:, None]
        f = 1 - s if down else s
        xy = p_table[:2] + f * (p_air[:2] - p_table[:2])
        return np.hstack([xy, p_table[2] + h * f**2])

    return shape


class Teacher:
    """Plans demonstrations. `plan(spec, rng)` -> Plan; `speed_scale` < 1 slows every motion."""

    def __init__(self, table_z: float, speed_scale: float = 1.0):
        self.z = float(table_z)
        self.speed_scale = float(speed_scale)

    # -- building blocks -------------------------------------------------------------------------------
    def _stroke_time(self, rng, p0, p1, v_mean):
        length = np.linalg.norm(np.asarray(p1)[:2] - np.asarray(p0)[:2])
        return max(0.35, length / (v_mean * rng.uniform(0.85, 1.15))) / self.speed_scale

    def _glide_segment(self, rng, kind, p_xy, options, g_range, sign, segs):
        """The first of `options` (direction (2,), extra length) whose glide is reachable at the longest
        glide, drawn at a random length within `g_range` (+ extra); sign −1 for a descent (the air point
        behind p_xy), +1 for a lift. Which option is taken is decided at the longest glide, so it does not
        change with the random length: what the arm can do near the border, not chance, turns a glide."""
        p_table = np.array([*p_xy, self.z])

        def glide(d, g):
            p_air = np.array([*(p_xy + sign * g * d), self.z + HOVER])
            shape = _glide(p_air, p_table, down=sign < 0)
            return shape, p_air, reachable(shape(np.linspace(0, 1, 30)), self.z).all()

        g = rng.uniform(*g_range)
        duration = rng.uniform(0.5, 0.8) / self.speed_scale
        for d, extra in options:
            if glide(d, g_range[1] + extra)[2]:
                shape, p_air, ok = glide(d, g + extra)
                if not ok:
                    shape, p_air, _ = glide(d, g_range[1] + extra)
                segs.append(Segment(kind, duration, shape, p_table if sign < 0 else p_air))
                return
        raise ValueError(f"no reachable {'glide onto' if sign < 0 else 'lift from'} the table point {np.round(p_xy, 3).tolist()}")

    def _descend(self, rng, p0_xy, heading, segs):
        """Glide down onto p0 arriving along `heading` (rad).

        The wanted arrival direction first, then turned away from it by growing angles until the air point
        is reachable (near the workspace's border a person comes in from inside); near the robot a lifted
        sponge is out of reach: glide in from farther away."""
        options = [(np.array([np.cos(heading + t), np.sin(heading + t)]), e) for e in (0.0, 0.015, 0.03, 0.045) for t in _TURNS]
        self._glide_segment(rng, "descend", np.asarray(p0_xy, float), options, (0.015, 0.03), -1, segs)

    def _lift(self, rng, p_xy, heading, segs):
        """Lift off along `heading` (follow-through) or, near the robot, up and back."""
        options = [(np.array([np.cos(heading + t), np.sin(heading + t)]), 0.0) for t in _TURNS]
        # Up and back: 5–7 cm instead of 1–3 (extra 0.04).
        options += [(np.array([-np.cos(t), np.sin(t)]), 0.04) for t in _TURNS]
        self._glide_segment(rng, "lift", np.asarray(p_xy, float), options, (0.01, 0.03), +1, segs)

    def _finish(self, rng, task, segs, params) -> Plan:
        params = dict(params, speed_scale=self.speed_scale)
        plan = Plan(task, segs, self.z, rng.uniform(1.3, 1.8), rng.uniform(1.3, 1.8), params)
        _, p, _, _ = plan.sample(0.02)
        bad = ~reachable(p, self.z)
        if bad.any():
            raise ValueError(f"planned {task} leaves the reachable sponge workspace at {np.round(p[np.argmax(bad)], 3).tolist()}")
        return plan

    # -- tasks -----------------------------------------------------------------------------------------
    def plan(self, spec: DirtSpec, rng: np.random.Generator) -> Plan:
        if spec.task == "wipe":
            return self.plan_wipe(spec, rng)
        if spec.task == "sweep":
            return self.plan_sweep(spec, rng)
        raise ValueError(f"spec.task = {spec.task!r}; expected 'wipe' or 'sweep'")

    def plan_wipe(self, spec: DirtSpec, rng: np.random.Generator) -> Plan:
        pts = spec.points()
        m = pts.mean(axis=0)
        _, vecs = np.linalg.eigh(np.cov((pts - m).T) + 1e-12 * np.eye(2))
        u = vecs[:, 1]
        if u[1] < 0:  # start at the robot's left end (the rule flips for scribbles along x, the rarest)
            u = -u
        w = np.array([-u[1], u[0]])
        a, b = (pts - m) @ u, (pts - m) @ w
        h_u, h_w = sponge_reach(u), sponge_reach(w)
        # Stroke ends: past the ink by an overshoot (the rectangle's reach along u shrinks off its centre
        # line, hence no stopping short).
        a_lo = a.min() - rng.uniform(0.3, 0.8) * h_u
        a_hi = a.max() + rng.uniform(0.3, 0.8) * h_u
        if a_hi - a_lo < 0.04:  # a blob: a person still wipes a few centimetres
            mid = 0.5 * (a_hi + a_lo)
            a_lo, a_hi = mid - 0.02, mid + 0.02
        b_first, b_last = b.min() + 0.7 * h_w, b.max() - 0.7 * h_w
        if b_first >= b_last:
            lanes = np.array([0.5 * (b.min() + b.max())])
        else:
            n_lanes = 1 + int(np.ceil((b_last - b_first) / (1.7 * h_w)))
            lanes = np.linspace(b_first, b_last, n_lanes)
        if w[0] < 0:  # the lane farthest from the robot (smallest x) first: x falls as b grows when w[0] < 0
            lanes = lanes[::-1]
        ends = [a_lo, a_hi]
        # Stroke k runs along lane k (extra strokes stay on the last lane); a short shift joins lanes. An
        # odd number of strokes ends the wipe at the scribble's right end: there, back, there.
        n_strokes = max(3, len(lanes) + 1 - len(lanes) % 2)
        knots = [m + (ends[0] + rng.normal(0, 0.003)) * u + (lanes[0] + rng.normal(0, 0.002)) * w]
        for k in range(n_strokes):
            lane = min(k, len(lanes) - 1)
            bj = lanes[lane] + rng.normal(0, 0.002)
            if k > 0 and lane != min(k - 1, len(lanes) - 1):
                knots.append(m + ends[k % 2] * u + bj * w)
            knots.append(m + (ends[(k + 1) % 2] + rng.normal(0, 0.003)) * u + bj * w)
        knots = clip_to_contact(np.array(knots))
        v_mean = rng.uniform(0.07, 0.14)
        first = knots[1] - knots[0]
        start_dev = float(np.clip(rng.normal(0, np.deg2rad(8)), -np.deg2rad(15), np.deg2rad(15)))
        segs: list[Segment] = []
        self._descend(rng, knots[0], np.arctan2(first[1], first[0]) + start_dev, segs)
        for k0, k1 in zip(knots[:-1], knots[1:]):
            p0, p1 = np.array([*k0, self.z]), np.array([*k1, self.z])
            jitter = rng.normal(0, 0.002, 2)
            segs.append(Segment("stroke", self._stroke_time(rng, p0, p1, v_mean), _line(p0, p1, jitter), p1))
        last = knots[-1] - knots[-2]
        self._lift(rng, knots[-1], np.arctan2(last[1], last[0]), segs)
        params = {"n_strokes": n_strokes, "n_lanes": len(lanes), "v_mean": v_mean,
                  "start_deviation": start_dev, "main_direction": u.tolist()}
        return self._finish(rng, "wipe", segs, params)

    def plan_sweep(self, spec: DirtSpec, rng: np.random.Generator) -> Plan:
        lentils = spec.points()
        drop, heading, half, in_lane = sweep_line(lentils)
        drop = drop + rng.normal(0, 0.003, 2)
        drop = clip_to_contact([edge_reach_x(drop[1]) - rng.uniform(0.0, 0.004), drop[1]], front_margin=0.0, edge=True)[0]
        u = np.array([np.cos(heading), np.sin(heading)])
        # Start behind the farthest lentil of the swath (along the stroke), by a few millimetres to 2 cm.
        behind = ((lentils[in_lane] - drop) @ u).min() if in_lane.any() else ((lentils - drop) @ u).min()
        start = clip_to_contact(drop + (behind - sponge_reach(u) - rng.uniform(0.005, 0.02)) * u)[0]
        v_mean = rng.uniform(0.07, 0.14)
        segs: list[Segment] = []
        # The start direction varies a little: a control point off the line bends the first part sideways.
        chord = drop - start
        normal = np.array([-chord[1], chord[0]])
        c = clip_to_contact(start + 0.5 * chord + normal * rng.normal(0, 0.06))[0]
        d0 = c - start
        deviation = float(np.arctan2(d0[1], d0[0]) - np.arctan2(chord[1], chord[0]))
        self._descend(rng, start, np.arctan2(d0[1], d0[0]), segs)
        p0, pc, p1 = np.array([*start, self.z]), np.array([*c, self.z]), np.array([*drop, self.z])
        segs.append(Segment("stroke", self._stroke_time(rng, p0, p1, v_mean) * 1.1, _within_reach(_bezier(p0, pc, p1)), p1))
        d1 = p1[:2] - pc[:2]
        self._lift(rng, drop, np.arctan2(d1[1], d1[0]), segs)
        params = {"n_strokes": 1, "drop_y": float(drop[1]), "heading": float(heading), "lentils_in_lane": int(in_lane.sum()),
                  "v_mean": v_mean, "start_deviation": deviation}
        return self._finish(rng, "sweep", segs, params)


# Where a sweep pushes the lentils over the table's edge: where the arm reaches past it (`edge_reach_x`),
# with the sponge turned by ~30° so that its long side leads. Towards the robot's midline the wrist turns
# the sponge by 70-80° (its long side along the stroke) and stops it short of the edge, so a straight
# stroke there only pushes the lentils aside; a person who can reach the box only on the right sweeps
# towards the right. `DROP_YS` are the candidate drop points' y: four over y 0.20–0.25 and the arm's last
# reach at 0.27 (clipped 5 mm inside it), for lentils that a stroke's right end slid along the edge past
# y 0.26: from the far right corner (x < −0.235, y > 0.215), which the arm cannot get behind, a stroke
# slides a third of them there (seeds 5306 and 5381, the teacher's frames: 75 and 83 % in the bin after
# three passes with drops up to 0.25, the rest at y 0.27–0.31; 100 and 100 % with the drop at 0.27).
DROP_YS = np.r_[np.linspace(0.20, 0.25, 4), 0.27]
DROP_Y = (float(DROP_YS.min()), float(DROP_YS.max()))  # the span of the drop points
# Lentils aimed at in the far right corner (their centre at x < FAR_RIGHT[0], y > FAR_RIGHT[1]) lie at
# the right end of a sponge that cannot start behind them (the arm reaches y ≤ 0.23 at x −0.27): to the
# drop at 0.25 the right end lets one or two of a group slide off it and along the edge past the bin; to
# 0.27 one of the five stays on the table. Their drop is FAR_RIGHT_DROP_Y (the corners layout's far right
# group alone, the teacher's frames, the layout and three jittered copies, in the bin after one pass:
# drop 0.25 60/60/80/60 %, 0.255, 0.26 and 0.265 80/100/100/100 %, 0.27 80/80/80/80 %;
# `experiments/sweep_groups/corner_yield.py --drop-y`).
FAR_RIGHT = (-0.235, 0.215)
FAR_RIGHT_DROP_Y = 0.26


def in_far_right(point) -> bool:
    """Whether the table point (2,) lies in the far right corner (x < FAR_RIGHT[0], y > FAR_RIGHT[1])."""
    return bool(point[0] < FAR_RIGHT[0] and point[1] > FAR_RIGHT[1])


# Stroke directions (rad from +x, towards the robot) a sweep may take: 20-65° to the right, so that the
# sponge's long side, turned by 30-45° at the edge, lies across the stroke (a straight stroke slides the
# lentils along it and off its right end).
HEADINGS = np.deg2rad(np.linspace(20.0, 65.0, 19))
# Steeper strokes, nearly along the edge, taken only where they carry more lentils than any of `HEADINGS`:
# lentils near the front on the left (x > −0.20, y < 0.06), which no stroke at 65° or less holds in its
# swath. Along the edge the wrist turns the sponge by 70-80°, so its long side lies across the table's
# edge and pushes what lies in front of it along the edge to the drop point (seed 5316, the teacher's
# frames: three lentils at x −0.18…−0.20, y 0.03–0.05 left after three passes, 81 % in the bin; 100 %
# with these).
STEEP_HEADINGS = np.deg2rad(np.linspace(67.5, 85.0, 8))
# A lentil near either end of the sponge's long side slides off that end instead of being pushed (the
# side is inclined to the stroke): the swath a stroke counts on is the sponge's reach less this margin.
SWATH_MARGIN = 0.02
# Groups of lentils: lentils closer than GROUP_GAP are in one group. Where two or more groups each hold
# at least GROUP_SHARE of the lentils and GROUP_MIN of them, a sweep takes the one farthest to the left
# first and leaves the others for the next pass. The count of lentils in a swath would often pick between
# two groups of about equal size by a lentil or two, which one image cannot tell apart: a network trained
# on such choices aims between the groups. Two groups of `apart` tables lie ≥ 6 cm apart in y. Left
# first, because the last stroke then ends where the earlier one's leftovers do not lie in its way (the
# teacher's frames, seeds 5381 and 5384: 83 and 100 % left first, 79 and 91 % right first).
GROUP_GAP = 0.05
GROUP_SHARE = 0.25
GROUP_MIN = 3


def lentil_groups(lentils, gap: float = GROUP_GAP) -> np.ndarray:
    """(n,) int labels 0, 1, … of the groups of lentils (n, 2): single linkage at `gap` (m)."""
    lentils = np.asarray(lentils, float).reshape(-1, 2)
    near = np.linalg.norm(lentils[:, None] - lentils[None], axis=2) < gap
    labels = np.full(len(lentils), -1)
    for i in range(len(lentils)):
        if labels[i] >= 0:
            continue
        labels[i] = label = labels.max() + 1
        stack = [i]
        while stack:
            j = stack.pop()
            for k in np.flatnonzero(near[j] & (labels < 0)):
                labels[k] = label
                stack.append(k)
    return labels


def target_group(lentils) -> np.ndarray:
    """(n,) bool: the lentils (n, 2) a sweep aims at first: the leftmost (smallest y) group holding
    `GROUP_SHARE` of them (and `GROUP_MIN`) where two or more do, else all."""
    lentils = np.asarray(lentils, float).reshape(-1, 2)
    labels = lentil_groups(lentils)
    sizes = np.bincount(labels) if len(labels) else np.zeros(0, int)
    big = np.flatnonzero(sizes >= max(GROUP_MIN, GROUP_SHARE * len(lentils)))
    if len(big) < 2:
        return np.ones(len(lentils), bool)
    leftmost = min(big, key=lambda g: lentils[labels == g, 1].mean())
    return labels == leftmost


def _best_stroke(lentils, target, headings, drop_ys=DROP_YS):
    """(score, drop, heading, half, swath mask) of the stroke to one of `drop_ys` through `headings` with
    the most `target` lentils in its swath, then the most lentils; ties as `sweep_line` says."""
    best = None
    for y_drop in drop_ys:
        drop = np.array([float(edge_reach_x(y_drop)), y_drop])
        scores, halves, masks = [], [], []
        for h in headings:
            u, w = np.array([np.cos(h), np.sin(h)]), np.array([-np.sin(h), np.cos(h)])
            half = sponge_reach(w) - SWATH_MARGIN
            d = lentils - drop
            mask = (d @ u < 0) & (np.abs(d @ w) <= half)
            scores.append(int((mask & target).sum()) * (len(lentils) + 1) + int(mask.sum()))
            halves.append(half)
            masks.append(mask)
        scores = np.array(scores)
        first = int(np.argmax(scores))
        last = first + int(np.argmin(scores[first:] == scores[first])) - 1 if (scores[first:] < scores[first]).any() else len(scores) - 1
        k = (first + last) // 2
        if best is None or scores[first] > best[0]:
            best = (scores[first], drop, float(headings[k]), halves[k], masks[k])
    return best


def sweep_line(lentils) -> tuple[np.ndarray, float, float, np.ndarray]:
    """The stroke that carries the most of the lentils (n, 2) over the edge: (drop point (2,), heading
    (rad), the swath's half-width (m), which lentils lie in the swath (n,) bool).

    Candidate strokes end at the table's edge at y in `DROP_YS` and arrive along one of `HEADINGS` (or of
    `STEEP_HEADINGS`, where one of those carries more); a lentil is in a stroke's swath when it lies behind
    the drop point within the sponge's smallest reach across the stroke. Where the lentils lie in separate
    groups, the stroke counts those of `target_group` first. Ties (a plateau of headings holding as many)
    take the middle of the first plateau of the best drop point, so the swath is centred on the group it
    covers."""
    lentils = np.asarray(lentils, float).reshape(-1, 2)
    target = target_group(lentils)
    drop_ys = [FAR_RIGHT_DROP_Y] if target.any() and in_far_right(lentils[target].mean(axis=0)) else DROP_YS
    best = _best_stroke(lentils, target, HEADINGS, drop_ys)
    steep = _best_stroke(lentils, target, STEEP_HEADINGS, drop_ys)
    if steep[0] > best[0]:
        best = steep
    return best[1], best[2], best[3], best[4]


def covered_fraction(points, path_xy, yaw, in_contact=None) -> float:
    """Fraction of table points (n, 2) under the sponge face at some path sample.

    path_xy (T, 2) face centres, yaw (T,) rad (0 = palm down, fingers forward), in_contact (T,) bool.
    """
    points = np.asarray(points, float)
    path_xy, yaw = np.asarray(path_xy, float), np.broadcast_to(np.asarray(yaw, float), (len(path_xy),))
    if in_contact is not None:
        path_xy, yaw = path_xy[in_contact], yaw[in_contact]
    covered = np.zeros(len(points), bool)
    e_x = np.stack([-np.cos(yaw), -np.sin(yaw)], 1)
    e_y = np.stack([-np.sin(yaw), np.cos(yaw)], 1)
    for c, ex, ey in zip(path_xy, e_x, e_y):
        d = points - c
        covered |= (np.abs(d @ ex) <= SPONGE_HALF[0]) & (np.abs(d @ ey) <= SPONGE_HALF[1])
    return float(covered.mean()) if len(points) else 1.0
