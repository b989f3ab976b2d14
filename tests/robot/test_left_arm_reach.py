"""The left arm's reach map is the right's mirrored, and the left arm's own IK agrees with it."""

import numpy as np
import pytest

from icub_drake import reach
from icub_drake.config import load_scenario
from icub_drake.learning.mirror import mirror_points
from icub_drake.robot.ik import sponge_ik
from icub_drake.station import build_station, sponge_face_frame


@pytest.fixture(scope="module")
def both():
    return build_station(load_scenario("both_arms"), camera=False)


def test_the_left_map_is_the_right_map_mirrored():
    rng = np.random.default_rng(0)
    p = np.column_stack([rng.uniform(-0.32, -0.12, 400), rng.uniform(-0.32, 0.32, 400), rng.uniform(-0.04, 0.02, 400)])
    left, right_of_mirror = reach.reachable(p, -0.03, "left"), reach.reachable(mirror_points(p), -0.03, "right")
    np.testing.assert_array_equal(left, right_of_mirror)
    assert 0.1 < left.mean() < 0.9  # some in, some out
    np.testing.assert_allclose(reach.clip_to_contact(p[:, :2], arm="left"), mirror_points(reach.clip_to_contact(mirror_points(p[:, :2]))))
    np.testing.assert_allclose(reach.yaw_range("left"), -reach.yaw_range("right")[::-1])
    with pytest.raises(ValueError, match=r"arm 'middle'; expected one of \['right', 'left'\]"):
        reach.y_bounds(-0.2, "middle")


@pytest.mark.parametrize("xy", [(-0.27, -0.05), (-0.25, -0.22), (-0.20, -0.12), (-0.18, -0.02)])
def test_left_ik_reaches_the_left_map_with_the_right_arms_angles(both, xy):
    """Where the left map says reachable, the left arm's IK puts its sponge flat there, with the angles
    the right arm takes at the mirrored point (the arms are mirror images at equal angles)."""
    z = both.scenario.table.xyz[2]
    p = np.array([*xy, z])
    assert reach.reachable(p[None], z, "left")[0]
    plant = both.plant
    context = plant.CreateDefaultContext()
    q_left = sponge_ik(plant, context, sponge_face_frame(both, "left"), both.robot.arms["left"].joints, p, side="left")
    q_right = sponge_ik(plant, context, sponge_face_frame(both, "right"), both.robot.arm_joints, mirror_points(p))
    np.testing.assert_allclose(q_left, q_right, atol=2e-3)
    for joint, q in zip(both.robot.arms["left"].joints, q_left):
        joint.set_angle(context, q)
    np.testing.assert_allclose(sponge_face_frame(both, "left").CalcPoseInWorld(context).translation(), p, atol=2e-4)
