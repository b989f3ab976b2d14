"""Table I, task accuracy, trajectory error through the TP-GMM, and Fig. 6 for a trained estimator.

- Table I: per frame (initial, intermediate, final) the mean position error (m) and mean |wrapped angle
  error| (rad) of the predicted frames against the labels (`learning.metrics.frame_errors`).
- Trajectory AME: one TP-GMM per task (K = 5) fitted on 70 demonstrations of that task drawn (seeded)
  from the "fit" split, with 4 frames (root first, `learning.task_frames.task_frames`) and data
  [t, x, y, z], t = `learning.postprocess.phase_time()`; each test demo is reproduced from its *predicted*
  frames with the model of its *predicted* task and compared with the demonstrated trajectory
  (`learning.metrics.trajectory_error`). The same with the true frames is reported as the floor the
  TP-GMM alone allows.
- Fig. 6: the fc2 features ("FullConn 2") of every image, PCA to 3D, coloured by task.
"""

from __future__ import annotations

import io

import numpy as np

from icub_drake.learning.metrics import frame_errors, trajectory_error
from icub_drake.learning.postprocess import phase_time
from icub_drake.learning.task_frames import task_frames
from icub_drake.learning.tp_gmm import TaskParameterizedGMM

from .data import TASKS, FrameData

FRAME_NAMES = ("initial", "intermediate", "final")
PAPER_TABLE_I = {"position_m": [0.0594, 0.0572, 0.0533, 0.0566], "angle_rad": [1.3234, 0.5486, 0.4142, 0.7621],
                 "trajectory_ame_m": 0.033}


def fit_tpgmms(data: FrameData, split: str = "fit", n_demos: int = 70, n_components: int = 5, seed: int = 0):
    """-> ({task name: fitted TaskParameterizedGMM}, frame_z, {task: demo indices used})."""
    if data.trajectories is None:
        raise ValueError("the dataset has no trajectories; the trajectory AME needs them")
    idx = data.split(split)
    frame_z = float(np.median(data.trajectories[idx][:, :, 2]))
    rng = np.random.default_rng(seed)
    t = phase_time(data.trajectories.shape[1])
    models, used = {}, {}
    for k, task in enumerate(TASKS):
        pool = idx[data.tasks[idx] == k]
        if len(pool) < 2:
            raise ValueError(f"split {split!r} has {len(pool)} {task} demos; expected at least 2 to fit a TP-GMM")
        pick = np.sort(rng.choice(pool, size=min(n_demos, len(pool)), replace=False))
        X = np.concatenate([np.broadcast_to(t[None, :, None], (len(pick), len(t), 1)), data.trajectories[pick]], -1)
        A, b = task_frames(data.frames[pick], z=frame_z)
        models[task] = TaskParameterizedGMM(n_components=n_components).fit(X, A, b)
        used[task] = pick
    return models, frame_z, used


def reproduce(models: dict, frame_z: float, tasks: np.ndarray, frames: np.ndarray, n_steps: int = 200) -> np.ndarray:
    """tasks (N,) int, frames (N, 3, 3) -> trajectories (N, n_steps, 3) from each task's TP-GMM."""
    t = phase_time(n_steps)
    out = np.empty((len(frames), n_steps, 3))
    for k, task in enumerate(TASKS):
        sel = np.flatnonzero(np.asarray(tasks) == k)
        if sel.size:
            A, b = task_frames(frames[sel], z=frame_z)
            out[sel] = models[task].reproduce(t, A, b)[0]
    return out


def save_tpgmms(path, models: dict, frame_z: float, used: dict) -> None:
    """npz with <task>_priors (K,), <task>_means (4, K, 4), <task>_covariances (4, K, 4, 4), <task>_demos,
    frame_z: the height given to the table frames (`task_frames(poses, z=frame_z)`)."""
    from icub_drake.io import write_atomic

    arrays = {"frame_z": np.array(frame_z)}
    for task, m in models.items():
        arrays |= {f"{task}_priors": m.priors_, f"{task}_means": m.means_, f"{task}_covariances": m.covariances_,
                   f"{task}_demos": used[task]}
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    write_atomic(path, buf.getvalue())


