"""Time scalings shared by the teacher's plans and the robot's passes (pure numpy)."""

from __future__ import annotations

import numpy as np


def min_jerk(s):
    """The minimum-jerk profile 10s³ − 15s⁴ + 6s⁵ of s clipped to [0, 1] (scalar or array)."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)
