"""Training loop for both architectures: seeded, resumable, with a validation curve (CSV + PNG).

`train` fits on one split (default "fit", the paper's 500) and validates on another ("val", 200) after
every epoch. After every epoch it writes, atomically (first removing the temporaries a killed run left), beside the checkpoint path ``out``:
``<stem>.resume.pt`` (model, optimiser, scheduler, curve; a `weights_only` torch file), ``<stem>.curve.csv``
and ``<stem>.curve.png``; at the end ``out`` itself (`checkpoint.save_checkpoint`). Re-running with the
same arguments resumes from the resume file, and the result equals an uninterrupted run: every epoch
reseeds torch from (seed, epoch), so shuffling, dropout and augmentation do not depend on where a run
was stopped.

With `init` (a checkpoint of the same architecture) training starts from that checkpoint's weights, and
keeps its crop and normaliser (the weights were learnt on those inputs and output scales): a network
fine-tuned on a new data set, with a replay of the old ones beside it. The checkpoint's sha256 is in the
run's metadata (``init_sha256``), so a resume file of a run from another start is refused.

Recipes (`RECIPES`): the paper's — SGD lr 0.001, momentum 0.9 (Section III-C), Caffe's AlexNet weight
decay 5e-4, MSE on per-coordinate normalised labels, no augmentation; the default's — AdamW with a
one-cycle schedule, a distance loss (the metric is a mean distance, and a distance is less pulled by the
demonstrators' outliers than its square), cross-entropy on the task, photometric augmentation only.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from tqdm import tqdm

from icub_drake.io import remove_stale_temporaries, write_atomic
from icub_drake.learning.metrics import frame_errors
from icub_drake.signals import raise_if_interrupted

from .checkpoint import save_checkpoint
from .data import FrameData, Normaliser, prepare_images
from .networks import ARCHS


@dataclass(frozen=True)
class Recipe:
    epochs: int
    batch_size: int
    lr: float
    weight_decay: float
    optimizer: str  # "sgd" (momentum 0.9) or "adamw" (one-cycle)
    augment: bool


RECIPES = {
    # 3 epochs is what a 2-core CPU affords (~6 min an epoch); the paper trained for 230 000 iterations:
    # on a GPU pass --epochs 300 or more. Batch 16: the paper does not say; small batches give more updates.
    "paper": Recipe(epochs=3, batch_size=16, lr=1e-3, weight_decay=5e-4, optimizer="sgd", augment=False),
    "default": Recipe(epochs=60, batch_size=32, lr=2e-3, weight_decay=1e-4, optimizer="adamw", augment=True),
}
CURVE_COLUMNS = ("epoch", "train_loss", "val_loss", "val_position_ame_m", "val_angle_ame_rad", "val_task_accuracy", "epoch_seconds")


def augment(x: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """Photometric changes of a float batch (B, 3, H, W) in 0–255: overall and per-channel gain, offset,
    pixel noise. Nothing moves: a pixel keeps its table point, so the frame labels stay right."""
    b = len(x)
    u = lambda *shape: torch.rand(*shape, generator=generator)  # noqa: E731
    gain = (0.8 + 0.4 * u(b, 1, 1, 1)) * (0.92 + 0.16 * u(b, 3, 1, 1))
    offset = 20.0 * u(b, 1, 1, 1) - 10.0
    sigma = 6.0 * u(b, 1, 1, 1)
    noise = torch.randn(x.shape, generator=generator) * sigma
    return (x * gain.to(x.device) + offset.to(x.device) + noise.to(x.device)).clamp(0.0, 255.0)


def losses(arch_name: str, y: dict, pos: torch.Tensor, ang: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
    """Batch loss. pos, ang (B, 6) normalised targets; task (B,) int."""
    if arch_name == "paper":
        return F.mse_loss(y["pos"], pos) + F.mse_loss(y["ang"], ang)
    d_pos = ((y["pos"] - pos).view(-1, 3, 2).pow(2).sum(-1) + 1e-6).sqrt().mean()
    d_ang = ((y["ang"] - ang).view(-1, 3, 2).pow(2).sum(-1) + 1e-6).sqrt().mean()
    return d_pos + 0.5 * d_ang + 0.2 * F.cross_entropy(y["task"], task)


@torch.no_grad()
def evaluate_batches(model, arch_name, normaliser, x_u8, frames, tasks, device, batch_size=64) -> dict:
    """Loss and Table-I-style errors of `model` on prepared images x_u8 (N, 3, H, W) uint8."""
    model.eval()
    pos_t, ang_t = normaliser.targets(frames)
    task_t = torch.from_numpy(tasks)
    total, outs = 0.0, {"pos": [], "ang": [], "task": []}
    for s in range(0, len(x_u8), batch_size):
        y = model(normaliser.input(x_u8[s:s + batch_size].to(device)))
        sl = slice(s, s + batch_size)
        total += float(losses(arch_name, y, pos_t[sl].to(device), ang_t[sl].to(device), task_t[sl].to(device))) * len(y["pos"])
        for k in outs:
            outs[k].append(y[k].double().cpu().numpy())
    pred = normaliser.frames(np.concatenate(outs["pos"]), np.concatenate(outs["ang"]))
    pos_err, ang_err = frame_errors(pred, frames)
    acc = float((np.concatenate(outs["task"]).argmax(-1) == tasks).mean())
    return {"loss": total / len(x_u8), "position_ame_m": float(pos_err.mean()), "angle_ame_rad": float(ang_err.mean()),
            "task_accuracy": acc, "frames": pred}


def fit_task_head(model, normaliser, x_u8, tasks, device, batch_size=64) -> None:
    """The paper arch's task classifier: logistic regression on the frozen positions net's fc2 features."""
    model.eval()
    with torch.no_grad():
        feats = torch.cat([model(normaliser.input(x_u8[s:s + batch_size].to(device)))["fc2"].float().cpu()
                           for s in range(0, len(x_u8), batch_size)])
    scale = feats.std().clamp_min(1e-6)
    head = torch.nn.Linear(feats.shape[1], 2)
    torch.nn.init.zeros_(head.weight), torch.nn.init.zeros_(head.bias)
    opt = torch.optim.LBFGS(head.parameters(), max_iter=200, line_search_fn="strong_wolfe")
    target = torch.from_numpy(tasks)

    def closure():
        opt.zero_grad()
        loss = F.cross_entropy(head(feats / scale), target) + 1e-3 * head.weight.pow(2).sum()
        loss.backward()
        return loss

    opt.step(closure)
    with torch.no_grad():  # fold the feature scale into the weights
        model.task_head.weight.copy_(head.weight / scale)
        model.task_head.bias.copy_(head.bias)


def _optimizer(model, recipe: Recipe, steps: int):
    params = [p for n, p in model.named_parameters() if not n.startswith("task_head")]
    if recipe.optimizer == "sgd":
        opt = torch.optim.SGD(params, lr=recipe.lr, momentum=0.9, weight_decay=recipe.weight_decay)
        return opt, torch.optim.lr_scheduler.LambdaLR(opt, lambda _: 1.0)
    opt = torch.optim.AdamW(params, lr=recipe.lr, weight_decay=recipe.weight_decay)
    return opt, torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=recipe.lr, total_steps=steps, pct_start=0.15)


def _fingerprint(data: FrameData, tr: np.ndarray, va: np.ndarray) -> str:
    """sha256 of the training and validation images, frames and tasks: a resume file made on another data set
    (a regenerated one in the same place, say) must be refused, not continued."""
    h = hashlib.sha256()
    for idx in (tr, va):
        for a in (data.images[idx], data.frames[idx], data.tasks[idx]):
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def sidecar(out: Path, suffix: str) -> Path:
    return out.with_name(out.name.removesuffix(".safetensors") + suffix)


def write_curve(out: Path, curve: list[dict]) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, CURVE_COLUMNS)
    w.writeheader()
    w.writerows(curve)
    write_atomic(sidecar(out, ".curve.csv"), buf.getvalue())
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ep = [r["epoch"] for r in curve]
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.2))
    ax[0].plot(ep, [r["train_loss"] for r in curve], label="train")
    ax[0].plot(ep, [r["val_loss"] for r in curve], label="val")
    ax[0].set(xlabel="epoch", ylabel="loss", yscale="log"), ax[0].legend()
    ax[1].plot(ep, [r["val_position_ame_m"] for r in curve], "C2")
    ax[1].set(xlabel="epoch", ylabel="val position AME (m)")
    ax[2].plot(ep, [r["val_angle_ame_rad"] for r in curve], "C3")
    ax[2].set(xlabel="epoch", ylabel="val angle AME (rad)")
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=90)
    plt.close(fig)
    write_atomic(sidecar(out, ".curve.png"), png.getvalue())


def check_init(init, arch_name: str) -> None:
    """A ValueError naming both when checkpoint `init` is not of architecture `arch_name` (its weights read
    later; a file that is no checkpoint raises `checkpoint.CheckpointError`)."""
    from .checkpoint import read_metadata

    found = read_metadata(init)["arch"]
    if found != arch_name:
        raise ValueError(f"--init {init} holds a {found!r} network but --arch is {arch_name!r}; expected the same "
                         f"architecture (fine-tuning keeps the checkpoint's)")


def train(data: FrameData, arch_name: str, out, *, epochs: int | None = None, seed: int = 0, device: str = "cpu",
          train_split: str = "fit", val_split: str = "val", progress: bool = True, command: str = "",
          max_epochs_this_run: int | None = None, init=None) -> dict:
    """Train `arch_name` on `data`; write the checkpoint `out` and its sidecars; return the final metrics.

    init: a checkpoint of `arch_name` to start from (its weights, crop and normaliser); None: from scratch.
    max_epochs_this_run: stop (resumably) after this many epochs of this call — for tests of resuming.
    """
    if arch_name not in ARCHS:
        raise ValueError(f"arch {arch_name!r}; expected one of {sorted(ARCHS)}")
    arch, recipe = ARCHS[arch_name], RECIPES[arch_name]
    start = None
    if init is not None:
        from icub_drake.io import sha256_file

        from .checkpoint import load_checkpoint

        check_init(init, arch_name)
        start_model, arch, normaliser, _ = load_checkpoint(init)
        start = {"weights": start_model.state_dict(), "sha256": sha256_file(init)}
    epochs = recipe.epochs if epochs is None else int(epochs)
    out = Path(out)
    dev = torch.device(device)
    tr, va = data.split(train_split), data.split(val_split)
    x_tr = prepare_images(data.images[tr], arch.size, arch.crop)
    x_va = prepare_images(data.images[va], arch.size, arch.crop)
    if start is None:
        normaliser = Normaliser.fit(x_tr, data.frames[tr], arch.isotropic, arch.normalise_angles)
    pos_tr, ang_tr = normaliser.targets(data.frames[tr])
    task_tr = torch.from_numpy(data.tasks[tr])

    torch.manual_seed(seed)
    model = arch.build().to(dev)
    if start is not None:
        model.load_state_dict(start["weights"])
    steps_per_epoch = (len(tr) + recipe.batch_size - 1) // recipe.batch_size
    opt, sched = _optimizer(model, recipe, steps_per_epoch * epochs)
    curve: list[dict] = []
    run_info = {"arch": arch_name, "seed": seed, "epochs": epochs, "recipe": asdict(recipe), "train_split": train_split,
                "val_split": val_split, "n_train": int(len(tr)), "n_val": int(len(va)), "data": _fingerprint(data, tr, va),
                "command": command, **({"init_sha256": start["sha256"]} if start else {})}
    resume = sidecar(out, ".resume.pt")
    for path in (out, resume, sidecar(out, ".curve.csv"), sidecar(out, ".curve.png")):
        remove_stale_temporaries(path)  # of a run of it killed while writing: a resume never reads them
    if resume.exists():
        try:
            state = torch.load(resume, map_location=dev, weights_only=True)
            state["run_info"], state["model"]  # noqa: B018 (a readable file of another kind)
        except Exception as exc:  # torch raises a different error for each way a file is broken
            reason = (str(exc).splitlines() or [""])[0][:120]
            raise ValueError(f"{resume} cannot be read as a resume file ({type(exc).__name__}: {reason}); "
                             f"delete it to start the run over, or choose another --out") from None
        if json.loads(state["run_info"]) | {"command": ""} != run_info | {"command": ""}:
            raise ValueError(f"{resume} belongs to another run ({state['run_info']}); expected {json.dumps(run_info)}: "
                             f"delete it or choose another --out")
        model.load_state_dict(state["model"]), opt.load_state_dict(state["optimizer"]), sched.load_state_dict(state["scheduler"])
        curve = json.loads(state["curve"])
    done_this_run = 0
    bar = tqdm(range(len(curve), epochs), desc=f"train {arch_name}", initial=len(curve), total=epochs, disable=not progress)
    for epoch in bar:
        if max_epochs_this_run is not None and done_this_run >= max_epochs_this_run:
            break
        t0 = time.perf_counter()
        torch.manual_seed(seed * 100_003 + epoch)  # dropout
        gen = torch.Generator().manual_seed(seed * 100_003 + epoch)
        order = torch.randperm(len(tr), generator=gen)
        model.train()
        total = 0.0
        for s in tqdm(range(0, len(tr), recipe.batch_size), desc=f"epoch {epoch + 1}", leave=False, disable=not progress):
            idx = order[s:s + recipe.batch_size]
            x = x_tr[idx].float()
            if recipe.augment:
                x = augment(x, gen)
            mean = torch.as_tensor(normaliser.rgb_mean, dtype=torch.float32).view(1, 3, 1, 1)
            y = model(((x - mean) / 64.0).to(dev))
            loss = losses(arch_name, y, pos_tr[idx].to(dev), ang_tr[idx].to(dev), task_tr[idx].to(dev))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss.detach()) * len(idx)
        v = evaluate_batches(model, arch_name, normaliser, x_va, data.frames[va], data.tasks[va], dev)
        curve.append({"epoch": epoch + 1, "train_loss": total / len(tr), "val_loss": v["loss"],
                      "val_position_ame_m": v["position_ame_m"], "val_angle_ame_rad": v["angle_ame_rad"],
                      "val_task_accuracy": v["task_accuracy"], "epoch_seconds": time.perf_counter() - t0})
        bar.set_postfix(val_pos=f"{v['position_ame_m']:.4f}m", val_ang=f"{v['angle_ame_rad']:.3f}")
        buf = io.BytesIO()
        torch.save({"model": model.state_dict(), "optimizer": opt.state_dict(), "scheduler": sched.state_dict(),
                    "curve": json.dumps(curve), "run_info": json.dumps(run_info)}, buf)
        write_atomic(resume, buf.getvalue())
        write_curve(out, curve)
        done_this_run += 1
        raise_if_interrupted()  # an interrupt whose KeyboardInterrupt was swallowed stops here, resumably
    if len(curve) < epochs:
        return {"finished": False, "epochs_done": len(curve)}
    if arch_name == "paper":
        fit_task_head(model, normaliser, x_tr, data.tasks[tr], dev)
    v = evaluate_batches(model, arch_name, normaliser, x_va, data.frames[va], data.tasks[va], dev)
    training = run_info | ({"init": str(init)} if start else {}) | {"final_val": {k: v[k] for k in ("position_ame_m", "angle_ame_rad", "task_accuracy")},
                           "mean_epoch_seconds": float(np.mean([r["epoch_seconds"] for r in curve])),
                           "device": str(dev), "torch": torch.__version__}
    save_checkpoint(out, model, arch, normaliser, training)
    return {"finished": True, **training}
