"""`icub-drake tpgmm-study`: the paper's Fig. 4, GMR error against the number of demonstrations.

For each count ``c`` in ``--counts`` and each of ``--draws`` random draws, fit a TP-GMM on ``c``
demonstrations sampled without replacement from the training split, reproduce every validation
demonstration from its own frames and take the mean trajectory error (metres). The result is a CSV
(one row per count: mean and std over draws) and a PNG, written atomically into ``--out``, plus a JSON
with the full per-draw table and how the run was made. The chosen count is the smallest whose mean
error is within ``--tolerance`` (relative) of the best mean; the paper chose 70 this way by eye.

Data: ``--synthetic`` generates wipe-like demonstrations (:mod:`icub_drake.learning.synthetic`);
``--dataset FILE.npz`` reads a prepared split with arrays ``X_train (n_demos, n_steps, n_dims)``,
``A_train (n_demos, n_frames, n_dims, n_dims)``, ``b_train (n_demos, n_frames, n_dims)`` and the same
with ``_val`` (post-processed as in :mod:`icub_drake.learning.postprocess`).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import io
import json
import os
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np

from icub_drake.campaign.seeds import seed_arg

DEFAULT_COUNTS = "5,10,20,30,50,70,100,150,200,300,500"
SPLIT_KEYS = ("X_train", "A_train", "b_train", "X_val", "A_val", "b_val")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--synthetic", action="store_true", help="use generated wipe-like demonstrations")
    source.add_argument("--dataset", type=Path, metavar="FILE", help=f"npz split with arrays {', '.join(SPLIT_KEYS)}")
    parser.add_argument("--n-train", type=int, default=500, help="synthetic training demonstrations (default 500)")
    parser.add_argument("--n-val", type=int, default=200, help="synthetic validation demonstrations (default 200)")
    parser.add_argument("--n-steps", type=int, default=200, help="samples per synthetic demonstration (default 200)")
    parser.add_argument("--counts", default=DEFAULT_COUNTS, help=f"comma-separated demo counts (default {DEFAULT_COUNTS})")
    parser.add_argument("--draws", type=int, default=10, help="random draws per count (default 10)")
    parser.add_argument("--n-components", type=int, default=5, help="TP-GMM components (default 5, as the paper)")
    parser.add_argument("--method", default="product-then-gmr", choices=("product-then-gmr", "gmr-then-product"),
                        help="product of the frames' Gaussians then GMR, or GMR per frame then the product "
                             "(default product-then-gmr)")
    parser.add_argument("--tolerance", type=float, default=0.05, help="relative margin to the best mean error (default 0.05)")
    parser.add_argument("--seed", type=seed_arg, default=0, help="seed of the data generator and the draws (default 0)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def load_split(path: Path) -> dict[str, np.ndarray]:
    """Read and shape-check a ``--dataset`` npz."""
    if path.is_dir():
        raise ValueError(
            f"--dataset {path} is a folder; export its Fig. 4 split first (icub-drake demos --out {path} --fig4 "
            f"FILE.npz --task wipe) and give that npz, with arrays {', '.join(SPLIT_KEYS)}"
        )
    if not path.exists():
        raise FileNotFoundError(f"--dataset {path} does not exist")
    with np.load(path) as data:
        missing = [k for k in SPLIT_KEYS if k not in data]
        if missing:
            raise ValueError(f"--dataset {path} lacks arrays {missing}; expected {', '.join(SPLIT_KEYS)}")
        return {k: np.asarray(data[k], dtype=float) for k in SPLIT_KEYS}


def synthetic_split(n_train: int, n_val: int, n_steps: int, seed: int) -> dict[str, np.ndarray]:
    from .synthetic import make_wipe_demos

    X, A, b = make_wipe_demos(n_train + n_val, n_steps=n_steps, random_state=seed)
    return {"X_train": X[:n_train], "A_train": A[:n_train], "b_train": b[:n_train],
            "X_val": X[n_train:], "A_val": A[n_train:], "b_val": b[n_train:]}


def parse_counts(text: str, n_train: int) -> list[int]:
    try:
        counts = sorted({int(c) for c in text.split(",") if c.strip()})
    except ValueError as exc:
        raise ValueError(f"--counts must be comma-separated integers; got {text!r}") from exc
    if not counts or counts[0] < 1 or counts[-1] > n_train:
        raise ValueError(f"--counts must lie in [1, {n_train}] (the training split's size); got {text!r}")
    return counts


def run_study(split, counts, draws, n_components, method, seed, progress=True) -> np.ndarray:
    """Validation error per (count, draw): -> errors (len(counts), draws), metres."""
    from tqdm import tqdm

    from .metrics import trajectory_error
    from .tp_gmm import TaskParameterizedGMM

    rng = np.random.default_rng(seed + 1)
    X, A, b = split["X_train"], split["A_train"], split["b_train"]
    t = split["X_val"][0, :, 0]
    errors = np.empty((len(counts), draws))
    with tqdm(total=len(counts) * draws, desc="tpgmm-study", unit="fit", disable=not progress, file=sys.stderr) as bar:
        for i, count in enumerate(counts):
            for r in range(draws):
                idx = rng.choice(X.shape[0], size=count, replace=False)
                model = TaskParameterizedGMM(n_components=n_components).fit(X[idx], A[idx], b[idx])
                mean, _ = model.reproduce(t, split["A_val"], split["b_val"], method=method)
                errors[i, r] = trajectory_error(mean, split["X_val"][..., 1:]).mean()
                bar.update()
    return errors


def choose_count(counts, mean_error, tolerance) -> int:
    """Smallest count whose mean error is within ``tolerance`` (relative) of the best mean error."""
    limit = mean_error.min() * (1.0 + tolerance)
    return int(counts[int(np.flatnonzero(mean_error <= limit)[0])])


def _write_atomic(path: Path, data: bytes) -> None:
    # Write next to the target, then rename: readers never see a half-written file.
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _plot(counts, mean, std, chosen, title) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.0), dpi=120)
    ax = fig.add_subplot()
    ax.errorbar(counts, 100 * mean, yerr=100 * std, marker="o", capsize=3)
    ax.axvline(chosen, color="tab:red", linestyle="--", label=f"chosen: {chosen} demos")
    ax.set_xscale("log")
    ax.set_xlabel("number of demonstrations")
    ax.set_ylabel("GMR trajectory error on validation [cm]")
    ax.set_title(title, fontsize=9)
    ax.legend()
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def run(args: argparse.Namespace) -> int:
    for name in ("n_train", "n_val", "n_steps", "draws", "n_components"):
        if getattr(args, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} must be >= 1; got {getattr(args, name)}")
    if args.synthetic:
        split = synthetic_split(args.n_train, args.n_val, args.n_steps, args.seed)
        source = f"synthetic (n_train={args.n_train}, n_val={args.n_val}, n_steps={args.n_steps}, seed={args.seed})"
    else:
        split = load_split(args.dataset)
        source = f"dataset {args.dataset}"
    counts = parse_counts(args.counts, split["X_train"].shape[0])
    errors = run_study(split, counts, args.draws, args.n_components, args.method, args.seed, not args.no_progress)
    mean, std = errors.mean(1), errors.std(1)
    chosen = choose_count(counts, mean, args.tolerance)

    from icub_drake import __version__ as version

    header = {
        "invoked_as": sys.argv,
        "arguments": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items() if not k.startswith("_")},
        "source": source, "n_train": int(split["X_train"].shape[0]), "n_val": int(split["X_val"].shape[0]),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "version": version, "python": platform.python_version(), "machine": platform.platform(),
        "chosen_n_demos": chosen, "error_unit": "m",
    }
    # The figure says what was measured, not where the file lay (the path is in the JSON beside it).
    title = (f"Fig. 4: GMR error against demonstrations\n{'synthetic data' if args.synthetic else 'demonstrations'}, "
             f"{header['n_val']} for validation, K = {args.n_components}, {args.method}, {args.draws} draws")
    args.out.mkdir(parents=True, exist_ok=True)
    text = io.StringIO()
    text.write(f"# {json.dumps(header)}\n")
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(["n_demos", "mean_error_m", "std_error_m", "n_draws"])
    for c, m, s in zip(counts, mean, std):
        writer.writerow([c, f"{m:.6f}", f"{s:.6f}", args.draws])
    _write_atomic(args.out / "fig4_study.csv", text.getvalue().encode())
    result = dict(header, counts=counts, errors_m=errors.round(8).tolist())
    _write_atomic(args.out / "fig4_study.json", (json.dumps(result, indent=2) + "\n").encode())
    _write_atomic(args.out / "fig4_study.png", _plot(np.array(counts), mean, std, chosen, title))
    print(f"chosen number of demonstrations: {chosen} (mean error {100 * mean[counts.index(chosen)]:.2f} cm, "
          f"best {100 * mean.min():.2f} cm); wrote {args.out}/fig4_study.{{csv,json,png}}")
    return 0
