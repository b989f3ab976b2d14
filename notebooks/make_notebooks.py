"""Writes the notebooks of this folder from the cell sources below, and runs them so that they are stored with
their outputs (figures, tables, the diagram) for a reader on a code host.

    .venv/bin/python notebooks/make_notebooks.py            # rewrite every notebook from its source and run it
    .venv/bin/python notebooks/make_notebooks.py 04_episode # only that one
    .venv/bin/python notebooks/make_notebooks.py --check    # exit 1 if a notebook's cells differ from their source

This file is the notebooks' source: edit a cell here and rerun it (`tests/test_notebooks.py` checks that the
.ipynb files' cells are up to date and runs them). A notebook runs with its defaults, in a kernel of this
interpreter, in this folder, as Jupyter would; its outputs go to runs/notebooks/ (not committed: the stored
notebook shows the pictures, while links to a replay or a video there work only where it ran). The
notebooks import `icub_drake` and plot; the logic is in the package (docs/design.md). Each notebook's
first code cell is tagged ``parameters`` (papermill's convention): its knobs, with defaults that make a
meaningful run; ``FAST = True`` (injected by the tests) switches to a smoke run of a few seconds.
"""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent

KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}
LANGUAGE_INFO = {"name": "python", "pygments_lexer": "ipython3"}

# Each notebook: a list of (kind, source), kind "md", "code" or "parameters" (the tagged code cell).
NOTEBOOKS: dict[str, list[tuple[str, str]]] = {}

