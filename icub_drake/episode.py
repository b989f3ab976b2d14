"""The episode: the robot cleans the table by itself — look, predict, execute, for each pass.

``build_episode`` wires camera → FrameEstimator → TpGmrTrajectorySource → DiffIkController → station, with
PressFeedforward, TableDirt and the lentils, into one Diagram named ``episode``; ``run_episode`` simulates
it pass by pass and measures what the paper's robot experiments report, plus the physics figures.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, EventStatus

from icub_drake.config import Scenario
from icub_drake.dirt.ink import InkGrid
from icub_drake.dirt.spec import DirtSpec, DirtSpecError
from icub_drake.learning.mirror import mirror_points, mirror_poses
from icub_drake.lentil_rest import LentilRest
from icub_drake.robot.icub import arm_bodies
from icub_drake.robot.ik import sponge_fk, sponge_ik
from icub_drake.robot.pass_plan import PassTiming
from icub_drake.station import VIDEO_VIEWS, Station, bin_half_inside, build_station, set_dirt, sponge_face_frame
from icub_drake.systems.diff_ik_controller import DiffIkController
from icub_drake.systems.frame_estimator import NOTHING, FrameEstimator, unpack_task_frames
from icub_drake.systems.meshcat_ink_visualizer import MeshcatInkVisualizer
from icub_drake.systems.press_feedforward import PressFeedforward
from icub_drake.systems.remaining_dirt import RemainingDirt, lentils_on_table
from icub_drake.systems.tp_gmr_trajectory_source import ARMS_CLEARANCE, TpGmrTrajectorySource

# The press of each task (N): a firm wipe that removes marker, a light sweep that pushes lentils without
# pinning them under the sponge. Both well inside the 2–10 N the sponge model is made for.
PRESS_N = {"wipe": 6.0, "sweep": 2.5}
LOOK_SETTLE = 1e-3  # s after a pass starts at which its look has run
# Replay keyframes per simulated second, as the video: Meshcat interpolates between them. At 30 a 3-pass
# sweep of 20 lentils wrote 19.6 MB, at 15 16.2: 10.5 MB of it the iCub meshes, 2.2 Meshcat itself.
REPLAY_FPS = 10.0


@dataclass
class ArmChain:
    """One working arm's loop: its look, its trajectory source, its differential IK and its press.

    Each arm works in its own frame: the right arm's is the root frame, the left arm's its mirror image
    (``mirrored``), in which the left arm is the right arm (`icub_drake.learning.mirror`). So both chains
    are made of the same parts on the right arm's kinematics, the left one fed the left arm's measured
    angles and commanding the left arm. `prefix`: "" for the right arm (its systems keep the single-arm
    episode's names), "left_" for the left."""

    side: str
    estimator: FrameEstimator
    source: TpGmrTrajectorySource
    controller: DiffIkController
    press: PressFeedforward

    @property
    def mirrored(self) -> bool:
        return _mirrored(self.side)

    @property
    def prefix(self) -> str:
        return _prefix(self.side)


def _mirrored(side: str) -> bool:
    return side == "left"


def _prefix(side: str) -> str:
    return "" if side == "right" else f"{side}_"


@dataclass
class Episode:
    """A built episode: its diagram and the parts the runner measures (`estimator`, `source` and
    `controller` are the right arm's, as in a single-arm episode; `chains` holds every working arm's)."""

    diagram: Diagram
    station: Station
    estimator: FrameEstimator
    source: TpGmrTrajectorySource
    controller: DiffIkController
    spec: DirtSpec
    timing: PassTiming
    context: object = None
    visualizer: object = None  # the MeshcatVisualizer, when built with one
    # Collision geometries of each arm's sponge and of the table top, to pick their contact out of every sample.
    sponge_geometries: dict = field(default_factory=dict)
    table_geometries: frozenset = frozenset()
    lentil_rest: LentilRest | None = None  # locks the lentils lying still away from the sponge (None: never)
    chains: dict = field(default_factory=dict)  # {side: ArmChain}, the working arms' in the scenario's order
    # Collision geometries of each arm (links, hand, sponge), where both work: a contact between them counts.
    arm_geometries: dict = field(default_factory=dict)


def build_episode(scenario: Scenario, spec: DirtSpec, estimator, models: dict, *, uses_dirt: bool = False,
                  timing: PassTiming = PassTiming(), overview: bool = False, press_N: dict = PRESS_N,
                  meshcat=None, skip_clean: bool = True, rest_lentils: bool = True,
                  arms_clearance: float = ARMS_CLEARANCE) -> Episode:
    """The episode diagram for the dirt `spec`.

    estimator: image → (task, frames (3, 3)) (with ``uses_dirt``: (image, remaining DirtSpec) → ...), or
    where both arms work {side: such an estimator} in each arm's frame (`estimators.make_estimator` makes
    them); models: {"wipe": TP-GMM, "sweep": TP-GMM}, in the right arm's frame (both arms use them); `overview`
    adds the video cameras (overview and close-up); `meshcat` a MeshcatVisualizer (replays); `skip_clean`:
    a look whose image shows nothing left to clean skips its pass (`CleanTableCheck`, an arm's half:
    `ArmCleanCheck`; off for an estimator that must not see the image, the blind baseline); `rest_lentils`:
    lock the lentils lying still away from the sponge between samples (`LentilRest`). Where both arms
    work, a pass gives them two turns (`PassTiming.turns`): the right arm leaves home at the look, the left
    after the smallest delay that keeps the two sponges `arms_clearance` apart at every instant (0: always
    at once; infinity: always after the right arm is home again; `TpGmrTrajectorySource`).
    Returns an Episode whose context holds the dirt.

    Exported ports: ``frame_estimator.task_frames``, ``trajectory_source.X_WE_desired`` and
    ``trajectory_source.planned_path`` (the right arm's), and for the left arm the same with ``left_``
    before them: its task frames and set-point in its own frame (the mirror image of the root frame), its
    planned path in the root frame; ``<side>_arm.position_measured``, ``camera.rgb_image``, the plant's
    contact results and body poses, ``table_dirt.ink_removed_fraction``.
    """
    if spec.binned is not None and len(spec.binned):
        # Every lentil body of an episode is dirt: its metrics count the ones that reach the bin.
        raise DirtSpecError(f"binned: an episode starts with an empty bin, got {len(spec.binned)} lentils in it; "
                            f"'binned' is for images of later looks (EyeView)")
    arms = list(scenario.arms)
    estimators = estimator if isinstance(estimator, dict) else {"right": estimator}
    if sorted(estimators) != sorted(arms):
        raise ValueError(f"estimators for arms {sorted(estimators)}; scenario {scenario.name!r} works arms {arms}: "
                         f"expected one estimator per working arm (estimators.make_estimator makes them)")
    if scenario.both_arms:
        timing = dataclasses.replace(timing, turns=len(arms))
    n_lentils = 0 if spec.lentils is None else len(spec.lentils)
    station = build_station(scenario, lentils=n_lentils, overview=overview)
    # Every chain runs on the right arm's kinematics, in its own frame (ArmChain).
    plant, joints, face = station.plant, station.robot.arm_joints, sponge_face_frame(station)
    ik_context = plant.CreateDefaultContext()

    def ik(p_W):
        return sponge_ik(plant, ik_context, face, joints, np.asarray(p_W, float))

    # Each arm's timeline, to time the left arm's pass against the right's.
    fk = sponge_fk(plant, face, joints) if scenario.both_arms else None

    table_z = scenario.table.xyz[2]
    q_mid = ik([-0.23, 0.14, table_z])
    builder = DiagramBuilder()
    sub = builder.AddSystem(station.diagram)
    remaining = None
    if uses_dirt:
        remaining = builder.AddNamedSystem("remaining_dirt", RemainingDirt(
            spec.task, InkGrid.empty(scenario.arms), [b.index() for b in station.lentils], table_z, scenario.table.xyz[0]))
        builder.Connect(sub.GetOutputPort("table_dirt.ink"), remaining.GetInputPort("ink"))
        builder.Connect(sub.GetOutputPort("plant.body_poses"), remaining.GetInputPort("body_poses"))
    chains = {}
    for side in arms:
        clean_check = None
        if skip_clean:
            from icub_drake.clean_table import ArmCleanCheck, CleanTableCheck

            clean_check = ArmCleanCheck(scenario, side) if scenario.both_arms else CleanTableCheck(scenario)
        prefix = _prefix(side)
        look = builder.AddNamedSystem(f"{prefix}frame_estimator", FrameEstimator(
            estimators[side], timing.period, uses_dirt=uses_dirt, clean_check=clean_check))
        source = builder.AddNamedSystem(f"{prefix}trajectory_source", TpGmrTrajectorySource(
            models, ik, station.arm_home(side), table_z, press_N, scenario.contact.sponge_hydroelastic_modulus, timing,
            after=bool(chains), mirrored=_mirrored(side), clearance=arms_clearance, fk=fk))
        controller = builder.AddNamedSystem(f"{prefix}diff_ik", DiffIkController(plant, joints, face, station.arm_home(side),
                                                                                 q_nominal=q_mid))
        press = builder.AddNamedSystem(f"{prefix}press", PressFeedforward(plant, joints, face))
        builder.Connect(sub.GetOutputPort("camera.rgb_image"), look.GetInputPort("rgb_image"))
        builder.Connect(look.GetOutputPort("task_frames"), source.GetInputPort("task_frames"))
        for name in ("X_WE_desired", "q_desired", "cartesian"):
            builder.Connect(source.GetOutputPort(name), controller.GetInputPort(name))
        builder.Connect(controller.GetOutputPort("position_commanded"), sub.GetInputPort(f"{side}_arm.position_commanded"))
        builder.Connect(source.GetOutputPort("press_force"), press.GetInputPort("press_force"))
        builder.Connect(sub.GetOutputPort(f"{side}_arm.position_measured"), press.GetInputPort("position_measured"))
        builder.Connect(press.GetOutputPort("torque_feedforward"), sub.GetInputPort(f"{side}_arm.torque_feedforward"))
        if chains:  # the first arm's timeline, for this one to time its pass against
            first = next(iter(chains.values())).source
            builder.Connect(first.GetOutputPort("planned_track"), source.GetInputPort("other_track"))
            builder.Connect(first.GetOutputPort("busy_until"), source.GetInputPort("other_busy_until"))
        if remaining is not None:
            builder.Connect(remaining.GetOutputPort("dirt"), look.GetInputPort("dirt"))
        builder.ExportOutput(sub.GetOutputPort(f"{side}_arm.position_measured"), f"{side}_arm.position_measured")
        builder.ExportOutput(source.GetOutputPort("X_WE_desired"), f"{prefix}trajectory_source.X_WE_desired")
        builder.ExportOutput(source.GetOutputPort("planned_path"), f"{prefix}trajectory_source.planned_path")
        builder.ExportOutput(look.GetOutputPort("task_frames"), f"{prefix}frame_estimator.task_frames")
        chains[side] = ArmChain(side, look, source, controller, press)
    for name in ("table_dirt.ink_removed_fraction", "plant.contact_results", "plant.body_poses", "camera.rgb_image"):
        builder.ExportOutput(sub.GetOutputPort(name), name)
    if overview:
        for view in VIDEO_VIEWS:
            builder.ExportOutput(sub.GetOutputPort(f"{view}_camera.rgb_image"), f"{view}_camera.rgb_image")
    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

        params = MeshcatVisualizerParams()
        params.publish_period = 1.0 / REPLAY_FPS
        visualizer = MeshcatVisualizer.AddToBuilder(builder, sub.GetOutputPort("scene_graph.query_object"), meshcat, params)
        ink = builder.AddNamedSystem("meshcat_ink", MeshcatInkVisualizer(meshcat, table_z, InkGrid.empty(scenario.arms)))
        builder.Connect(sub.GetOutputPort("table_dirt.ink"), ink.GetInputPort("ink"))
    diagram = builder.Build()
    diagram.set_name("episode")
    context = diagram.CreateDefaultContext()
    set_dirt(station, context, spec)
    sponges = {side: frozenset(plant.GetCollisionGeometriesForBody(plant.GetBodyByName("sponge", arm.tool_instance)))
               for side, arm in station.robot.arms.items()}
    table_ids = frozenset(plant.GetCollisionGeometriesForBody(plant.GetBodyByName("table_top")))
    arm_ids = {}
    if scenario.both_arms:
        arm_ids = {side: frozenset(g for body in arm_bodies(plant, station.robot, side)
                                   for g in plant.GetCollisionGeometriesForBody(body)) for side in arms}
    rest = LentilRest(station) if rest_lentils and len(station.lentils) else None
    right = chains[arms[0]]
    return Episode(diagram, station, right.estimator, right.source, right.controller, spec, timing, context, visualizer,
                   sponges, table_ids, rest, chains, arm_ids)


def eye_image(episode: Episode, context) -> np.ndarray:
    """The right eye's image now, (240, 320, 3) uint8 RGB: what a look gives the estimator (a copy)."""
    return np.array(episode.diagram.GetOutputPort("camera.rgb_image").Eval(context).data[:, :, :3])


def lentil_fractions(episode: Episode, context) -> tuple[float, float]:
    """(in the bin, off the table elsewhere) as fractions of the episode's lentils."""
    station = episode.station
    if not station.lentils:
        return 0.0, 0.0
    poses = episode.diagram.GetOutputPort("plant.body_poses").Eval(context)
    in_bin, on_table = lentil_places(np.array([poses[int(b.index())].translation() for b in station.lentils]),
                                     station.scenario)
    return float(in_bin.mean()), float((~in_bin & ~on_table).mean())


def lentil_places(p: np.ndarray, scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """(in the bin, on the table) (n,) bool for lentil positions p (n, 3) in the root frame."""
    bx, by, bz = scenario.bin.xyz
    hx, hy = bin_half_inside(scenario)
    # The bin's inside, from its bottom up to its rim (see models/urdf/bin.urdf).
    in_bin = (np.abs(p[:, 0] - bx) < hx) & (np.abs(p[:, 1] - by) < hy) & (p[:, 2] < bz + 0.005) & (p[:, 2] > bz - 0.16)
    return in_bin, lentils_on_table(p, scenario.table.xyz[2], scenario.table.xyz[0])


@dataclass
class PassRecord:
    """What one pass did, sampled along the way; forces and tracking errors per working arm."""

    frames: dict
    tasks: dict
    forces: dict = field(default_factory=dict)
    tracking: dict = field(default_factory=dict)
    arm_table_contacts: int = 0
    arm_contacts: int = 0


def _contact_sample(episode: Episode, context, record: PassRecord) -> None:
    """Each sponge's normal force on the table; any other robot body touching the table; the arms touching
    each other (where both work: any contact between one arm's geometries and the other's)."""
    diagram, station = episode.diagram, episode.station
    results = diagram.GetOutputPort("plant.contact_results").Eval(context)
    table = episode.table_geometries
    forces = dict.fromkeys(episode.sponge_geometries, 0.0)
    right, left = (episode.arm_geometries.get(side, frozenset()) for side in ("right", "left"))
    touching = False
    for i in range(results.num_hydroelastic_contacts()):
        info = results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        pair = {surface.id_M(), surface.id_N()}
        for side, sponge in episode.sponge_geometries.items():
            if pair & sponge and pair & table:
                forces[side] += abs(info.F_Ac_W().translational()[2])
        touching |= bool(pair & right and pair & left)
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        a, b = info.bodyA_index(), info.bodyB_index()
        names = {station.plant.get_body(a).name(), station.plant.get_body(b).name()}
        if "table_top" in names and not names & {"sponge", "lentil"}:
            record.arm_table_contacts += 1
        if right:
            pair = {info.point_pair().id_A, info.point_pair().id_B}
            touching |= bool(pair & right and pair & left)
    record.arm_contacts += int(touching)
    for side, force in forces.items():
        record.forces.setdefault(side, []).append(force)


def _tracking_sample(episode: Episode, context, record: PassRecord, chain: ArmChain) -> None:
    """The arm's sponge face against its set-point, in the arm's own frame."""
    station = episode.station
    plant_context = station.plant.GetMyContextFromRoot(context)
    actual = sponge_face_frame(station, chain.side).CalcPoseInWorld(plant_context).translation()
    if chain.mirrored:
        actual = mirror_points(actual)
    desired = episode.diagram.GetOutputPort(f"{chain.prefix}trajectory_source.X_WE_desired").Eval(context).translation()
    record.tracking.setdefault(chain.side, []).append(float(np.linalg.norm(actual - desired)))


NOT_FINITE = "the plant state is not finite"


def watch_for_divergence(episode: Episode, simulator: Simulator) -> None:
    """Stop `simulator` with a RuntimeError naming `NOT_FINITE` after any step that leaves NaN or infinity
    in the plant's state (lentils squeezed under the sponge can blow up).

    Without it the next step hands the state to Drake's gravity compensation, whose SetPositions aborts
    the whole process (a campaign measured it: "condition 'AllFinite(q)' failed"); the monitor runs after
    every step, before that. `simulate_episode` reports the error as a "diverged" episode."""
    plant = episode.station.plant

    def monitor(root_context):
        x = plant.GetPositionsAndVelocities(plant.GetMyContextFromRoot(root_context))
        if np.isfinite(x).all():
            return EventStatus.Succeeded()
        return EventStatus.Failed(plant, f"{NOT_FINITE} at t = {root_context.get_time():.3f} s")

    simulator.set_monitor(monitor)


def run_pass(episode: Episode, simulator: Simulator, k: int, sample_dt: float = 0.02, on_sample=None,
             on_look=None) -> dict:
    """Simulate pass k (0-based) to its end; returns its metrics (``skipped``: the look saw nothing left to
    clean; such a pass is not simulated past its look, since the arm rests at home and nothing moves).

    Where both arms work, ``arms`` holds each arm's task, frames (in the root frame), tracking and whether it
    rested; the pass's own figures are over both (the first working arm's task and frames, the worst
    tracking and force) and ``arm_contacts`` counts the samples in which the arms touched each other.
    on_look(context) is called once the pass's look has latched its frames; on_sample(t) at every sample.
    """
    diagram, context = episode.diagram, simulator.get_mutable_context()
    t0 = k * episode.timing.period
    # The look at t0 is a discrete event: it runs when the simulation steps past t0, not at t0 itself.
    simulator.AdvanceTo(t0 + LOOK_SETTLE)
    if on_look is not None:
        on_look(context)
    chains = episode.chains
    tasks, frames, plans = {}, {}, {}
    for side, chain in chains.items():
        tasks[side], own = unpack_task_frames(diagram.GetOutputPort(f"{chain.prefix}frame_estimator.task_frames").Eval(context))
        frames[side] = mirror_poses(own) if chain.mirrored else own
        plans[side] = chain.source.plan(chain.source.GetMyContextFromRoot(context))
    record = PassRecord(frames={side: np.round(f, 5).tolist() for side, f in frames.items()}, tasks=tasks)
    working = [side for side in chains if tasks[side] != NOTHING]
    t = t0 + LOOK_SETTLE
    plant_context = episode.station.plant.GetMyMutableContextFromRoot(context)
    while working and t < t0 + episode.timing.period - 1e-9:
        t = min(t + sample_dt, t0 + episode.timing.period)
        simulator.AdvanceTo(t)
        if episode.lentil_rest is not None:
            episode.lentil_rest.update(plant_context)
        _contact_sample(episode, context, record)
        for side, chain in chains.items():
            if plans[side].in_contact(t - t0):
                _tracking_sample(episode, context, record, chain)
        if on_sample is not None:
            on_sample(t)
    in_bin, off_table = lentil_fractions(episode, context)
    lead = working[0] if working else next(iter(chains))
    forces = [f for side in record.forces for f in record.forces[side]]
    contact_forces = [f for f in forces if f > 0.05]
    rms = {side: float(np.sqrt(np.mean(np.square(e)))) for side, e in record.tracking.items() if e}
    out = {
        "task_predicted": tasks[lead],
        "frames_predicted": record.frames[lead],
        "lentils_in_bin_fraction": in_bin,
        "lentils_off_table_fraction": off_table,
        "max_contact_force_N": float(max(forces, default=0.0)),
        "mean_contact_force_N": float(np.mean(contact_forces)) if contact_forces else 0.0,
        "tracking_error_rms_m": max(rms.values(), default=0.0),
        "arm_table_contact_samples": record.arm_table_contacts,
        "path_clipped": any(plan.clipped for plan in plans.values()),  # frames or path moved into REACH
        "skipped": not working,
    }
    if len(chains) > 1:
        out["arm_contacts"] = record.arm_contacts
        out["busy_s"] = max(plan.duration for plan in plans.values())  # until the last arm is home again
        out["arms"] = {side: {"task_predicted": tasks[side], "frames_predicted": record.frames[side],
                              "skipped": tasks[side] == NOTHING, "tracking_error_rms_m": rms.get(side, 0.0),
                              "max_contact_force_N": float(max(record.forces.get(side, []), default=0.0)),
                              "path_clipped": plans[side].clipped,
                              "started_s": float(plans[side].t_approach), "home_s": float(plans[side].duration)}
                       for side in chains}
    if episode.spec.task == "wipe":
        out["ink_removed_fraction"] = float(diagram.GetOutputPort("table_dirt.ink_removed_fraction").Eval(context)[0])
    return out
