"""The iCub in a MultibodyPlant: official model, root welded, the working arms PD-actuated, the rest welded.

The iCub's position-control mode is modelled by Drake's PD-controlled joint actuators on the 7 joints of
each working arm (the scenario's `arms`: the right, or both). Every other joint (torso, head, an idle arm,
legs) is removed and replaced by a weld at the scenario's angle: the paper keeps torso and head fixed
during the task, and welds cost nothing to simulate where held joints would add stiff degrees of freedom.
Each working arm carries a sponge on its palm. The left arm is the right arm's mirror image through the
root's x-z plane at equal joint angles, and so is its sponge (`LEFT_TOOL_ON_HAND`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PdControllerGains, RevoluteJoint
from pydrake.common.eigen_geometry import AngleAxis

from icub_drake.config import ARM_JOINTS, ARM_KEYS, Scenario, ScenarioError
from icub_drake.robot.mesh_cache import cached_model

END_EFFECTOR_FRAME = "r_hand_dh_frame"
END_EFFECTOR_FRAMES = {"right": END_EFFECTOR_FRAME, "left": "l_hand_dh_frame"}
# The model instance of each arm's tool; the right's keeps the single-arm station's name.
TOOL_INSTANCES = {"right": "tool", "left": "left_tool"}
# iKin's left hand frame is the mirror of the right's turned by π about its x (the fingers): its +z
# leaves the back of the hand. The tool's model is written for the right palm (+z) and is symmetric in
# its own y, so this weld makes the left sponge the mirror image of the right one.
LEFT_TOOL_ON_HAND = RigidTransform(RotationMatrix.MakeXRotation(np.pi), np.zeros(3))
# The links that an arm's joints move, after its side's prefix ("r_", "l_"); shoulder_1, shoulder_2,
# upper_arm, forearm and hand carry its collision geometry.
ARM_LINKS = ("shoulder_1", "shoulder_2", "shoulder_3", "upper_arm", "elbow_1", "forearm", "wrist_1", "hand")
# Renderer names: the right eye's, and any other camera's (e.g. an overview camera for videos).
EYE_RENDERER = "right_eye"
OVERVIEW_RENDERER = "overview"
# The eye's optical centre lies inside the head's visual mesh, whose face would fill a corner of the
# image; the real camera looks out through its lens. These links are drawn by the overview renderer only.
HIDDEN_FROM_EYE = ("head",)
# icub-models colours every link black, so the robot renders as a silhouette. The real iCub's covers are
# light grey plastic; this grey makes it read as a robot in the overview video and the Meshcat replay.
# The eye never sees the robot at its looks (home posture; tests/test_station.py), so the network's input
# does not depend on it.
ROBOT_RGBA = "0.78 0.78 0.8 1"


@dataclass
class ArmHandles:
    """One working arm: its 7 joints (shoulder to wrist) and the model instance of its sponge tool."""

    side: str
    joints: list[RevoluteJoint]
    tool_instance: ModelInstanceIndex

    @property
    def end_effector_frame(self) -> str:
        return END_EFFECTOR_FRAMES[self.side]


@dataclass
class RobotHandles:
    """What the builder needs of the robot after parsing; `arms` in the scenario's order."""

    instance: ModelInstanceIndex
    arms: dict[str, ArmHandles]

    @property
    def arm_joints(self) -> list[RevoluteJoint]:
        """The right arm's joints."""
        return self.arms["right"].joints

    @property
    def tool_instance(self) -> ModelInstanceIndex:
        """The right arm's tool."""
        return self.arms["right"].tool_instance


def _weld_joint_at(plant: MultibodyPlant, joint: RevoluteJoint, angle: float) -> None:
    """Replace `joint` by a weld with the same frames, at joint angle `angle` (radians)."""
    parent, child = joint.frame_on_parent(), joint.frame_on_child()
    X_FM = RigidTransform(RotationMatrix(AngleAxis(angle, joint.revolute_axis())), np.zeros(3))
    plant.RemoveJoint(joint)
    plant.WeldFrames(parent, child, X_FM)