NOTEBOOKS["01_episode_diagram"] = [
    ("md", """\
# 1 · The episode diagram

The closed loop the robot runs — the paper's Fig. 2 (system architecture), as one Drake `Diagram`
named `episode` (docs/design.md): the right eye's camera → `FrameEstimator` (looks once per pass, at home)
→ `TpGmrTrajectorySource` (the TP-GMM/GMR path turned into a pass) → `DiffIkController` (Drake's
differential IK) → the arm's PD set-points, with `PressFeedforward` (the press, Jᵀ·F) and `TableDirt`
(the ink the sponge wipes). This notebook shows the diagram, lists its systems and exported ports, and
then steps two of its systems *alone*, fixing their inputs with `FixValue` and reading their outputs with
`Eval` — the way `tests/systems/` tests them."""),
    ("parameters", """\
FAST = False  # True: a smoke run (the tests set it)
TASK = "wipe"  # the dirt the diagram is built for: "wipe" (a marker scribble) or "sweep" (lentils)
SEED = 0  # seed of the sampled dirt and of the teacher's frames
REGENERATE_SVG = False  # True: render the diagram anew into OUT (needs Graphviz's `dot`) instead of showing diagrams/episode.svg
OUT = None  # folder for REGENERATE_SVG; None: runs/notebooks/01_episode_diagram
DT = 0.02  # s between evaluations of the trajectory source along a pass
IK_STEPS = 30  # controller updates in the unit step of DiffIkController"""),
    ("code", """\
import icub_drake  # noqa: F401 -- first: it keeps numpy's BLAS to one thread, faster on these small matrices

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import SVG, Markdown, display

from icub_drake.config import REPO_ROOT, load_scenario
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.episode import build_episode
from icub_drake.simulate import load_models
from icub_drake.truth_frames import TruthEstimator

if FAST:
    DT, IK_STEPS = 0.1, 10
OUT = Path(OUT) if OUT is not None else REPO_ROOT / "runs" / "notebooks" / "01_episode_diagram"
scenario = load_scenario("default")"""),
    ("md", """\
## The diagram

Built as `icub-drake diagram --which episode` builds it: a sampled dirt, the shipped TP-GMMs
(`models/estimator/tpgmm.npz`) and, in place of the CNN, the teacher's frames for the dirt left on the
table (`TruthEstimator`; `uses_dirt=True` adds `RemainingDirt`, which hands it that dirt). Every
exported port is named `<system>.<port>`."""),
    ("code", """\
spec = sample_dirt(np.random.default_rng(SEED), TASK)
estimator = TruthEstimator(TASK, scenario.table.xyz[2], SEED)
episode = build_episode(scenario, spec, estimator, load_models(), uses_dirt=True)
diagram = episode.diagram

svg = REPO_ROOT / "diagrams" / "episode.svg"
if REGENERATE_SVG:
    from icub_drake.diagram_svg import GraphvizMissing, write_diagram_svg

    try:
        svg = write_diagram_svg(diagram, OUT / "episode.svg")
    except GraphvizMissing as exc:
        print(f"{exc}; showing the shipped {svg.name}")
print(os.path.relpath(svg, Path.cwd()))
display(SVG(filename=str(svg)))"""),
    ("md", "## Systems and exported ports"),
    ("code", """\
from pydrake.systems.framework import PortDataType


def port_kind(port):
    return f"vector ({port.size()})" if port.get_data_type() == PortDataType.kVectorValued else "abstract"


def ports(system, direction):
    n = system.num_input_ports() if direction == "input" else system.num_output_ports()
    get = system.get_input_port if direction == "input" else system.get_output_port
    return ", ".join(f"`{get(i).get_name()}` {port_kind(get(i))}" for i in range(n)) or "—"


rows = [f"| `{s.get_name()}` | {type(s).__name__} | {ports(s, 'input')} | {ports(s, 'output')} |"
        for s in diagram.GetSystems()]
display(Markdown("| system | type | inputs | outputs |\\n|---|---|---|---|\\n" + "\\n".join(rows)))
display(Markdown(f"**`{diagram.get_name()}` exports** — inputs: {ports(diagram, 'input')}; "
                 f"outputs: {ports(diagram, 'output')}"))
display(Markdown(f"**inside `{episode.station.diagram.get_name()}`**: "
                 + ", ".join(f"`{s.get_name()}` ({type(s).__name__})" for s in episode.station.diagram.GetSystems())))"""),
    ("md", """\
## `TpGmrTrajectorySource` alone

The diagram's own trajectory source, in a context of its own. Its one input, `task_frames` (10,) =
[task index, x₁, y₁, θ₁, x₂, y₂, θ₂, x₃, y₃, θ₃], is fixed to the frames the teacher would choose for
this dirt; its outputs are then evaluated along one pass: look at home, joint-space approach (`cartesian`
= 0), vertical descent into a controlled press, the 200-point GMR path, lift, joint-space return. The
pass plan is a cache entry of the frames: computed once, not at every port read. Frames or path points
outside the arm's reach are clipped to it, with a warning."""),
    ("code", """\
from icub_drake.systems.frame_estimator import pack_task_frames

task, frames = estimator(None, spec)  # the teacher's frames (3, 3) rows (x, y, θ) for this dirt
source = episode.source
source_context = source.CreateDefaultContext()
source.GetInputPort("task_frames").FixValue(source_context, pack_task_frames(task, frames))
plan = source.plan(source_context)
print(f"task {task}; pass of {plan.duration:.2f} s in a period of {source.period:.2f} s: descend at "
      f"{plan.t_descend:.2f} s, path {plan.t_path:.2f}–{plan.t_lift:.2f} s, home at {plan.t_home:.2f} s")

times = np.arange(0.0, source.period, DT)
p_W, cartesian, press = [], [], []
for t in times:
    source_context.SetTime(t)
    p_W.append(source.GetOutputPort("X_WE_desired").Eval(source_context).translation().copy())  # Eval returns the cached value
    cartesian.append(source.GetOutputPort("cartesian").Eval(source_context)[0])
    press.append(source.GetOutputPort("press_force").Eval(source_context)[0])
p_W, cartesian, press = np.array(p_W), np.array(cartesian), np.array(press)
path = np.array(source.GetOutputPort("planned_path").Eval(source_context)).reshape(-1, 3)

fig, (ax_xy, ax_t) = plt.subplots(1, 2, figsize=(12, 4.5))
ax_xy.plot(path[:, 1], path[:, 0], "k-", lw=1, label="planned_path (GMR)")
for (x, y, th), colour, name in zip(frames, ("red", "green", "blue"), ("initial", "intermediate", "final")):
    # The heading θ is from +x towards +y; arrows of 2 cm drawn in data units (the y axis is inverted).
    ax_xy.quiver(y, x, np.sin(th), np.cos(th), color=colour, angles="xy", scale_units="xy", scale=50, width=0.006,
                 label=f"{name} frame")
ax_xy.set(xlabel="y (m)", ylabel="x (m)", title="top view of the table, root frame (the robot is at the top)",
          aspect="equal", xlim=(0.30, -0.02), ylim=(-0.30, -0.15))
ax_xy.legend(fontsize=8)
ax_t.plot(times, p_W[:, 2] - scenario.table.xyz[2], label="X_WE_desired z − table (m)")
ax_t.plot(times, cartesian * 0.1, label="cartesian (× 0.1)")
ax_t.set(xlabel="t (s)", ylabel="m")
ax_press = ax_t.twinx()
ax_press.plot(times, press, "C3--", label="press_force (N)")
ax_press.set_ylabel("N")
ax_t.legend(loc="upper left", fontsize=8)
ax_press.legend(loc="upper right", fontsize=8)
ax_t.set_title("outputs along one pass")
fig.tight_layout()"""),
    ("md", """\
## `DiffIkController` alone, one update at a time

The diagram's controller with its inputs fixed: the arm commanded at the IK posture over the path's
first point, `cartesian` = 1, and `X_WE_desired` 3 cm further along the table. Each step is one periodic
discrete update, computed with `EvalUniquePeriodicDiscreteUpdate` and written back to the state — what the
simulator does at every tick. The forward kinematics of `position_commanded` shows the sponge face
closing in on the target within the joint speed limits."""),
    ("code", """\
from pydrake.math import RigidTransform, RotationMatrix

from icub_drake.robot.ik import PALM_DOWN, sponge_ik
from icub_drake.station import sponge_face_frame

controller, station = episode.controller, episode.station
plant, face, joints = station.plant, sponge_face_frame(station), station.robot.arm_joints
plant_context = plant.CreateDefaultContext()
q0 = sponge_ik(plant, plant_context, face, joints, path[0])
target = path[0] + np.array([0.0, 0.03, 0.0])
period = controller.GetUniquePeriodicDiscreteUpdateAttribute().period_sec()

context = controller.CreateDefaultContext()
controller.set_command(context, q0)
controller.GetInputPort("X_WE_desired").FixValue(context, RigidTransform(RotationMatrix(PALM_DOWN), target))
controller.GetInputPort("q_desired").FixValue(context, q0)
controller.GetInputPort("cartesian").FixValue(context, [1.0])
distance, commands = [], []
for k in range(IK_STEPS):
    context.SetTime(k * period)
    context.SetDiscreteState(controller.EvalUniquePeriodicDiscreteUpdate(context))
    q = controller.GetOutputPort("position_commanded").Eval(context)
    for joint, angle in zip(joints, q):
        joint.set_angle(plant_context, angle)
    distance.append(np.linalg.norm(face.CalcPoseInWorld(plant_context).translation() - target))
    commands.append(np.array(q))

steps = period * np.arange(1, IK_STEPS + 1)
fig, (ax_d, ax_q) = plt.subplots(1, 2, figsize=(12, 3.8))
ax_d.semilogy(steps, 1000 * np.array(distance), "o-", ms=3)
ax_d.set(xlabel="t (s)", ylabel="mm", title="sponge face to X_WE_desired")
ax_q.plot(steps, np.degrees(np.array(commands) - q0))
ax_q.set(xlabel="t (s)", ylabel="deg", title="position_commanded − start, per joint")
ax_q.legend([j.name() for j in joints], fontsize=7, ncol=2)
fig.tight_layout()
print(f"after {IK_STEPS} updates ({IK_STEPS * period:.2f} s): {1000 * distance[-1]:.2f} mm from the target")"""),
    ("md", """\
`tests/systems/` checks these numbers (e.g. 20 cm lines tracked within 3 mm at table height); the
next notebooks cover what the systems are made of: the TP-GMM (`02_tp_gmm`), the CNN (`03_perception`),
and a whole episode (`04_episode`)."""),
]

