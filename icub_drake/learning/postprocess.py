"""The paper's post-processing of a recorded hand trajectory into TP-GMM data and frame labels.

Section III-B: frame 1 is where the tool first touches the table, frame 3 where it last touches it,
frame 2 the point at the median time between them; each frame's heading is the direction from its point
to the next point on the trajectory. The contact segment is resampled to 200 samples in time, which gives
the model's data ``[t, x, y, z]``.

Contact is decided from the trajectory alone: a sample is in contact when its height is within
``tolerance`` (default 1 cm) above ``table_height`` (or below it: a pressed sponge dips under the
surface). This works on recorded data, without force sensing.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_array, check_increasing, check_nonnegative, check_positive_int

N_STEPS = 200
# The time column runs 0.01 ... 2.0 for 200 steps (a nominal 2 s at 100 Hz, whatever the recording's
# duration). pbdlib scales its Data02 time by 0.1 instead, but the 1e-4 regularisation is absolute: with
# 5 components on 0.2 units each component's time variance (1.3e-4) is barely above it, which flattens
# the time-space regression; on synthetic wipes 2.0 lowers the validation AME from 1.07 cm to 0.86 cm.
PHASE_DURATION = 2.0
CONTACT_TOLERANCE = 0.01


def phase_time(n_steps: int = N_STEPS) -> np.ndarray:
    """The model's time column: (k + 1) * 2.0 / n_steps, i.e. 0.01 ... 2.0 for 200 steps -> (n_steps,)."""
    n_steps = check_positive_int(n_steps, "n_steps", minimum=2)
    return np.arange(1, n_steps + 1) * (PHASE_DURATION / n_steps)


def contact_span(positions, table_height=0.0, tolerance=CONTACT_TOLERANCE) -> tuple[int, int]:
    """First and last sample in contact: positions (n_samples, 3) -> (start, end) indices, inclusive."""
    positions = as_array(positions, "positions", 2, "(n_samples, 3)")
    if positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (n_samples, 3); got shape {positions.shape}")
    tolerance = check_nonnegative(tolerance, "tolerance")
    in_contact = positions[:, 2] - table_height <= tolerance
    if not np.any(in_contact):
        raise ValueError(
            f"no contact found: the lowest height is {positions[:, 2].min():.4g}, expected at least one sample "
            f"within tolerance={tolerance:g} of table_height={table_height:g}"
        )
    idx = np.flatnonzero(in_contact)
    if idx[-1] == idx[0]:
        raise ValueError(f"contact lasts one sample (index {idx[0]}); expected a contact segment of at least 2")
    return int(idx[0]), int(idx[-1])


def resample(times, positions, n_steps: int = N_STEPS) -> np.ndarray:
    """Positions at ``n_steps`` equally spaced times from times[0] to times[-1] (linear interpolation).

    times (n_samples,), strictly increasing; positions (n_samples, n_dims) -> (n_steps, n_dims).
    """
    times = as_array(times, "times", 1, "(n_samples,)")
    positions = as_array(positions, "positions", 2, "(n_samples, n_dims)")
    if positions.shape[0] != times.size:
        raise ValueError(f"positions must have shape ({times.size}, n_dims) to match times; got {positions.shape}")
    check_increasing(times, "times")
    grid = np.linspace(times[0], times[-1], check_positive_int(n_steps, "n_steps", minimum=2))
    return np.column_stack([np.interp(grid, times, positions[:, d]) for d in range(positions.shape[1])])


def headings(points) -> np.ndarray:
    """Direction from each point to the next: points (n_steps, >=2) -> theta (n_steps,) in (-pi, pi].

    The last point has no successor; it takes the direction from its predecessor to it.
    """
    step = np.diff(points[:, :2], axis=0)
    step = np.vstack([step, step[-1:]])
    return np.arctan2(step[:, 1], step[:, 0])


def intermediate_index(n_steps: int) -> int:
    """Index of the resampled point at the median time between contact start and end (first of a tie)."""
    return (n_steps - 1) // 2


def process_recording(times, positions, table_height=0.0, tolerance=CONTACT_TOLERANCE, n_steps=N_STEPS):
    """Turn one recording into model data and frame labels.

    times (n_samples,) in seconds, strictly increasing; positions (n_samples, 3) hand/tool position [x, y, z].
    Returns X (n_steps, 4) as [t, x, y, z] with t from :func:`phase_time`, and poses (3, 3): the initial,
    intermediate and final frames as (x, y, theta).
    """
    positions = as_array(positions, "positions", 2, "(n_samples, 3)")
    start, end = contact_span(positions, table_height, tolerance)
    contact = resample(np.asarray(times, dtype=float)[start : end + 1], positions[start : end + 1], n_steps)
    theta = headings(contact)
    idx = [0, intermediate_index(n_steps), n_steps - 1]
    poses = np.column_stack([contact[idx, 0], contact[idx, 1], theta[idx]])
    return np.column_stack([phase_time(n_steps), contact]), poses
