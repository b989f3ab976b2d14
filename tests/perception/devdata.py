"""DEVELOPMENT AND TEST DATA ONLY: rendered eye images with labels from the scripted teacher's *plan*.

The real demonstration dataset (`icub_drake.demonstrations`) labels an image with the frames of the
trajectory the robot actually executed; here the teacher's planned sponge path stands in for it (no
simulation of the arm), post-processed exactly as the paper does (`learning.postprocess`). The two
differ by the arm's tracking error, a few millimetres, which is why this is good enough for tests and
for choosing an architecture, and why nothing shipped is trained on it.

Usage (writes an npz readable by `icub_drake.perception.data.load_npz`)::

    .venv/bin/python -m tests.perception.devdata --count 400 --seed 0 --out /tmp/dev400.npz
"""

from __future__ import annotations

import argparse
import io

import numpy as np

from icub_drake.demonstrations.teacher import Teacher
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.learning.postprocess import process_recording

TASKS = ("wipe", "sweep")


def dev_labels(spec, table_z: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The teacher's planned demonstration of `spec` -> frames (3, 3) (x, y, theta), trajectory (200, 3)."""
    plan = Teacher(table_z).plan(spec, rng)
    times, points, _, _ = plan.sample(0.01)
    X, poses = process_recording(times, points, table_height=table_z)
    return poses, X[:, 1:]


def dev_draw(index: int, seed: int, table_z: float):
    """(dirt spec, frames, trajectory) of demo `index` of a seeded dev set (see `dev_sample`)."""
    rng = np.random.default_rng([seed, index])
    task = index % 2
    while True:  # the teacher refuses a few dirt layouts it cannot reach; draw again from the same stream
        spec = sample_dirt(rng, TASKS[task])
        try:
            frames, trajectory = dev_labels(spec, table_z, rng)
            return spec, frames, trajectory
        except ValueError:
            continue


def dev_sample(view, index: int, seed: int) -> tuple[np.ndarray, int, np.ndarray, np.ndarray]:
    """Demo `index` of a seeded dev set: image (240, 320, 3) uint8, task 0 wipe / 1 sweep, frames, trajectory.

    Tasks alternate (even index wipe) so any prefix is balanced; each index has its own generator, so a
    sample does not depend on how many were drawn before it.
    """
    spec, frames, trajectory = dev_draw(index, seed, view.scenario.table.xyz[2])
    return view.render(spec), index % 2, frames, trajectory


def render_dev_set(count: int, seed: int, view=None, progress: bool = False) -> dict[str, np.ndarray]:
    """images (N, 240, 320, 3) uint8, tasks (N,), frames (N, 3, 3), trajectories (N, 200, 3)."""
    from tqdm import tqdm

    from icub_drake.eye_view import EyeView

    view = EyeView() if view is None else view
    out = [dev_sample(view, i, seed) for i in tqdm(range(count), desc="dev images", disable=not progress)]
    images, tasks, frames, trajectories = (np.stack(a) for a in zip(*out))
    return {"images": images, "tasks": tasks.astype(np.int64), "frames": frames, "trajectories": trajectories}


def main() -> None:
    from icub_drake.io import write_atomic

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    data = render_dev_set(args.count, args.seed, progress=True)
    buf = io.BytesIO()
    np.savez_compressed(buf, **data)
    write_atomic(args.out, buf.getvalue())


if __name__ == "__main__":
    main()