def add_icub(plant: MultibodyPlant, parser: Parser, scenario: Scenario) -> RobotHandles:
    """Parse the robot and its tool into `plant` (not yet finalized) as the scenario says."""
    model = cached_model(scenario.robot)
    parser.package_map().Add("iCub", str(model.package_root))
    urdf = _hide_from_eye(model.urdf.read_text()).replace('<color rgba="0 0 0 1"', f'<color rgba="{ROBOT_RGBA}"')
    (instance,) = parser.AddModelsFromString(urdf, "urdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("root_link", instance), RigidTransform())

    revolute = [plant.get_joint(j) for j in plant.GetJointIndices(instance)]
    revolute = [j for j in revolute if isinstance(j, RevoluteJoint)]
    names = {j.name() for j in revolute}
    working = {name for side in scenario.arms for name in ARM_JOINTS[side]}
    unknown = sorted(set(scenario.fixed_joints_deg) - names)
    if unknown:
        raise ScenarioError(f"fixed_joints_deg.{unknown[0]}: no such joint in {scenario.robot}; expected one of {sorted(names - working)}")
    for joint in revolute:
        if joint.name() in working:
            continue
        lower, upper = joint.position_lower_limit(), joint.position_upper_limit()
        if joint.name() not in scenario.fixed_joints_deg:
            # Unnamed joints rest at zero, or at the limit nearest to it (e.g. the left elbow, ≥ 5.5°).
            _weld_joint_at(plant, joint, float(np.clip(0.0, lower, upper)))
            continue
        angle = np.deg2rad(scenario.fixed_joints_deg[joint.name()])
        if not lower - 1e-9 <= angle <= upper + 1e-9:
            raise ScenarioError(
                f"fixed_joints_deg.{joint.name()}: {np.rad2deg(angle):.2f}° is outside the joint's limits "
                f"[{np.rad2deg(lower):.2f}, {np.rad2deg(upper):.2f}]°"
            )
        _weld_joint_at(plant, joint, angle)

    efforts = _effort_limits(model.urdf)
    arms = {side: _add_arm(plant, instance, scenario, side, efforts) for side in scenario.arms}
    return RobotHandles(instance=instance, arms=arms)


def _add_arm(plant: MultibodyPlant, instance: ModelInstanceIndex, scenario: Scenario, side: str,
             efforts: dict[str, float]) -> ArmHandles:
    """Check the arm's home pose against its limits, set its damping, actuate it, weld its sponge."""
    config, key = scenario.arm_config(side), ARM_KEYS[side]
    arm = [plant.GetJointByName(name, instance) for name in ARM_JOINTS[side]]
    for i, (joint, home) in enumerate(zip(arm, config.home_deg)):
        lower, upper = joint.position_lower_limit(), joint.position_upper_limit()
        # 1e-4 rad: icub-models rounds its limits (-95° is -1.65806 rad there, 1e-6 rad short).
        if not lower - 1e-4 <= np.deg2rad(home) <= upper + 1e-4:
            raise ScenarioError(
                f"{key}.home_deg[{i}] ({joint.name()}): {home:.2f}° is outside the joint's limits "
                f"[{np.rad2deg(lower):.2f}, {np.rad2deg(upper):.2f}]°"
            )
    for joint, damping in zip(arm, config.joint_damping):
        joint.set_default_damping(damping)
    for joint, kp, kd in zip(arm, config.kp, config.kd):
        # Effort limits are the URDF's (the real motors'); the press force must respect them.
        actuator = plant.AddJointActuator(f"{joint.name()}_motor", joint, efforts.get(joint.name(), float("inf")))
        actuator.set_controller_gains(PdControllerGains(p=kp, d=kd))

    (tool,) = Parser(plant, TOOL_INSTANCES[side]).AddModels(str(scenario.model_path(scenario.tool_model)))
    plant.WeldFrames(
        plant.GetFrameByName(END_EFFECTOR_FRAMES[side], instance),
        plant.GetFrameByName("tool_base", tool),
        RigidTransform() if side == "right" else LEFT_TOOL_ON_HAND,
    )
    return ArmHandles(side=side, joints=arm, tool_instance=tool)


def _hide_from_eye(urdf: str) -> str:
    """The URDF text with the visuals of HIDDEN_FROM_EYE accepting only the overview renderer."""
    if "xmlns:drake" not in urdf:
        urdf = re.sub(r"<robot\b", '<robot xmlns:drake="http://drake.mit.edu"', urdf, count=1)
    for link in HIDDEN_FROM_EYE:
        block = re.search(rf'<link name="{link}">.*?</link>', urdf, flags=re.S)
        if block is None:
            raise ValueError(f"link {link!r} not found in the robot model")
        hidden = block.group(0).replace("<visual>", f'<visual>\n<drake:accepting_renderer name="{OVERVIEW_RENDERER}"/>')
        urdf = urdf[: block.start()] + hidden + urdf[block.end():]
    return urdf


def _effort_limits(urdf) -> dict[str, float]:
    """Each joint's `<limit effort=...>` in the URDF, N·m (Drake keeps it only for parsed actuators,
    and icub-models declares no transmissions)."""
    import xml.etree.ElementTree as ET

    limits = {}
    for joint in ET.parse(urdf).getroot().iter("joint"):
        limit = joint.find("limit")
        if limit is not None and limit.get("effort"):
            limits[joint.get("name")] = float(limit.get("effort"))
    return limits


def filter_robot_self_collisions(plant: MultibodyPlant, scene_graph, handles: RobotHandles) -> None:
    """The robot (with its tools) never collides with itself, except one working arm with the other.

    The iCub's controller does not check self collision either, and its coarse collision meshes of
    neighbouring links overlap at many poses. Two working arms stay collidable with each other (links,
    hands, sponges), so that the contact results show any touch between them (`arm_geometries`)."""
    bodies = [plant.get_body(b) for b in plant.GetBodyIndices(handles.instance)]
    for arm in handles.arms.values():
        bodies += [plant.get_body(b) for b in plant.GetBodyIndices(arm.tool_instance)]
    manager = scene_graph.collision_filter_manager()
    manager.Apply(CollisionFilterDeclaration().ExcludeWithin(plant.CollectRegisteredGeometries(bodies)))
    if len(handles.arms) == 2:
        right, left = (plant.CollectRegisteredGeometries(arm_bodies(plant, handles, side)) for side in ("right", "left"))
        manager.Apply(CollisionFilterDeclaration().AllowBetween(right, left))


def arm_bodies(plant: MultibodyPlant, handles: RobotHandles, side: str) -> list:
    """The bodies of working arm `side`: its links (`ARM_LINKS`) and its tool's."""
    prefix = side[0] + "_"
    bodies = [plant.GetBodyByName(prefix + link, handles.instance) for link in ARM_LINKS]
    return bodies + [plant.get_body(b) for b in plant.GetBodyIndices(handles.arms[side].tool_instance)]
