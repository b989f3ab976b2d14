"""The parsed right arm against iKin's v1.0 DH table of the iCub's right arm (written out here, with our own FK)."""

import numpy as np
import pytest

from icub_drake.config import RIGHT_ARM_JOINTS
from icub_drake.station import end_effector_frame

D = np.pi / 180
# (a, d, alpha, offset) of iKin iCubArm("right") v1.0: torso pitch, roll, yaw, then the 7 arm joints.
ARM_V1 = np.array([
    [0.032, 0, np.pi / 2, 0], [0, -0.0055, np.pi / 2, -np.pi / 2], [-0.0233647, -0.1433, np.pi / 2, -105 * D],
    [0, -0.10774, np.pi / 2, -np.pi / 2], [0, 0, -np.pi / 2, -np.pi / 2], [-0.015, -0.15228, -np.pi / 2, -105 * D],
    [0.015, 0, np.pi / 2, 0], [0, -0.1373, np.pi / 2, -np.pi / 2], [0, 0, np.pi / 2, np.pi / 2],
    [0.0625, 0.016, 0, np.pi],
])
LIMITS_DEG = [(-95.5, 5), (0, 160.8), (-37, 100), (5.5, 106), (-50, 50), (-65, 10), (-25, 25)]
H0 = np.array([[0, -1, 0, 0], [0, 0, -1, 0], [1, 0, 0, 0], [0, 0, 0, 1]], dtype=float)


def dh_fk(q):
    h = H0.copy()
    for (a, d, alpha, offset), theta in zip(ARM_V1, q):
        t = theta + offset
        h = h @ np.array([
            [np.cos(t), -np.sin(t) * np.cos(alpha), np.sin(t) * np.sin(alpha), a * np.cos(t)],
            [np.sin(t), np.cos(t) * np.cos(alpha), -np.cos(t) * np.sin(alpha), a * np.sin(t)],
            [0, np.sin(alpha), np.cos(alpha), d],
            [0, 0, 0, 1],
        ])
    return h


def test_dh_table_reproduces_the_documented_zero_pose():
    h = dh_fk(np.zeros(10))
    np.testing.assert_allclose(h[:3, 3], [-0.0108, 0.0941, -0.1768], atol=1e-4)
    np.testing.assert_allclose(h[:3, :3], [[0, 1, 0], [0, 0, -1], [-1, 0, 0]], atol=1e-9)


def test_right_arm_has_seven_pd_actuated_joints_with_icub_limits(station):
    plant = station.plant
    assert plant.num_actuators() == 7 and plant.num_positions() == 7
    assert [j.name() for j in station.robot.arm_joints] == list(RIGHT_ARM_JOINTS)
    for joint, (lo, hi) in zip(station.robot.arm_joints, LIMITS_DEG):
        # iKin and the URDF agree to 0.5° (shoulder pitch: −95.5 in iKin, −95.0 in icub-models).
        assert np.rad2deg(joint.position_lower_limit()) == pytest.approx(lo, abs=0.51)
        assert np.rad2deg(joint.position_upper_limit()) == pytest.approx(hi, abs=0.51)
    for i in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(plant.GetJointActuatorIndices()[i])
        assert actuator.has_controller()
        assert actuator.get_controller_gains().p > 0


def test_forward_kinematics_matches_ikin_over_random_configurations(station):
    plant = station.plant
    context = plant.CreateDefaultContext()
    frame = end_effector_frame(station)
    joints = station.robot.arm_joints
    lo = np.array([j.position_lower_limit() for j in joints])
    hi = np.array([j.position_upper_limit() for j in joints])
    rng = np.random.default_rng(2024)
    worst_p, worst_r = 0.0, 0.0
    for _ in range(200):
        q = rng.uniform(lo, hi)
        plant.SetPositions(context, q)
        X = frame.CalcPoseInWorld(context)
        h = dh_fk(np.r_[0.0, 0.0, 0.0, q])  # torso welded at zero (scenario)
        worst_p = max(worst_p, np.linalg.norm(X.translation() - h[:3, 3]))
        cos = (np.trace(X.rotation().matrix().T @ h[:3, :3]) - 1) / 2
        worst_r = max(worst_r, np.rad2deg(np.arccos(np.clip(cos, -1, 1))))
    assert worst_p < 2e-3, f"position error {worst_p * 1e3:.3f} mm"
    assert worst_r < 0.5, f"orientation error {worst_r:.3f}°"
