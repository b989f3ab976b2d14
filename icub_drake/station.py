"""The station: the iCub cleaning scene as one named Drake Diagram.

``build_station(scenario)`` returns a `Station` whose diagram exports ports named ``"<system>.<port>"``:

inputs, for each working arm ``<side>_arm`` (``right_arm``, and ``left_arm`` where the scenario's `arms`
  name it)
  ``<side>_arm.position_commanded`` (7,) rad — the arm's PD set-points (velocity set-points are their
  discrete derivative); ``<side>_arm.torque_feedforward`` (7,) N·m — added to the gravity compensation,
  e.g. Jᵀ·F for a press.
outputs
  ``table_dirt.ink`` (ny·nx,) ink amounts of the table's grid, ``table_dirt.ink_removed_fraction`` (1,);
  ``camera.rgb_image``, ``camera.depth_image``, ``camera.label_image`` (320×240, distorted unless the
  scenario says not; a label is the body index of the geometry seen, as MultibodyPlant assigns it);
  ``plant.state``, ``plant.contact_results``, ``plant.body_poses``, ``scene_graph.query_object``;
  ``<side>_arm.position_measured``, ``<side>_arm.velocity_estimated`` (7,) for each working arm.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    MakeRenderEngineVtk,
    ProximityProperties,
    RenderCameraCore,
    Role,
    RoleAssign,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Demultiplexer,
    MatrixGain,
    Multiplexer,
    StateInterpolatorWithDiscreteDerivative,
)
from pydrake.systems.sensors import CameraInfo, RgbdSensor

from icub_drake.appearance import add_appearance, renderer_params
from icub_drake.config import Scenario, check_arm
from icub_drake.robot.eye_camera import eye_pose, required_margin
from icub_drake.robot.icub import (
    EYE_RENDERER,
    OVERVIEW_RENDERER,
    RobotHandles,
    add_icub,
    filter_robot_self_collisions,
)
from icub_drake.dirt.ink import InkGrid, rasterize
from icub_drake.dirt.spec import LENTIL_DIAMETER, DirtSpec
from icub_drake.systems.ink_compositor import InkCompositor
from icub_drake.systems.lens_distortion import LensDistortion
from icub_drake.systems.table_dirt import TableDirt

# The arm's PD set-points change at this rate at most (the iCub's position interface runs at 100 Hz).
COMMAND_PERIOD = 0.01


@dataclass
class Station:
    """The built diagram and the handles a user needs to drive and inspect it."""

    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: object
    robot: RobotHandles
    scenario: Scenario
    X_WC: RigidTransform  # camera pose in the world (= robot root) frame
    table_dirt: TableDirt
    lentils: list  # the free lentil bodies

    @property
    def home_positions(self) -> np.ndarray:
        """(7,) right-arm home angles, rad."""
        return self.arm_home("right")

    def arm_home(self, side: str) -> np.ndarray:
        """(7,) home angles of working arm `side`, rad."""
        return np.deg2rad(self.scenario.arm_config(side).home_deg)


# A lentil touches the world through three point contacts (models/urdf/lentil.urdf).
LENTIL_CONTACTS = 3


def foam_point_stiffness(modulus: float) -> float:
    """Point-contact stiffness (N/m) of the sponge against one of a lentil's three contact spheres.

    Hydroelastic contact covers the sponge against the table only; a lentil is a point-contact body, and
    without this the pair took the lentil's own 2000 N/m, so a lentil under the face held the sponge 2 mm
    off the table like a pebble (measured: no sponge–table force through whole strokes, the arm's PD pushing
    ~3 mm into the lentils, and up to 3 mm of extra drag behind the path). A foam of modulus E indented by
    a flat disc of diameter d behaves as a spring of E·d (a flat punch on an elastic half-space, Poisson's
    ratio ≈ 0 for open-cell foam): 50 N/m for a lentil in a 10 kPa foam, shared by its three spheres. The
    face then closes over a lentil (0.1 N on it at 2 mm) and stays on the table, as a sponge does."""
    return modulus * LENTIL_DIAMETER / LENTIL_CONTACTS


def _set_proximity(scene_graph, plant: MultibodyPlant, body, mu: float, modulus=None, dissipation=None) -> None:
    """Overwrite friction (and, for the compliant sponge, the hydroelastic modulus, the point-contact
    stiffness it implies (`foam_point_stiffness`) and the dissipation) of `body`'s collision geometry."""
    inspector = scene_graph.model_inspector()
    for gid in plant.GetCollisionGeometriesForBody(body):
        props = ProximityProperties(inspector.GetProximityProperties(gid))
        props.UpdateProperty("material", "coulomb_friction", CoulombFriction(mu, mu))
        if modulus is not None:
            props.UpdateProperty("hydroelastic", "hydroelastic_modulus", modulus)
            props.UpdateProperty("material", "point_contact_stiffness", foam_point_stiffness(modulus))
        if dissipation is not None:
            props.UpdateProperty("material", "hunt_crossley_dissipation", dissipation)
        scene_graph.AssignRole(plant.get_source_id(), gid, props, RoleAssign.kReplace)