NOTEBOOKS["02_tp_gmm"] = [
    ("md", """\
# 2 · The trajectory model: TP-GMM and GMR

Paper §II-B and Fig. 4. A demonstration is the 200-point contact segment of the hand, `[t, x, y, z]`,
with four frames: the robot root, and the initial, intermediate and final contact poses (position +
heading; the paper's post-processing, `icub_drake.learning.postprocess`). A task-parameterized GMM
(K = 5) fitted on 70 demonstrations per task gives, by Gaussian mixture regression on time, the path for
any new frames: the CNN's at run time.

Demonstrations come from the dataset (`icub-drake demos`, DATASET.md) when it is on disk; otherwise from
the scripted teacher's plans for sampled dirt (`icub_drake.truth_frames.teacher_frames`: the same
post-processing, but the planned path rather than the one executed on the robot)."""),
    ("parameters", """\
FAST = False  # True: a smoke run (the tests set it)
DATASET = "datasets/icub1000"  # relative to the repository; None, or a folder that is not there: teacher plans
TASK = "wipe"  # "wipe" or "sweep"
N_DEMOS = 70  # demonstrations the model is fitted on (the paper's choice)
N_COMPONENTS = 5  # K, as the paper
N_SHOW = 20  # demonstrations drawn
N_NEW = 4  # held-out demonstrations reproduced from their own frames
FIG4_COUNTS = (5, 10, 20, 30, 50, 70, 100, 150, 250)  # Fig. 4: numbers of demonstrations
FIG4_DRAWS = 3  # random draws per count (the paper: 10)
N_TRAIN, N_VAL = 250, 100  # teacher plans to fit from / to validate on, when there is no dataset
SEED = 0"""),
    ("code", """\
import icub_drake  # noqa: F401 -- first: it keeps numpy's BLAS to one thread, faster on these small matrices

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from icub_drake.config import REPO_ROOT, load_scenario
from icub_drake.learning.metrics import trajectory_error
from icub_drake.learning.postprocess import phase_time
from icub_drake.learning.task_frames import frame_poses, task_frames
from icub_drake.learning.tp_gmm import TaskParameterizedGMM, to_local

if FAST:
    N_DEMOS, N_SHOW, N_NEW, FIG4_COUNTS, FIG4_DRAWS, N_TRAIN, N_VAL = 12, 8, 2, (3, 6, 12), 1, 12, 6
scenario = load_scenario("default")
table_z = scenario.table.xyz[2]
FRAME_COLOURS, FRAME_NAMES = ("red", "green", "blue"), ("initial", "intermediate", "final")"""),
    ("md", """\
## Demonstrations and their frames

From the dataset: its Fig. 4 split of the training set (`demonstrations.export.fig4_split`, the paper's
500 to fit / 200 to validate, here per task). Without it: `N_TRAIN + N_VAL` teacher plans."""),
    ("code", """\
split, source = None, None
dataset = None if DATASET is None else REPO_ROOT / DATASET
if dataset is not None and (dataset / "manifest.json").exists():
    from icub_drake.demonstrations.dataset import load_dataset
    from icub_drake.demonstrations.export import fig4_split

    try:
        split = fig4_split(load_dataset(dataset, require_complete=False), table_z, TASK)
        source = f"dataset {DATASET}"
    except ValueError as exc:  # e.g. a dataset of an older format: say why, and use the teacher
        print(f"not using {dataset}: {exc}")
if split is None:
    from icub_drake.truth_frames import teacher_demos

    poses, X = teacher_demos(TASK, N_TRAIN + N_VAL, table_z, np.random.default_rng(SEED))
    A, b = task_frames(poses, z=table_z)
    split = {"X_train": X[:N_TRAIN], "A_train": A[:N_TRAIN], "b_train": b[:N_TRAIN],
             "X_val": X[N_TRAIN:], "A_val": A[N_TRAIN:], "b_val": b[N_TRAIN:]}
    source = f"{len(X)} teacher plans (seed {SEED})"
X_fit, A_fit, b_fit = split["X_train"][:N_DEMOS], split["A_train"][:N_DEMOS], split["b_train"][:N_DEMOS]
poses_fit = frame_poses(A_fit[:, 1:], b_fit[:, 1:])  # (n_demos, 3, 3): the three contact frames
print(f"{TASK}: {source}; {len(split['X_train'])} to fit from, {len(split['X_val'])} to validate on; "
      f"X {X_fit.shape} = (n_demos, n_steps, [t, x, y, z]), A {A_fit.shape}, b {b_fit.shape}")"""),
    ("code", """\
def draw_frames(ax, poses, **kw):
    for k, colour in enumerate(FRAME_COLOURS):
        # The heading θ is from +x towards +y: arrows of 2 cm in data units (the plot's y axis is inverted).
        ax.quiver(poses[:, k, 1], poses[:, k, 0], np.sin(poses[:, k, 2]), np.cos(poses[:, k, 2]), color=colour,
                  angles="xy", scale_units="xy", scale=50, width=0.005, **kw)


def top_view(ax, title):  # the table region the eye sees, in the root frame; the robot is at the top
    ax.set(xlabel="y (m)", ylabel="x (m)", title=title, aspect="equal", xlim=(0.30, -0.02), ylim=(-0.30, -0.15))


fig, (ax_xy, ax_t) = plt.subplots(1, 2, figsize=(13, 4.8))
for x in X_fit[:N_SHOW]:
    ax_xy.plot(x[:, 2], x[:, 1], lw=0.8, alpha=0.7)
draw_frames(ax_xy, poses_fit[:N_SHOW])
top_view(ax_xy, f"{min(N_SHOW, len(X_fit))} {TASK} demonstrations and their frames\\n(red initial, green intermediate, blue final)")
for d, name in zip((1, 2, 3), ("x", "y", "z")):
    ax_t.plot(X_fit[:N_SHOW, :, 0].T, X_fit[:N_SHOW, :, d].T - (table_z if name == "z" else 0.0), f"C{d - 1}", lw=0.6, alpha=0.6)
    ax_t.plot([], [], f"C{d - 1}", label=name + (" − table" if name == "z" else ""))
ax_t.set(xlabel="t (model time, 0.01 … 2.0)", ylabel="m", title="the data [t, x, y, z]")
ax_t.legend()
fig.tight_layout()"""),
    ("md", """\
## Fitting the TP-GMM

EM on the demonstrations seen from every frame at once (`X_j = A_j⁻¹ (ξ − b_j)`), one Gaussian mixture
per frame with shared responsibilities, initialised on equal time bins (pbdlib-matlab's `demo_TPGMR01`).
Below: the data and the K components in each frame's own coordinates — tight where a frame explains the
motion (the path's start in the initial frame, its end in the final one)."""),
    ("code", """\
from matplotlib.patches import Ellipse

model = TaskParameterizedGMM(n_components=N_COMPONENTS).fit(X_fit, A_fit, b_fit)
print(f"K = {N_COMPONENTS}, {len(X_fit)} demonstrations: {model.n_iter_} EM iterations, "
      f"average log-likelihood {model.log_likelihoods_[-1]:.3f}; priors {np.round(model.priors_, 3)}")

local = to_local(X_fit, A_fit, b_fit)  # (n_frames, n_demos * n_steps, [t, x, y, z])
fig, axes = plt.subplots(1, 5, figsize=(17, 3.6), gridspec_kw={"width_ratios": [1, 1, 1, 1, 1.2]})
for j, (ax, name) in enumerate(zip(axes, ("root", *FRAME_NAMES))):
    ax.plot(local[j, :, 1], local[j, :, 2], ",", color="0.6")
    for mu, sigma in zip(model.means_[j], model.covariances_[j]):
        values, vectors = np.linalg.eigh(sigma[1:3, 1:3])
        angle = np.degrees(np.arctan2(vectors[1, 1], vectors[0, 1]))
        ax.add_patch(Ellipse(mu[1:3], *(4 * np.sqrt(values[::-1])), angle=angle, fc="none", ec="C3", lw=1.2))
    ax.set(title=f"frame {j}: {name}", xlabel="x local (m)", ylabel="y local (m)", aspect="equal")
axes[4].plot(model.log_likelihoods_, "o-", ms=3)
axes[4].set(title="EM", xlabel="iteration", ylabel="average log-likelihood")
fig.tight_layout()"""),
    ("md", """\
## Reproductions for new frames

Held-out demonstrations (the validation part), each reproduced by GMR from its own frames
(`method="product-then-gmr"`: the components mapped to the global frame and multiplied over frames, then
conditioned on time) and drawn against the demonstration — as the paper's Fig. 5 does on images. The
band is ±2σ of GMR's output covariance. The number is the paper's trajectory AME (mean distance between
time-aligned samples; 3.3 cm in the paper)."""),
    ("code", """\
t = phase_time(X_fit.shape[1])
X_new, A_new, b_new = split["X_val"][:N_NEW], split["A_val"][:N_NEW], split["b_val"][:N_NEW]
mean, cov = model.reproduce(t, A_new, b_new)  # (N_NEW, n_steps, 3), (N_NEW, n_steps, 3, 3)
errors = trajectory_error(mean, X_new[..., 1:])
poses_new = frame_poses(A_new[:, 1:], b_new[:, 1:])

fig, axes = plt.subplots(2, N_NEW, figsize=(4 * N_NEW, 7.5), squeeze=False)
for n in range(N_NEW):
    ax = axes[0, n]
    ax.plot(X_new[n, :, 2], X_new[n, :, 1], "k-", lw=1.2, label="demonstration")
    ax.plot(mean[n, :, 1], mean[n, :, 0], "C1--", lw=1.5, label="GMR")
    draw_frames(ax, poses_new[n:n + 1])
    top_view(ax, f"held-out demo {n}: AME {100 * errors[n]:.2f} cm")
    ax.legend(fontsize=8)
    ax = axes[1, n]
    for d, name in enumerate("xy"):
        sd = np.sqrt(cov[n, :, d, d])
        ax.fill_between(t, mean[n, :, d] - 2 * sd, mean[n, :, d] + 2 * sd, color=f"C{d}", alpha=0.25)
        ax.plot(t, mean[n, :, d], f"C{d}--", label=f"GMR {name}")
        ax.plot(t, X_new[n, :, d + 1], f"C{d}-", lw=0.8, label=f"demo {name}")
    ax.set(xlabel="t", ylabel="m")
    ax.legend(fontsize=7)
fig.tight_layout()
all_val = trajectory_error(model.reproduce(t, split["A_val"], split["b_val"])[0], split["X_val"][..., 1:])
lengths = np.linalg.norm(np.diff(split["X_val"][..., 1:], axis=1), axis=-1).sum(-1)
print(f"trajectory AME over all {len(all_val)} validation demos: {100 * all_val.mean():.2f} cm "
      f"(mean demonstration length {100 * lengths.mean():.1f} cm; the paper: 3.3 cm of 22.4 cm)")"""),
    ("md", """\
## Fig. 4: error against the number of demonstrations

For each count, `FIG4_DRAWS` random draws of that many demonstrations to fit, each model reproducing
every validation demonstration from its frames (`learning.fig4_study.run_study`, what `icub-drake
tpgmm-study` runs). The chosen count is the smallest within 5 % of the best mean error; the paper chose
70 from its plot."""),
    ("code", """\
from icub_drake.learning.fig4_study import choose_count, run_study

counts = [c for c in FIG4_COUNTS if c <= len(split["X_train"])]
study = run_study(split, counts, FIG4_DRAWS, N_COMPONENTS, "product-then-gmr", SEED, progress=not FAST)
mean_error, std_error = study.mean(1), study.std(1)
chosen = choose_count(counts, mean_error, 0.05)

fig, ax = plt.subplots(figsize=(6.5, 4))
ax.errorbar(counts, 100 * mean_error, yerr=100 * std_error, marker="o", capsize=3)
ax.axvline(chosen, color="C3", ls="--", label=f"within 5 % of the best: {chosen} demos")
ax.set(xscale="log", xlabel="number of demonstrations", ylabel="GMR error on validation (cm)",
       title=f"Fig. 4, {TASK}: {source}")
ax.set_xticks(counts, [str(c) for c in counts])
ax.minorticks_off()
ax.legend()
display(Markdown("| demos | " + " | ".join(map(str, counts)) + " |\\n|---|" + "---|" * len(counts) + "\\n"
                 + "| error (cm) | " + " | ".join(f"{100 * m:.2f} ± {100 * s:.2f}" for m, s in zip(mean_error, std_error)) + " |"))"""),
    ("md", """\
The README reports the study on the dataset (`icub-drake tpgmm-study --dataset …/fig4_wipe.npz`): 3.83 cm
with 5 demonstrations down to 2.74 cm with 70 for wiping; 70 is within 1 % of the best, and the shipped
TP-GMMs use 70 per task."""),
]

