"""Export a dataset's Fig. 4 split (500 fit / 200 val of the training set) as the npz that
`icub-drake tpgmm-study --dataset FILE` reads: X_* (n_demos, 200, 4) [t, x, y, z] with the phase time of
`learning.postprocess.phase_time`; A_* (n_demos, 4, 4, 4), b_* (n_demos, 4, 4): the root frame and the
initial, intermediate and final frames at table height (`learning.task_frames.task_frames`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def fig4_split(records: list[dict], table_z: float, task: str = "wipe") -> dict[str, np.ndarray]:
    from icub_drake.learning.task_frames import task_frames

    tasks = ("wipe", "sweep") if task == "both" else (task,)
    out = {}
    for part, name in (("fit", "train"), ("val", "val")):
        sel = [r for r in records if r["fig4"] == part and r["task"] in tasks]
        if not sel:
            raise ValueError(f"no {task} demonstrations in the '{part}' split")
        X = np.array([r["trajectory"] for r in sel], float)
        A, b = task_frames(np.array([r["frames"] for r in sel], float), z=table_z)
        out[f"X_{name}"], out[f"A_{name}"], out[f"b_{name}"] = X, A, b
    return out


def export_fig4(dataset_dir, path, task: str = "wipe") -> dict:
    import json

    from icub_drake.config import load_scenario
    from icub_drake.demonstrations.dataset import load_dataset, save_npz

    manifest = json.loads((Path(dataset_dir) / "manifest.json").read_text())
    table_z = float(load_scenario(manifest["scenario"]).table.xyz[2])
    split = fig4_split(load_dataset(dataset_dir), table_z, task)
    save_npz(Path(path), split)
    return {"n_train": len(split["X_train"]), "n_val": len(split["X_val"])}
