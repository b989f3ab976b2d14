"""The README's top figure: one sweep episode seen by the right eye, look by look, with the network's frames.

    .venv/bin/python docs/figures/make_readme_figure.py [--task sweep] [--seed 5501] [--out docs/figures/readme_sweep.png]

Runs `icub_drake.run_episode(task, seed=seed, frames="cnn")` into a temporary run folder and tiles its
``pass_<k>.png`` images (what the eye saw before each pass, the predicted frames and the planned path
drawn on it; "clean: pass skipped" when the look saw a clean table), each titled with the fraction
cleaned after its pass. Prints the
caption; the figure's own metadata says how it was made.
"""

from __future__ import annotations

import argparse
import io
import subprocess
import tempfile
from pathlib import Path



def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("wipe", "sweep"), default="sweep")
    parser.add_argument("--seed", type=int, default=5501)
    parser.add_argument("--out", default="docs/figures/readme_sweep.png")
    args = parser.parse_args(argv)
    import cv2
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import icub_drake
    from icub_drake.io import write_atomic

    with tempfile.TemporaryDirectory() as tmp:
        result = icub_drake.run_episode(args.task, seed=args.seed, frames="cnn", out=Path(tmp) / "run", video=False,
                                        replay=False)
        shots = [cv2.cvtColor(cv2.imread(str(Path(tmp) / "run" / f"pass_{k + 1}.png")), cv2.COLOR_BGR2RGB)
                 for k in range(len(result.looks))]
    what = "ink removed" if args.task == "wipe" else "lentils in the bin"
    fig, axes = plt.subplots(1, len(shots), figsize=(3.2 * len(shots), 2.7), squeeze=False)
    before = 0.0
    for k, (ax, shot) in enumerate(zip(axes[0], shots)):
        ax.imshow(shot)
        task = result.task_predicted[k]
        ax.set_title(f"look {k + 1}: clean, pass skipped" if task == "none" else
                     f"look {k + 1}: {task}, {before:.0%} → {result.cleaned[k]:.0%} {what}", fontsize=8)
        before = result.cleaned[k]
    for ax in axes[0]:
        ax.axis("off")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    command = f".venv/bin/python docs/figures/make_readme_figure.py --task {args.task} --seed {args.seed}"
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": f"icub_drake {icub_drake.__version__}, commit {commit}",
                                                         "Description": command})
    write_atomic(args.out, buffer.getvalue())
    print(f"The right eye before each pass of a {args.task} (seed {args.seed}) with the shipped network's three "
          f"frames and the TP-GMM's path drawn; {', '.join(f'{c:.0%}' for c in result.cleaned)} {what} after "
          f"passes 1–{len(result.cleaned)}. `{command}`")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