NOTEBOOKS["03_perception"] = [
    ("md", """\
# 3 · Perception: the frame estimator (Table I, Fig. 6)

The CNN reads, from one 320×240 image of the right eye, the task and the three reference frames (paper
§II-A, Fig. 3). This notebook evaluates the shipped estimator (`models/estimator/default.safetensors`,
the default architecture; its card is `models/estimator/README.md`) as `icub-drake evaluate-estimator`
does: Table I (the frames' absolute mean errors), the task accuracy, the trajectory error through the
TP-GMM, Fig. 5-style overlays and Fig. 6 (PCA of the penultimate features, coloured by task).

It uses the 1000-demonstration dataset when it is on disk; otherwise it generates a tiny one
(`icub-drake demos --count N --seed S --out DIR --workers 1`, the same code) in a temporary folder — its
figures then say little, and the shipped card's numbers on the real test split are shown beside them."""),
    ("parameters", """\
FAST = False  # True: a smoke run (the tests set it)
DATASET = "datasets/icub1000"  # relative to the repository; None, or a folder that is not there: a tiny generated one
CHECKPOINT = "models/estimator/default.safetensors"
SPLIT = "test"
TINY_COUNT = 40  # demonstrations of the generated dataset (even; at least 8 for the trajectory AME)
TINY_SEED = 0
TINY_DIR = None  # where to generate it; None: a temporary folder, removed at the end of the notebook
N_SHOW = 4  # test images drawn with their frames"""),
    ("code", """\
import icub_drake  # noqa: F401 -- first: it keeps numpy's BLAS to one thread, faster on these small matrices

import json
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from icub_drake.config import REPO_ROOT, load_scenario
from icub_drake.perception.data import TASKS, load_any
from icub_drake.perception.estimator import load_estimator
from icub_drake.perception.evaluation import evaluate, markdown_table, pca3, reproduce

if FAST:
    TINY_COUNT, N_SHOW = 12, 2
scenario = load_scenario("default")"""),
    ("md", "## The data"),
    ("code", """\
data, tiny = None, None
dataset = None if DATASET is None else REPO_ROOT / DATASET
if dataset is not None and dataset.exists():
    try:
        data = load_any(dataset)
    except ValueError as exc:  # e.g. a dataset of an older format: say why, and make a tiny one
        print(f"not using {dataset}: {exc}")
if data is None:
    from icub_drake.demonstrations.dataset import generate

    if TINY_DIR is None:
        tiny = tempfile.TemporaryDirectory(prefix="icub_drake_tiny_")
    dataset = Path(TINY_DIR if TINY_DIR is not None else tiny.name) / f"tiny{TINY_COUNT}"
    made = generate(dataset, TINY_COUNT, TINY_SEED, workers=1, progress=not FAST)
    print(f"generated {made['made']} demonstrations in {dataset}")
    data = load_any(dataset)
print(f"{dataset}: {len(data)} images, splits " + ", ".join(f"{k} {len(v)}" for k, v in data.splits.items()))"""),
    ("md", """\
## Table I

Per frame, the mean distance (m) and mean |wrapped angle difference| (rad) between the predicted and the
labelled frames on the split; then the task accuracy and the trajectory AME: the TP-GMM of the predicted
task (fitted on 70 demos per task of the "fit" split) reproduces each test trajectory from the predicted
frames, and from the true ones for the floor the TP-GMM alone allows."""),
    ("code", """\
estimator = load_estimator(REPO_ROOT / CHECKPOINT, num_threads=2)
results, extras = evaluate(estimator, data, SPLIT)
display(Markdown(markdown_table(results, f"{estimator.arch.name} ({Path(CHECKPOINT).name}) on {dataset.name}")))
card = json.loads((REPO_ROOT / "models" / "estimator" / "test_results.json").read_text())
display(Markdown(markdown_table(card, "as shipped (models/estimator/test_results.json, datasets/icub1000)")))"""),
    ("md", """\
## Predictions on test images (Fig. 5)

Left: the labels (red initial, green intermediate, blue final, with their headings) and the demonstrated
path (yellow). Right: the CNN's frames and the path the TP-GMM generates from them."""),
    ("code", """\
from icub_drake.demonstrations.overlay import draw_overlay

split = data.split(SPLIT)
pred = extras["predictions"]  # of the split's images, in its order
rows = np.concatenate([np.flatnonzero(data.tasks[split] == k)[:(N_SHOW + 1 - k) // 2] for k in (0, 1)])  # half wipes
generated = reproduce(extras["models"], extras["frame_z"], pred["tasks"][rows], pred["frames"][rows])
fig, axes = plt.subplots(len(rows), 2, figsize=(10, 3.9 * len(rows)), squeeze=False)
for row, (r, i) in enumerate(zip(rows, split[rows])):
    axes[row, 0].imshow(draw_overlay(data.images[i], data.frames[i], data.trajectories[i], scenario))
    axes[row, 0].set_title(f"image {i}: labels, task {TASKS[data.tasks[i]]}")
    axes[row, 1].imshow(draw_overlay(data.images[i], pred["frames"][r], generated[row], scenario))
    axes[row, 1].set_title(f"predicted: task {TASKS[pred['tasks'][r]]} (p = {pred['task_prob'][r].max():.2f})")
for ax in axes.ravel():
    ax.axis("off")
fig.tight_layout()"""),
    ("md", """\
## Fig. 6: the features, in 3D

The penultimate-layer features (the paper's "FullConn 2"; the shared trunk's for the default network)
of every image of the dataset, projected on their first three principal components. The paper found
wiping and sweeping separable there, before training any classifier on it."""),
    ("code", """\
features = estimator.predict(data.images)["fc2"]
p = pca3(features.astype(np.float64))
fig = plt.figure(figsize=(6.5, 5.5))
ax = fig.add_subplot(projection="3d")
for k, (task, colour) in enumerate(zip(TASKS, ("tab:blue", "tab:purple"))):
    s = data.tasks == k
    ax.scatter(p[s, 0], p[s, 1], p[s, 2], s=8, c=colour, label=task, depthshade=False)
ax.set(title=f"PCA of fc2 ({features.shape[1]} features), {len(features)} images", xlabel="PC1", ylabel="PC2", zlabel="PC3")
ax.legend();"""),
    ("code", """\
if tiny is not None:
    tiny.cleanup()  # the generated dataset's temporary folder"""),
]