def _add_scene(plant: MultibodyPlant, scene_graph, scenario: Scenario, robot: RobotHandles) -> None:
    for key in ("table", "bin"):
        placement = getattr(scenario, key)
        (instance,) = Parser(plant, key).AddModels(str(scenario.model_path(placement.model)))
        # Each model's first link carries the model frame (see their URDFs).
        body = plant.get_body(plant.GetBodyIndices(instance)[0])
        plant.WeldFrames(plant.world_frame(), body.body_frame(), RigidTransform(placement.xyz))
        if key == "table":
            _set_proximity(scene_graph, plant, body, scenario.contact.table_friction)
    c = scenario.contact
    for arm in robot.arms.values():
        sponge = plant.GetBodyByName("sponge", arm.tool_instance)
        _set_proximity(scene_graph, plant, sponge, c.sponge_friction, c.sponge_hydroelastic_modulus,
                       c.sponge_hunt_crossley_dissipation)


def camera_pose(scenario: Scenario) -> RigidTransform:
    """X_WC of the right-eye camera from the iKin v2 eye chain at the scenario's torso/head pose."""
    return RigidTransform(eye_pose(scenario))


def _add_camera(builder: DiagramBuilder, scene_graph, scenario: Scenario, X_WC: RigidTransform):
    """The camera sub-diagram: RgbdSensor → InkCompositor (→ LensDistortion); returns it for wiring."""
    cam = scenario.camera
    margin = required_margin(cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2) if cam.distortion else 0
    info = CameraInfo(cam.width + 2 * margin, cam.height + 2 * margin, cam.fx, cam.fy, cam.cx + margin, cam.cy + margin)
    core = RenderCameraCore(EYE_RENDERER, info, ClippingRange(cam.near, cam.far), RigidTransform())
    sub = DiagramBuilder()
    sensor = sub.AddNamedSystem(
        "rgbd_sensor",
        RgbdSensor(scene_graph.world_frame_id(), X_WC, ColorRenderCamera(core, False), DepthRenderCamera(core, DepthRange(cam.near, cam.far))),
    )
    sub.ExportInput(sensor.query_object_input_port(), "query_object")
    ink = sub.AddNamedSystem("ink_compositor", InkCompositor(info, X_WC, scenario.table.xyz[2], InkGrid.empty(scenario.arms)))
    sub.Connect(sensor.color_image_output_port(), ink.GetInputPort("rgb_image_rendered"))
    sub.Connect(sensor.depth_image_32F_output_port(), ink.GetInputPort("depth_image_rendered"))
    sub.ExportInput(ink.GetInputPort("ink"), "ink")
    if cam.distortion:
        lens = sub.AddNamedSystem("lens_distortion", LensDistortion(cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2, margin))
        sub.Connect(ink.GetOutputPort("rgb_image"), lens.GetInputPort("rgb_image_pinhole"))
        sub.Connect(sensor.depth_image_32F_output_port(), lens.GetInputPort("depth_image_pinhole"))
        sub.Connect(sensor.label_image_output_port(), lens.GetInputPort("label_image_pinhole"))
        for name in ("rgb_image", "depth_image", "label_image"):
            sub.ExportOutput(lens.GetOutputPort(name), name)
    else:
        sub.ExportOutput(ink.GetOutputPort("rgb_image"), "rgb_image")
        sub.ExportOutput(sensor.depth_image_32F_output_port(), "depth_image")
        sub.ExportOutput(sensor.label_image_output_port(), "label_image")
    camera = sub.Build()
    camera.set_name("camera")
    return builder.AddSystem(camera)


