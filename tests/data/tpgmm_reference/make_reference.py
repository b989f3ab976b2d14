"""Make the TP-GMM reference figures with pbdlib-python itself, on demonstrations of this project.

Not run by CI or by the tests: ``tests/learning/test_tp_gmm_pbdlib.py`` reads what it writes beside
itself, ``reference.npz`` (numbers only) and ``README.md`` (the card: pbdlib's commit, the command, the
settings and where pbdlib's own choices differ from ours). Run it from the repository root::

    python tests/data/tpgmm_reference/make_reference.py /path/to/pbdlib-python

or with the path in ``PBDLIB_PYTHON``. The path is a clean git checkout of pbdlib-python
(https://github.com/itohdak/pbdlib-python), kept outside this repository and never copied into it.

pbdlib-python is Python 2 code. The script copies its ``pbdlib`` package into a temporary folder, converts
that copy with ``lib2to3`` (so it needs Python 3.11 or 3.12, which still ship lib2to3), expands its tabs to
8 columns as Python 2 read them (some lines mix tabs and spaces, which Python 3 refuses), and stubs three
imports pbdlib makes at import time but uses only elsewhere (termcolor: verbose prints; sklearn: the
scikit-learn initialisers and the old ``GMR`` class; IPython: notebook helpers). The checkout is not
modified. Every figure then comes from pbdlib's own code: ``GMM.em`` (E- and M-steps with a block-diagonal
dependency mask), ``GMM.compute_resp`` (the log-likelihood the stopping rule reads), ``GMM.marginal_model``,
``GMM.lintrans``, the products ``GMM * GMM`` and ``MVN * MVN``, ``MVN.transform`` and ``Model.condition``
(GMR). Only the time-bin initialisation and the stopping rule are written here, because pbdlib-python's
differ from the pipeline this project follows (pbdlib-matlab's ``demo_TPGMR01``); the card says how.

Data: ``icub_drake.learning.synthetic.make_wipe_demos`` (the generator behind ``icub-drake tpgmm-study
--synthetic``), 12 demonstrations of 200 points [t, x, y, z] with the paper's frames (root, initial,
intermediate, final); the first 10 are fitted, the frames of the last 2 are the new task parameters.
The demonstrations and frames are stored in the ``.npz``, so the test does not depend on the generator.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import importlib.util
import io
import os
import shutil
import subprocess
import sys
import tempfile
import types
from pathlib import Path

import numpy as np
from scipy.linalg import block_diag

HERE = Path(__file__).resolve().parent
REPOSITORY = "https://github.com/itohdak/pbdlib-python"
# 10 demonstrations from seed 20: EM ends at the 6th iteration at K = 5, where pbdlib-python's own rule
# would go on, so the figures pin the stopping rule down too.
SEED = 20
N_FIT, N_NEW = 10, 2
COMPONENTS = (3, 5)
# This project's pipeline (TaskParameterizedGMM's defaults, pbdlib-matlab's demo_TPGMR01 values).
REG, TOL, MAX_ITER, MIN_ITER = 1e-4, 1e-5, 100, 5
METHODS = ("product-then-gmr", "gmr-then-product")


def fail(message: str):
    raise SystemExit(f"error: {message}")


def pbdlib_commit(checkout: Path) -> str:
    if not (checkout / "pbdlib" / "gmm.py").is_file():
        fail(f"{checkout} has no pbdlib/gmm.py; expected a checkout of pbdlib-python ({REPOSITORY})")
    try:
        commit = subprocess.run(["git", "-C", str(checkout), "rev-parse", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(checkout), "status", "--porcelain", "--", "pbdlib"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError) as exc:
        fail(f"cannot read the git commit of {checkout} ({exc}); expected a git checkout, the card names it")
    if dirty:
        fail(f"{checkout}/pbdlib has local changes ({dirty.splitlines()[0]} ...); expected a clean checkout")
    return commit


def import_pbdlib(checkout: Path, workdir: Path):
    """pbdlib from a Python 3 conversion of ``checkout/pbdlib`` made in ``workdir``."""
    package = workdir / "pbdlib"
    shutil.copytree(checkout / "pbdlib", package)
    convert = subprocess.run([sys.executable, "-W", "ignore", "-m", "lib2to3", "-w", "-n", "--no-diffs", str(package)],
                             capture_output=True, text=True)
    if convert.returncode != 0:
        fail(f"lib2to3 could not convert pbdlib (Python {sys.version.split()[0]}; lib2to3 was removed in 3.13): "
             f"{convert.stderr.strip().splitlines()[-1] if convert.stderr.strip() else convert.returncode}")
    for source in package.rglob("*.py"):
        source.write_text(source.read_text().expandtabs(8))

    def stub(name, **attrs):
        module = types.ModuleType(name)
        module.__dict__.update(attrs)
        sys.modules.setdefault(name, module)
        return sys.modules[name]

    if importlib.util.find_spec("termcolor") is None:
        stub("termcolor", colored=lambda text, *args, **kwargs: text)
    if importlib.util.find_spec("sklearn") is None:
        stub("sklearn", mixture=stub("sklearn.mixture"))
    if importlib.util.find_spec("IPython") is None:
        stub("IPython", display=stub("IPython.display", display=None, Markdown=None, Latex=None))
    os.environ.setdefault("MPLBACKEND", "Agg")
    sys.path.insert(0, str(workdir))
    with contextlib.redirect_stdout(io.StringIO()):  # its optional GUI import reports on stdout
        import pbdlib
    if Path(pbdlib.__file__).resolve().parent != package.resolve():
        fail(f"imported pbdlib from {pbdlib.__file__}, not from the converted copy {package}")
    return pbdlib


def make_data():
    from icub_drake.learning.synthetic import make_wipe_demos

    X, A, b = make_wipe_demos(N_FIT + N_NEW, random_state=SEED)
    return X[:N_FIT], A[:N_FIT], b[:N_FIT], A[N_FIT:], b[N_FIT:]


def augmented(X, A, b):
    """pbdlib's multi-frame data: each sample seen from every frame, the frames side by side.

    X (n_demos, n_steps, D), A (n_demos, P, D, D), b (n_demos, P, D) -> (n_demos * n_steps, P * D),
    as pbdlib's multiple-coordinate-systems example builds it (``A^T (x - b)``: its frames are rotations).
    """
    local = np.einsum("npji,nspj->nspi", A, X[:, :, None, :] - b[:, None, :, :])
    return local.reshape(-1, A.shape[1] * A.shape[2])


def time_bins_init(gmm, data, n_frames, n_dims, n_components, mask):
    """Equal time bins [sep_i, sep_i+1) on column 0 (pbdlib-matlab's init_tensorGMM_timeBased)."""
    t = data[:, 0]
    sep = np.linspace(t.min(), t.max(), n_components + 1)
    priors, means, covariances = [], [], []
    for i in range(n_components):
        in_bin = data[(t >= sep[i]) & (t < sep[i + 1])]
        priors.append(len(in_bin))
        means.append(in_bin.mean(0))
        covariances.append((np.cov(in_bin.T) + REG * np.eye(n_frames * n_dims)) * mask)
    gmm.priors = np.array(priors, dtype=float) / sum(priors)
    gmm.mu = np.array(means)
    gmm.sigma = np.array(covariances)


def fit(pbd, data, n_frames, n_dims, n_components):
    """pbdlib's EM, one iteration per call, stopped by this project's rule. Returns (gmm, lls, own)."""
    mask = block_diag(*[np.ones((n_dims, n_dims))] * n_frames)
    reg = REG * np.eye(n_frames * n_dims)
    gmm = pbd.GMM(nb_states=n_components, nb_dim=n_frames * n_dims)
    time_bins_init(gmm, data, n_frames, n_dims, n_components, mask)
    own = pbd.GMM(nb_states=n_components, nb_dim=n_frames * n_dims)
    own.priors, own.mu, own.sigma = gmm.priors.copy(), gmm.mu.copy(), gmm.sigma.copy()
    lls = []
    for it in range(1, MAX_ITER + 1):
        # The average log-likelihood of the parameters this E-step uses: what em() records as LL[it].
        lls.append(float(np.mean(np.log(np.sum(gmm.compute_resp(data, norm=False), axis=0)))))
        gmm.em(data, reg=reg, maxiter=1, no_init=True, dep_mask=mask)
        if it > MIN_ITER and lls[-1] - lls[-2] < TOL:
            break
    # pbdlib's own loop from the same start, for the card: it first tests the rule one iteration later.
    own.em(data, reg=reg, maxiter=MAX_ITER, no_init=True, dep_mask=mask)
    return gmm, lls, own


def frame_blocks(gmm, n_frames, n_dims):
    """(P * D)-dim joint model -> means (P, K, D), covariances (P, K, D, D): the per-frame GMMs."""
    blocks = [gmm.marginal_model(slice(j * n_dims, (j + 1) * n_dims)) for j in range(n_frames)]
    return np.stack([m.mu for m in blocks]), np.stack([m.sigma for m in blocks]), blocks


def product_then_gmr(pbd, blocks, t, A, b):
    """Each frame's GMM to the global frame (+ reg I), product over frames per component, then GMR."""
    n_dims = A.shape[-1]
    product = None
    for model, A_j, b_j in zip(blocks, A, b):
        moved = model.lintrans(A_j, b_j)
        moved.sigma = moved.sigma + REG * np.eye(n_dims)
        product = moved if product is None else product * moved
    mean, cov = product.condition(t[:, None], slice(0, 1), slice(1, n_dims))
    return mean, cov + REG * np.eye(n_dims - 1)


def gmr_then_product(pbd, blocks, t, A, b):
    """GMR on time in each frame (+ reg I), each step's Gaussian to the global frame, product over frames."""
    n_dims = A.shape[-1]
    local = []
    for model in blocks:
        mean, cov = model.condition(t[:, None], slice(0, 1), slice(1, n_dims))
        local.append((mean, cov + REG * np.eye(n_dims - 1)))
    means, covs = [], []
    for step in range(t.size):
        fused = None
        for (mean, cov), A_j, b_j in zip(local, A, b):
            moved = pbd.MVN(mu=mean[step], sigma=cov[step]).transform(A_j[1:, 1:], b_j[1:])
            fused = moved if fused is None else fused * moved
        means.append(fused.mu)
        covs.append(fused.sigma)
    return np.array(means), np.array(covs)


def atomic_write(path: Path, write) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb") as handle:
            write(handle)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


CARD = """\
# TP-GMM reference figures made by pbdlib-python

`reference.npz` holds numbers only: demonstrations of this project, and what pbdlib-python fits and
reproduces from them. `tests/learning/test_tp_gmm_pbdlib.py` fits `icub_drake.learning`'s
`TaskParameterizedGMM` to the same demonstrations and compares. This card is written by
`make_reference.py` with the numbers; rerun it rather than editing either by hand.

- **pbdlib**: {repository}, commit
  `{commit}`
  (a Python 2 code base; its `setup.py` declares MIT). It stays outside this repository; nothing of its
  code is copied here.
- **Command** (from the repository root, Python {python}, numpy {numpy}):
  `python tests/data/tpgmm_reference/make_reference.py /path/to/pbdlib-python`
- **Runtime fixes**, made to a temporary copy, never to the checkout: `lib2to3` converts the package to
  Python 3; tabs expanded to 8 columns, as Python 2 read them (some lines mix tabs and spaces); stubs for
  `termcolor`, `sklearn` and `IPython`, imported by pbdlib at import time but used only by verbose prints,
  the scikit-learn initialisers, the old `GMR` class and notebook helpers, none of which runs here.
- **Data**: `icub_drake.learning.synthetic.make_wipe_demos({n_total}, random_state={seed})` (BSD-3-Clause,
  this project): {n_fit} demonstrations fitted (`X` {X_shape} as [t, x, y, z], t = 0.01 ... 2.0; frames `A`
  {A_shape}, `b` {b_shape}: root, initial, intermediate, final contact poses), and the frames of {n_new}
  more as new task parameters (`A_new`, `b_new`).
- **Settings**: K = {components}; `reg` = {reg:g} on every covariance, the EM tolerance {tol:g} on the
  signed change of the average log-likelihood, tested from iteration {min_iter_next} on, at most
  {max_iter} iterations.
- **Figures** per K (keys `k<K>_...`): `priors` (K,), `means` (4, K, 4), `covariances` (4, K, 4, 4) (each
  frame's block of pbdlib's joint model), `log_likelihoods` (n_iter,), and for each retrieval
  `product_then_gmr_{{mean,cov}}` / `gmr_then_product_{{mean,cov}}` (n_new, 200, 3[, 3]) for the new frames.
  EM iterations: {iterations}. File size {size_kb:.0f} KB, sha256 `{sha256}`.

## Where pbdlib-python's own choices differ from this project's, and how the script sets them

- **Initialisation.** pbdlib-python's `init_hmm_kbins` splits each demonstration into K bins by sample
  index, `round(linspace(0, n_steps, K + 1))`, every sample in a bin. This project follows pbdlib-matlab's
  `init_tensorGMM_timeBased`: K equal bins of the time values, `[sep_i, sep_i+1)`, which leaves the very
  last time out. Ours, because it is the TP-GMR pipeline of pbdlib-matlab's `demo_TPGMR01`, whose Data02
  figures this project also matches (`tests/learning/test_tp_gmm_reference.py`). The script computes these
  bins (means, `np.cov` + reg I) and hands them to pbdlib's `GMM`, masked to the per-frame blocks.
- **Frames' independence.** pbdlib-python fits its multi-frame GMM on the frames side by side with full
  covariances unless told otherwise (its multiple-coordinate-systems example does). The TP-GMM is a
  product of per-frame Gaussians, so the script passes `dep_mask` with the per-frame blocks: the joint
  Gaussian is then block-diagonal and its density is that product.
- **Regularisation.** `GMM.em(reg=float)` adds `reg**2 I` (a standard deviation); its default is 1e-8.
  This project's `reg`, like pbdlib-matlab's, is a variance, so the script passes the matrix `{reg:g} I`,
  which `em` adds as it is. pbdlib-python's `lintrans`, GMR and
  products add nothing; the script adds `{reg:g} I` where this project does (each frame's transformed
  covariance before the product, the GMR output covariance).
- **Stopping rule.** pbdlib-python's `em` tests `LL[it] - LL[it-1] < tol` from its 7th iteration
  (0-based `it > 5`); pbdlib-matlab's `EM_tensorGMM` and this project from the 6th, so they part where the
  regularised log-likelihood already changes by less than the tolerance at the 6th (Data02 at K = 3).
  Ours is pbdlib-matlab's, which the Data02 figures pin down (6 iterations at K = 3). The script runs
  pbdlib's `em` one iteration at a time and stops by this project's rule, reading the log-likelihood from
  pbdlib's `compute_resp`.
  pbdlib's own loop from the same start: {own_rule}.
- **Frames.** pbdlib-python's example expresses data in a frame as `A^T (x - b)` and its `lintrans`
  transforms precisions as `A Lambda A^T`, both right for rotations only; this project uses `A^-1 (x - b)`
  and `A Sigma A^T`, right for any invertible `A`. The frames here are rotations, where they agree.
- **Time.** pbdlib's demonstrations come with their own time scales (`demo_TPGMR01` multiplies Data02's
  by 0.1); this project's data run t = 0.01 ... 2.0 (`icub_drake.learning.postprocess.phase_time` says
  why: `reg` is absolute), and the script gives pbdlib the same data.
"""


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pbdlib", nargs="?", default=os.environ.get("PBDLIB_PYTHON"),
                        help="path of a pbdlib-python checkout (default: $PBDLIB_PYTHON)")
    parser.add_argument("--out", type=Path, default=HERE, help=f"output folder (default {HERE})")
    args = parser.parse_args(argv)
    if not args.pbdlib:
        fail("no pbdlib-python path: pass it as the argument or set PBDLIB_PYTHON")
    checkout = Path(args.pbdlib).resolve()
    commit = pbdlib_commit(checkout)
    if not args.out.is_dir():
        fail(f"--out {args.out} is not a folder")

    X, A, b, A_new, b_new = make_data()
    n_frames, n_dims = A.shape[1], A.shape[2]
    t = X[0, :, 0]
    figures = {"X": X, "A": A, "b": b, "A_new": A_new, "b_new": b_new, "reg": np.float64(REG),
               "tol": np.float64(TOL), "max_iter": np.int64(MAX_ITER), "seed": np.int64(SEED)}
    iterations, own_rule = [], []
    with tempfile.TemporaryDirectory() as workdir:
        pbd = import_pbdlib(checkout, Path(workdir))
        data = augmented(X, A, b)
        for K in COMPONENTS:
            gmm, lls, own = fit(pbd, data, n_frames, n_dims, K)
            means, covariances, blocks = frame_blocks(gmm, n_frames, n_dims)
            figures.update({f"k{K}_priors": gmm.priors, f"k{K}_means": means,
                            f"k{K}_covariances": covariances, f"k{K}_log_likelihoods": np.array(lls)})
            for method, retrieve in zip(METHODS, (product_then_gmr, gmr_then_product)):
                results = [retrieve(pbd, blocks, t, A_n, b_n) for A_n, b_n in zip(A_new, b_new)]
                key = f"k{K}_{method.replace('-', '_')}"
                figures[f"{key}_mean"] = np.stack([r[0] for r in results])
                figures[f"{key}_cov"] = np.stack([r[1] for r in results])
            iterations.append(f"{len(lls)} at K = {K}")
            gap = max(np.abs(own.mu - gmm.mu).max(), np.abs(own.sigma - gmm.sigma).max())
            own_rule.append(f"at K = {K} {'the same model' if gap < 1e-12 else f'another model (means or covariances up to {gap:.2g} apart)'}")
    for key, value in figures.items():
        if not np.all(np.isfinite(value)):
            fail(f"pbdlib's {key} is not finite; nothing written")

    npz = args.out / "reference.npz"
    atomic_write(npz, lambda handle: np.savez_compressed(handle, **figures))
    blob = npz.read_bytes()
    card = CARD.format(
        repository=REPOSITORY, commit=commit, python=sys.version.split()[0], numpy=np.__version__,
        n_total=N_FIT + N_NEW, seed=SEED, n_fit=N_FIT, n_new=N_NEW, X_shape=X.shape, A_shape=A.shape,
        b_shape=b.shape, components=" and ".join(map(str, COMPONENTS)), reg=REG, tol=TOL, max_iter=MAX_ITER,
        min_iter_next=MIN_ITER + 1, iterations=", ".join(iterations), size_kb=len(blob) / 1024,
        sha256=hashlib.sha256(blob).hexdigest(), own_rule="; ".join(own_rule),
    )
    atomic_write(args.out / "README.md", lambda handle: handle.write(card.encode()))
    print(f"wrote {npz} ({len(blob) / 1024:.0f} KB) and its README.md; pbdlib {commit}; EM iterations "
          f"{', '.join(iterations)}")


if __name__ == "__main__":
    main()