NOTEBOOKS["04_episode"] = [
    ("md", """\
# 4 · One cleaning episode

The robot cleans by itself — paper §IV-C and Fig. 7: look at the table, predict the task and the frames,
generate the GMR path, execute it; three times. `icub_drake.simulate.simulate_episode` runs the episode
diagram (notebook 1) pass by pass and writes a run folder: `metrics.json` (docs/design.md), `pass_<k>.png`
(what the eye saw before pass k, with the predicted frames and the planned path: Fig. 7), `episode.mp4`
(overview camera) and `replay.html` (a self-contained Meshcat replay). The same from the command line:
`icub-drake simulate --task wipe --out DIR`.

With the defaults (3 passes of 12.1 s simulated time each, the CNN's frames, the shipped TP-GMMs) the
simulation takes about a minute on 2 CPU cores (real-time factor ≈ 0.6 with the video)."""),
    ("parameters", """\
FAST = False  # True: a smoke run (the tests set it)
TASK = "wipe"  # "wipe" (a marker scribble) or "sweep" (lentils)
SEED = 0  # seed of the sampled dirt (and of the teacher, with FRAMES = "truth")
DIRT_SPEC = None  # a dirt spec JSON file (docs/design.md) instead of a sampled dirt
FRAMES = "cnn"  # "cnn": the shipped estimator reads the image; "truth": the teacher's frames for the dirt left
PASSES = 3
TIMING = None  # None: the default PassTiming; or a dict of its fields, e.g. {"max_path": 2.0}
QUICK_MODELS = 0  # > 0: TP-GMMs fitted on this many teacher plans per task instead of the shipped ones
VIDEO = True  # also write episode.mp4
OUT = None  # run folder; None: runs/notebooks/04_episode_<TASK>"""),
    ("code", """\
import icub_drake  # noqa: F401 -- first: it keeps numpy's BLAS to one thread, faster on these small matrices

import json
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import IFrame, Markdown, Video, display

from icub_drake.config import REPO_ROOT, load_scenario
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import load_dirt_spec
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.estimators import make_estimator
from icub_drake.simulate import load_models, simulate_episode
from icub_drake.truth_frames import teacher_tp_gmms

if FAST:  # two short passes (5.7 s each) with quick models
    PASSES, QUICK_MODELS = 2, 12
    TIMING = {"look": 0.2, "approach": 1.5, "descend": 0.6, "lift": 0.4, "ret": 1.0, "max_path": 2.0}
OUT = Path(OUT) if OUT is not None else REPO_ROOT / "runs" / "notebooks" / f"04_episode_{TASK}"
scenario = load_scenario("default")"""),
    ("code", """\
spec = load_dirt_spec(DIRT_SPEC) if DIRT_SPEC is not None else sample_dirt(np.random.default_rng(SEED), TASK)
timing = PassTiming() if TIMING is None else PassTiming(**TIMING)
models = teacher_tp_gmms(QUICK_MODELS, scenario.table.xyz[2], seed=SEED) if QUICK_MODELS else load_models()
estimator, uses_dirt = make_estimator(FRAMES, spec.task, scenario, SEED)
print(f"{spec.task}, frames from {FRAMES}, {PASSES} passes of {timing.period:.1f} s, "
      f"{'teacher-fitted' if QUICK_MODELS else 'shipped'} TP-GMMs; writing {os.path.relpath(OUT, Path.cwd())}")
metrics = simulate_episode(scenario, spec, estimator, uses_dirt, models, passes=PASSES, out=OUT, seed=SEED,
                           video=VIDEO, progress=not FAST, timing=timing, command="notebooks/04_episode.ipynb")
print(f"status {metrics['status']}: {metrics['sim_time_s']:.1f} s simulated in {metrics['wall_time_s']:.1f} s "
      f"(real-time factor {metrics['realtime_factor']})")"""),
    ("md", """\
## What the eye saw before each pass (Fig. 7)

The right eye's image at the start of each pass, 2× upscaled, with the predicted frames (red initial,
green intermediate, blue final) and the planned path (yellow)."""),
    ("code", """\
passes = metrics["passes"]
key, label = ("ink_removed_fraction", "ink removed") if spec.task == "wipe" else ("lentils_in_bin_fraction", "lentils in the bin")
fig, axes = plt.subplots(1, len(passes), figsize=(6 * len(passes), 4.6), squeeze=False)
for k, (ax, record) in enumerate(zip(axes[0], passes), start=1):
    ax.imshow(plt.imread(OUT / f"pass_{k}.png"))
    ax.set_title(f"before pass {k}: predicted {record['task_predicted']}; after it, {label}: {100 * record[key]:.0f} %")
    ax.axis("off")
fig.tight_layout()"""),
    ("md", "## Metrics, pass by pass"),
    ("code", """\
columns = [(key, "{:.1%}"), ("lentils_off_table_fraction", "{:.1%}"), ("max_contact_force_N", "{:.2f}"),
           ("mean_contact_force_N", "{:.2f}"), ("tracking_error_rms_m", "{:.4f}"), ("arm_table_contact_samples", "{}")]
lines = ["| pass | task predicted | " + " | ".join(name for name, _ in columns) + " |",
         "|---|---|" + "---|" * len(columns)]
for k, record in enumerate(passes, start=1):
    lines.append(f"| {k} | {record['task_predicted']} | " + " | ".join(fmt.format(record[name]) for name, fmt in columns) + " |")
display(Markdown("\\n".join(lines)))
print(json.dumps({k: metrics[k] for k in ("task_true", "headline", "status", "sim_time_s", "wall_time_s",
                                          "realtime_factor", "seed", "scenario")}, indent=1))"""),
    ("md", """\
## Replay and video

`replay.html` is a self-contained Meshcat page (it can be opened in any browser; the frame below loads it
when this notebook runs in Jupyter from the repository). Drag to orbit, use the animation controls to
scrub through the episode."""),
    ("code", """\
replay = OUT / "replay.html"
print(f"Meshcat replay: {os.path.relpath(replay, Path.cwd())} ({replay.stat().st_size / 1e6:.1f} MB)")
display(IFrame(os.path.relpath(replay, Path.cwd()), width="100%", height=520))
if VIDEO and (OUT / "episode.mp4").exists():
    display(Video(os.path.relpath(OUT / "episode.mp4", Path.cwd()), width=640))"""),
]