OVERVIEW_SIZE = (480, 360)
# (eye, target) of the video's cameras, root frame (m). The overview: in front of the robot and to its
# right, above the table, the whole robot and the table. The close-up: from the robot's left, low over
# the gap, looking along it: the workspace large, the sponge on it, and down into the bin, whose 15 cm
# deep, 6 cm wide inside is hidden from anywhere far from the gap's line (from over the table the near
# wall hides its bottom); from the left, since the arm's home is raised on the right.
VIDEO_VIEWS = {
    "overview": (np.array([-0.70, 0.55, 0.60]), np.array([-0.20, 0.12, -0.03])),
    "closeup": (np.array([-0.22, -0.30, 0.50]), np.array([-0.16, 0.14, -0.06])),
}


def look_at(eye: np.ndarray, target: np.ndarray) -> RigidTransform:
    """X_WC of a camera at `eye` looking at `target` (z forward, x right, y down; world z up)."""
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    from pydrake.math import RotationMatrix

    return RigidTransform(RotationMatrix(np.column_stack([x, y, z])), eye)


def _add_video_camera(builder: DiagramBuilder, scene_graph, dirt, scenario: Scenario, name: str):
    """A colour camera of `VIDEO_VIEWS[name]` for episode videos (the eye's hidden links drawn: it renders with
    the overview renderer), with the table's ink drawn into it as into the eye's image (the same grid: it
    fades where the sponge wipes); returns the system whose ``rgb_image`` is the picture."""
    w, h = OVERVIEW_SIZE
    info = CameraInfo(w, h, np.deg2rad(50.0))
    core = RenderCameraCore(OVERVIEW_RENDERER, info, ClippingRange(0.05, 5.0), RigidTransform())
    X_WC = look_at(*VIDEO_VIEWS[name])
    sensor = builder.AddNamedSystem(
        f"{name}_camera",
        RgbdSensor(scene_graph.world_frame_id(), X_WC, ColorRenderCamera(core, False),
                   DepthRenderCamera(core, DepthRange(0.05, 5.0))),
    )
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    ink = builder.AddNamedSystem(f"{name}_ink_compositor",
                                 InkCompositor(info, X_WC, scenario.table.xyz[2], InkGrid.empty(scenario.arms)))
    builder.Connect(sensor.color_image_output_port(), ink.GetInputPort("rgb_image_rendered"))
    builder.Connect(sensor.depth_image_32F_output_port(), ink.GetInputPort("depth_image_rendered"))
    builder.Connect(dirt.GetOutputPort("ink"), ink.GetInputPort("ink"))
    return ink