def pca3(features: np.ndarray) -> np.ndarray:
    """features (N, F) -> (N, 3) projections on the first three principal components."""
    centred = features - features.mean(0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    return centred @ vt[:3].T


def fig6_png(features: dict[str, np.ndarray], tasks: np.ndarray) -> bytes:
    """One 3D scatter per feature set (name -> (N, F)), wipe blue, sweep purple as in the paper."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(5.5 * len(features), 5))
    for i, (name, f) in enumerate(features.items()):
        p = pca3(f.astype(np.float64))
        ax = fig.add_subplot(1, len(features), i + 1, projection="3d")
        for k, (task, colour) in enumerate(zip(TASKS, ("tab:blue", "tab:purple"))):
            s = tasks == k
            ax.scatter(p[s, 0], p[s, 1], p[s, 2], s=6, c=colour, label=task, depthshade=False)
        ax.set(title=f"PCA of fc2: {name}", xlabel="PC1", ylabel="PC2", zlabel="PC3")
        ax.legend()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    return buf.getvalue()


def evaluate(estimator, data: FrameData, split: str = "test", tpgmm_seed: int = 0) -> tuple[dict, dict]:
    """-> (results dict for JSON, extras: fitted TP-GMMs, frame_z, demos used, predictions)."""
    idx = data.split(split)
    pred = estimator.predict(data.images[idx])
    pos_err, ang_err = frame_errors(pred["frames"], data.frames[idx])
    results = {
        "split": split, "n": int(len(idx)), "frames": list(FRAME_NAMES),
        "position_ame_m": [*pos_err.mean(0).tolist(), float(pos_err.mean())],
        "angle_ame_rad": [*ang_err.mean(0).tolist(), float(ang_err.mean())],
        "task_accuracy": float((pred["tasks"] == data.tasks[idx]).mean()),
        "per_task": {task: {"position_ame_m": float(pos_err[data.tasks[idx] == k].mean()),
                            "angle_ame_rad": float(ang_err[data.tasks[idx] == k].mean())}
                     for k, task in enumerate(TASKS) if (data.tasks[idx] == k).any()},
    }
    extras = {"predictions": pred}
    if data.trajectories is not None:
        models, frame_z, used = fit_tpgmms(data, seed=tpgmm_seed)
        true_traj = data.trajectories[idx]
        gen = reproduce(models, frame_z, pred["tasks"], pred["frames"], true_traj.shape[1])
        floor = reproduce(models, frame_z, data.tasks[idx], data.frames[idx], true_traj.shape[1])
        lengths = np.linalg.norm(np.diff(true_traj, axis=1), axis=-1).sum(-1)
        results |= {"trajectory_ame_m": float(trajectory_error(gen, true_traj).mean()),
                    "trajectory_ame_true_frames_m": float(trajectory_error(floor, true_traj).mean()),
                    "mean_demo_length_m": float(lengths.mean()), "tpgmm": {"n_components": 5, "demos_per_task": 70,
                                                                          "split": "fit", "seed": tpgmm_seed, "frame_z": frame_z}}
        extras |= {"models": models, "frame_z": frame_z, "used": used}
    return results, extras


def markdown_table(results: dict, label: str) -> str:
    """Table I's shape: rows metres / radians, columns initial, intermediate, final, mean; then the rest."""
    def row(name, v):
        return f"| {name} | " + " | ".join(f"{x:.4f}" for x in v) + " |"

    lines = [f"**{label}** ({results['split']} split, n = {results['n']})", "",
             "| | initial | intermediate | final | mean |", "|---|---|---|---|---|",
             row("position AME (m)", results["position_ame_m"]), row("angle AME (rad)", results["angle_ame_rad"]),
             row("paper, m", PAPER_TABLE_I["position_m"]), row("paper, rad", PAPER_TABLE_I["angle_rad"]), "",
             f"- task accuracy: {100 * results['task_accuracy']:.1f} %"]
    if "trajectory_ame_m" in results:
        lines += [f"- trajectory AME (predicted frames → TP-GMM): {100 * results['trajectory_ame_m']:.2f} cm "
                  f"(paper 3.3 cm); with the true frames: {100 * results['trajectory_ame_true_frames_m']:.2f} cm; "
                  f"mean demo length {100 * results['mean_demo_length_m']:.1f} cm (paper 22.4 cm)"]
    return "\n".join(lines) + "\n"