def build(name: str) -> nbformat.NotebookNode:
    """The notebook `name` from its source (no outputs, deterministic cell ids)."""
    cells = []
    for i, (kind, source) in enumerate(NOTEBOOKS[name]):
        cell_id = f"{name.split('_')[0]}-{i:02d}"
        if kind == "md":
            cell = nbformat.v4.new_markdown_cell(source, id=cell_id)
        else:
            cell = nbformat.v4.new_code_cell(source, id=cell_id)
            if kind == "parameters":
                cell.metadata["tags"] = ["parameters"]
        cells.append(cell)
    nb = nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": KERNELSPEC, "language_info": LANGUAGE_INFO})
    nbformat.validate(nb)
    return nb


def text(name: str) -> str:
    return nbformat.writes(build(name)) + "\n"


def cells_only(nb: nbformat.NotebookNode) -> str:
    """The notebook as `text` writes it, less what a run adds: outputs, execution counts and times, the
    kernel's language details. Two notebooks with the same cells give the same string."""
    nb = copy.deepcopy(nb)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    nb.metadata = nbformat.from_dict({"kernelspec": KERNELSPEC, "language_info": LANGUAGE_INFO})
    return nbformat.writes(nb) + "\n"


def execute(nb: nbformat.NotebookNode, workdir: Path, timeout_s: int = 1800) -> nbformat.NotebookNode:
    """Run `nb` in place, in a kernel of this interpreter (whatever kernels the machine has), from `workdir`,
    each cell within `timeout_s` (nbclient's CellExecutionError names a failing one)."""
    import json
    import tempfile

    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient

    with tempfile.TemporaryDirectory() as kernels:
        (Path(kernels) / "icub-drake").mkdir()
        (Path(kernels) / "icub-drake" / "kernel.json").write_text(json.dumps(
            {"argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
             "display_name": "icub_drake", "language": "python"}))
        km = KernelManager(kernel_name="icub-drake", kernel_spec_manager=KernelSpecManager(kernel_dirs=[kernels]))
        NotebookClient(nb, km=km, timeout=timeout_s, resources={"metadata": {"path": str(workdir)}}).execute()
    nb.metadata["kernelspec"] = KERNELSPEC
    return nb


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    check = "--check" in args
    names = [a for a in args if not a.startswith("--")] or list(NOTEBOOKS)
    unknown = sorted(set(names) - set(NOTEBOOKS))
    if unknown:
        print(f"no notebook named {', '.join(unknown)}; expected one of {', '.join(NOTEBOOKS)}", file=sys.stderr)
        return 2
    stale = []
    for name in names:
        path = HERE / f"{name}.ipynb"
        if check:
            if not path.exists() or cells_only(nbformat.read(path, as_version=4)) != text(name):
                stale.append(path.name)
            continue
        start = time.perf_counter()
        nb = execute(build(name), HERE)
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_text(nbformat.writes(nb) + "\n")
        tmp.replace(path)
        print(f"wrote {path} (ran in {time.perf_counter() - start:.0f} s)")
    if stale:
        print(f"out of date with notebooks/make_notebooks.py: {', '.join(stale)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