def _add_arm(builder: DiagramBuilder, plant: MultibodyPlant, scenario: Scenario, robot: RobotHandles, side: str,
             feedforward: bool):
    """Arm `side`'s interface sub-diagram ``"<side>_arm"``: set-points → PD desired state, gravity
    compensation + feedforward → its actuation, and its joints' measured state."""
    joints = robot.arms[side].joints
    n = len(joints)
    sub = DiagramBuilder()
    interp = sub.AddNamedSystem("setpoint_derivative", StateInterpolatorWithDiscreteDerivative(n, COMMAND_PERIOD, suppress_initial_transient=True))
    sub.ExportInput(interp.get_input_port(), "position_commanded")
    sub.ExportOutput(interp.get_output_port(), "desired_state")

    total = sub.AddNamedSystem("torque_sum", Adder(2, n))
    if feedforward:
        sub.ExportInput(total.get_input_port(1), "torque_feedforward")
    else:
        zero = sub.AddNamedSystem("no_feedforward", ConstantVectorSource(np.zeros(n)))
        sub.Connect(zero.get_output_port(), total.get_input_port(1))
    if scenario.arm_config(side).gravity_compensation:
        # Generalized forces are indexed by velocity, the arm's torques by its joints.
        select = np.zeros((n, plant.num_velocities()))
        for i, joint in enumerate(joints):
            select[i, joint.velocity_start()] = 1.0
        gravity = sub.AddNamedSystem("gravity_compensation", InverseDynamics(plant, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
        pick = sub.AddNamedSystem("arm_torques", MatrixGain(select))
        sub.Connect(gravity.get_output_port(), pick.get_input_port())
        sub.Connect(pick.get_output_port(), total.get_input_port(0))
        sub.ExportInput(gravity.get_input_port_estimated_state(), "plant_state")
    else:
        zero = sub.AddNamedSystem("no_gravity_compensation", ConstantVectorSource(np.zeros(n)))
        sub.Connect(zero.get_output_port(), total.get_input_port(0))
    sub.ExportOutput(total.get_output_port(), "actuation")

    # The robot instance's state holds every working arm's joints, [q, v] in the instance's order: this
    # arm's positions, then its velocities.
    nq, nv = plant.num_positions(robot.instance), plant.num_velocities(robot.instance)
    q_order = plant.GetPositionsFromArray(robot.instance, np.arange(plant.num_positions(), dtype=float)).astype(int)
    v_order = plant.GetVelocitiesFromArray(robot.instance, np.arange(plant.num_velocities(), dtype=float)).astype(int)
    q_local, v_local = ({int(k): i for i, k in enumerate(order)} for order in (q_order, v_order))
    pick_state = np.zeros((2 * n, nq + nv))
    for i, joint in enumerate(joints):
        pick_state[i, q_local[joint.position_start()]] = 1.0
        pick_state[n + i, nq + v_local[joint.velocity_start()]] = 1.0
    state = sub.AddNamedSystem("arm_state", MatrixGain(pick_state))
    split = sub.AddNamedSystem("arm_state_split", Demultiplexer([n, n]))
    sub.Connect(state.get_output_port(), split.get_input_port())
    sub.ExportInput(state.get_input_port(), "robot_state")
    sub.ExportOutput(split.get_output_port(0), "position_measured")
    sub.ExportOutput(split.get_output_port(1), "velocity_estimated")
    arm = sub.Build()
    arm.set_name(f"{side}_arm")
    return builder.AddSystem(arm)


def _wire_arms(builder: DiagramBuilder, plant: MultibodyPlant, scenario: Scenario, robot: RobotHandles,
               feedforward: bool) -> None:
    """Each working arm's sub-diagram, its ports exported as ``"<side>_arm.<port>"``, and the plant's
    actuation and PD desired state gathered from them in actuator order (the arms' order of creation)."""
    arms = [_add_arm(builder, plant, scenario, robot, side, feedforward) for side in robot.arms]
    n = [len(a.joints) for a in robot.arms.values()]
    actuation = builder.AddNamedSystem("actuation", Multiplexer(n))
    # The plant's desired state is [q of every actuator, v of every actuator]; each arm gives [q, v].
    desired = builder.AddNamedSystem("desired_state", Multiplexer(n + n))
    for k, (side, arm) in enumerate(zip(robot.arms, arms)):
        builder.Connect(arm.GetOutputPort("actuation"), actuation.get_input_port(k))
        split = builder.AddNamedSystem(f"{side}_arm_desired_split", Demultiplexer([n[k], n[k]]))
        builder.Connect(arm.GetOutputPort("desired_state"), split.get_input_port())
        builder.Connect(split.get_output_port(0), desired.get_input_port(k))
        builder.Connect(split.get_output_port(1), desired.get_input_port(len(n) + k))
        builder.Connect(plant.get_state_output_port(robot.instance), arm.GetInputPort("robot_state"))
        if scenario.arm_config(side).gravity_compensation:
            builder.Connect(plant.get_state_output_port(), arm.GetInputPort("plant_state"))
        builder.ExportInput(arm.GetInputPort("position_commanded"), f"{side}_arm.position_commanded")
        if feedforward:
            builder.ExportInput(arm.GetInputPort("torque_feedforward"), f"{side}_arm.torque_feedforward")
        builder.ExportOutput(arm.GetOutputPort("position_measured"), f"{side}_arm.position_measured")
        builder.ExportOutput(arm.GetOutputPort("velocity_estimated"), f"{side}_arm.velocity_estimated")
    builder.Connect(actuation.get_output_port(), plant.get_actuation_input_port())
    builder.Connect(desired.get_output_port(), plant.get_desired_state_input_port(robot.instance))


def _add_lentils(plant: MultibodyPlant, scenario: Scenario, count: int) -> list:
    """`count` free lentil bodies, parked in a row under the table until `set_dirt` places them."""
    bodies = []
    for k in range(count):
        (instance,) = Parser(plant, f"lentil_{k:03d}").AddModels(str(scenario.model_path(scenario.lentil_model)))
        body = plant.get_body(plant.GetBodyIndices(instance)[0])
        plant.SetDefaultFloatingBaseBodyPose(body, RigidTransform(_parking(k)))
        bodies.append(body)
    return bodies


def _parking(k: int) -> np.ndarray:
    # Under the table top, far from the robot and out of the eye's view.
    return np.array([-0.6 - 0.01 * (k % 20), -0.3 + 0.01 * (k // 20), -0.5])


def build_station(scenario: Scenario, *, camera: bool = True, feedforward_input: bool = True, lentils: int = 0,
                  overview: bool = False) -> Station:
    """Build the station diagram named ``"station"`` (see the module docstring for its ports).

    `lentils` free lentil bodies are added (parked out of view until `set_dirt` places them); with
    `camera=False` there is no right-eye camera (faster, for control and contact work); `overview` adds
    the video's cameras (`VIDEO_VIEWS`), exported as ``overview_camera.rgb_image`` (the whole scene) and
    ``closeup_camera.rgb_image`` (the workspace and the bin).
    """
    builder = DiagramBuilder()
    c = scenario.contact
    config = MultibodyPlantConfig(
        time_step=c.time_step,
        discrete_contact_approximation=c.discrete_contact_approximation,
        contact_model="hydroelastic_with_fallback",
    )
    plant, scene_graph = AddMultibodyPlant(config, builder)
    plant.set_name("plant")
    scene_graph.set_name("scene_graph")
    robot = add_icub(plant, Parser(plant), scenario)
    _add_scene(plant, scene_graph, scenario, robot)
    add_appearance(plant, scenario)
    filter_robot_self_collisions(plant, scene_graph, robot)
    lentil_bodies = _add_lentils(plant, scenario, lentils)
    plant.Finalize()
    for side, arm in robot.arms.items():
        for joint, q in zip(arm.joints, np.deg2rad(scenario.arm_config(side).home_deg)):
            joint.set_default_angle(q)
    _wire_arms(builder, plant, scenario, robot, feedforward_input)

    dirt = builder.AddNamedSystem(
        "table_dirt",
        TableDirt(plant, [plant.GetBodyByName("sponge", arm.tool_instance) for arm in robot.arms.values()],
                  plant.GetBodyByName("table_top"), InkGrid.empty(scenario.arms)),
    )
    builder.Connect(plant.get_contact_results_output_port(), dirt.GetInputPort("contact_results"))
    builder.Connect(plant.get_body_poses_output_port(), dirt.GetInputPort("body_poses"))
    builder.ExportOutput(dirt.GetOutputPort("ink"), "table_dirt.ink")
    builder.ExportOutput(dirt.GetOutputPort("ink_removed_fraction"), "table_dirt.ink_removed_fraction")

    X_WC = camera_pose(scenario)
    if camera:
        scene_graph.AddRenderer(EYE_RENDERER, MakeRenderEngineVtk(renderer_params(scenario)))
        cam = _add_camera(builder, scene_graph, scenario, X_WC)
        builder.Connect(scene_graph.get_query_output_port(), cam.GetInputPort("query_object"))
        builder.Connect(dirt.GetOutputPort("ink"), cam.GetInputPort("ink"))
        builder.ExportOutput(cam.GetOutputPort("rgb_image"), "camera.rgb_image")
        builder.ExportOutput(cam.GetOutputPort("depth_image"), "camera.depth_image")
        builder.ExportOutput(cam.GetOutputPort("label_image"), "camera.label_image")

    if overview:
        scene_graph.AddRenderer(OVERVIEW_RENDERER, MakeRenderEngineVtk(renderer_params(scenario)))
        for name in VIDEO_VIEWS:
            picture = _add_video_camera(builder, scene_graph, dirt, scenario, name)
            builder.ExportOutput(picture.GetOutputPort("rgb_image"), f"{name}_camera.rgb_image")

    builder.ExportOutput(plant.get_state_output_port(), "plant.state")
    builder.ExportOutput(plant.get_contact_results_output_port(), "plant.contact_results")
    builder.ExportOutput(plant.get_body_poses_output_port(), "plant.body_poses")
    builder.ExportOutput(scene_graph.get_query_output_port(), "scene_graph.query_object")
    diagram = builder.Build()
    diagram.set_name("station")
    return Station(diagram, plant, scene_graph, robot, scenario, X_WC, dirt, lentil_bodies)


# The bin's depth, from its rim down to the top of its bottom (models/urdf/bin*.urdf).
BIN_DEPTH = 0.15


@functools.lru_cache(maxsize=8)
def _bin_half_inside(path: str) -> tuple[float, float]:
    """Half the inside (x, y) of a bin model, m: the inner faces of its walls (collisions named wall_*)."""
    import xml.etree.ElementTree as ET

    axes = {"wall_table_side": 0, "wall_robot_side": 0, "wall_left": 1, "wall_right": 1}
    half, found = {}, []
    for collision in ET.parse(path).getroot().iter("collision"):
        name = collision.get("name", "")
        if name in axes:
            found.append(name)
            axis = axes[name]
            origin = [float(v) for v in collision.find("origin").get("xyz").split()]
            size = [float(v) for v in collision.find("geometry/box").get("size").split()]
            # Rounded to the µm the model is written in: 0.0325 − 0.0025 is 0.03, not 0.030000000000000002.
            half.setdefault(axis, round(abs(origin[axis]) - size[axis] / 2, 6))
    if set(half) != {0, 1}:
        raise ValueError(f"bin model {path} has the walls {found}; expected box collisions named {sorted(axes)}")
    return half[0], half[1]


def bin_half_inside(scenario: Scenario) -> tuple[float, float]:
    """Half the inside (x, y) of the scenario's bin, m, around its model frame."""
    return _bin_half_inside(str(scenario.model_path(scenario.bin.model)))


def bin_inside(scenario: Scenario) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges (m, root frame) of the scenario's bin's inside."""
    (x, y, _), (hx, hy) = scenario.bin.xyz, bin_half_inside(scenario)
    return (x - hx, x + hx), (y - hy, y + hy)


def set_dirt(station: Station, context, spec: DirtSpec | None) -> None:
    """Put `spec`'s dirt on the table in `context` (a context of `station.diagram` or of a diagram
    containing it): the scribble's ink into TableDirt, the lentils resting on the table and its binned
    lentils on the bin's bottom; `None` cleans."""
    dirt_context = station.table_dirt.GetMyMutableContextFromRoot(context)
    plant_context = station.plant.GetMyMutableContextFromRoot(context)
    grid = InkGrid.empty(station.scenario.arms)
    if spec is not None and spec.scribble is not None:
        rasterize(spec.scribble, grid)
    station.table_dirt.set_ink(dirt_context, grid)
    xy = spec.lentils if spec is not None and spec.lentils is not None else np.zeros((0, 2))
    binned = spec.binned if spec is not None and spec.binned is not None else np.zeros((0, 2))
    if len(xy) + len(binned) > len(station.lentils):
        raise ValueError(f"the dirt has {len(xy)} lentils (+ {len(binned)} in the bin) but the station was built with "
                         f"{len(station.lentils)}; build it with lentils={len(xy) + len(binned)} or more")
    (x0, x1), (y0, y1) = bin_inside(station.scenario)
    outside = ~((binned[:, 0] >= x0) & (binned[:, 0] <= x1) & (binned[:, 1] >= y0) & (binned[:, 1] <= y1))
    if outside.any():
        bad = binned[np.argmax(outside)]
        raise ValueError(f"binned lentil ({bad[0]:.3f}, {bad[1]:.3f}) m is outside the bin's inside, "
                         f"x in [{x0:.3f}, {x1:.3f}], y in [{y0:.3f}, {y1:.3f}] (root frame)")
    # A lentil lies flat (its disc axis is the body's z), its centre 1 mm above the table top (the bin's bottom).
    z_table = station.scenario.table.xyz[2] + 0.001
    z_bin = station.scenario.bin.xyz[2] - BIN_DEPTH + 0.001
    for k, body in enumerate(station.lentils):
        if k < len(xy):
            p = np.array([xy[k, 0], xy[k, 1], z_table])
        elif k < len(xy) + len(binned):
            p = np.r_[binned[k - len(xy)], z_bin]
        else:
            p = _parking(k)
        station.plant.SetFreeBodyPose(plant_context, body, RigidTransform(p))


def sponge_face_frame(station: Station, side: str = "right"):
    """The frame at the centre of arm `side`'s sponge's working face (the tool point that follows the path)."""
    return station.plant.GetFrameByName("sponge_face", _arm(station, side).tool_instance)


def end_effector_frame(station: Station, side: str = "right"):
    return station.plant.GetFrameByName(_arm(station, side).end_effector_frame, station.robot.instance)


def _arm(station: Station, side: str):
    check_arm(side)
    if side not in station.robot.arms:
        raise ValueError(f"arm {side!r} does not work in scenario {station.scenario.name!r}; its arms: {list(station.robot.arms)}")
    return station.robot.arms[side]
