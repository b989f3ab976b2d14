"""Test-split figures of each network and of the mean of their readings (`mean_of_networks.MeanOfNetworks`), on
data set folders of `icub-drake demos` (e.g. v8's, and the per-family sets `benchmarks/appearance_families.py`
keeps): position and angle AME, task accuracy, trajectory AME through the TP-GMM.

    .venv/bin/python experiments/estimator_ensemble/offline.py --ckpt A.safetensors --ckpt B.safetensors \
        --dataset datasets/icub1000 [--dataset runs/appearance_families/all_200_seed11 ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ckpt", action="append", required=True, help="a network (repeatable)")
    ap.add_argument("--dataset", action="append", required=True, type=Path, help="a data set folder (repeatable)")
    args = ap.parse_args()
    from icub_drake.perception.data import load_demonstrations
    from icub_drake.perception.estimator import load_estimator
    from icub_drake.perception.evaluation import evaluate
    from mean_of_networks import MeanOfNetworks

    networks = {c: load_estimator(c, num_threads=2) for c in args.ckpt}
    readers = {**networks, "mean": MeanOfNetworks(networks.values())}
    print("| data set | " + " | ".join(readers) + " |")
    print("|---|" + "---|" * len(readers))
    for folder in args.dataset:
        data = load_demonstrations(folder)
        cells = []
        for reader in readers.values():
            r, _ = evaluate(reader, data, "test")
            cells.append(f"{r['position_ame_m'][-1]:.4f} m / {r['angle_ame_rad'][-1]:.3f} rad / "
                         f"{100 * r['task_accuracy']:.1f} % / {100 * r['trajectory_ame_m']:.2f} cm")
        print(f"| {folder.name} (n = {r['n']}) | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
