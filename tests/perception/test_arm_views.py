"""An arm's view of the both-arm station's eye image: the right half as the default head sees it, the left
half mirrored to where the default head sees the right, the other half painted over."""

import cv2
import numpy as np
import pytest

from icub_drake.config import load_scenario
from icub_drake.perception.canonical_view import CanonicalView
from icub_drake.robot.eye_camera import eye_pose, project


def _pixels(scenario, xy):
    X = eye_pose(scenario)
    p_W = np.column_stack([xy, np.full(len(xy), scenario.table.xyz[2])])
    c = scenario.camera
    return project((p_W - X[:3, 3]) @ X[:3, :3], c.fx, c.fy, c.cx, c.cy, c.k1, c.k2)


@pytest.fixture(scope="module")
def scenes():
    return load_scenario("both_arms"), load_scenario("default")


@pytest.mark.parametrize("side, sign", [("right", 1.0), ("left", -1.0)])
def test_a_point_of_the_arms_half_lands_where_the_default_head_sees_its_right_side_twin(scenes, side, sign):
    both, default = scenes
    view = CanonicalView.of(both, side=side)
    xy = np.array([[-0.27, 0.05], [-0.23, 0.14], [-0.19, 0.24], [-0.17, 0.08]])
    ref = _pixels(default, xy)
    real = _pixels(both, xy * [1.0, sign])
    for (u, v), (ur, vr) in zip(ref, real):
        i, j = int(round(v)), int(round(u))
        # The map at the reference pixel samples the real image where it sees the point (or its mirror).
        assert abs(view.map_x[i, j] - ur) < 1.0 and abs(view.map_y[i, j] - vr) < 1.0, (side, u, v)


def test_dirt_on_the_other_half_is_painted_over_and_dirt_on_the_arms_half_is_kept(scenes):
    both, default = scenes
    image = np.full((240, 320, 3), 200, np.uint8)
    left_dot, right_dot = _pixels(both, np.array([[-0.23, -0.12], [-0.23, 0.12]]))
    cv2.circle(image, tuple(int(round(c)) for c in left_dot), 3, (200, 30, 30), -1)
    red = lambda img: (img[..., 0].astype(int) - img[..., 1] > 100)
    right_view, left_view = (CanonicalView.of(both, side=s)(image) for s in ("right", "left"))
    assert not red(right_view).any()  # the left's dot is not the right arm's to read
    (u, v), = _pixels(default, np.array([[-0.23, 0.12]]))
    assert red(left_view)[int(round(v)), int(round(u))]  # the left's dot, where its right-side twin would be
    assert red(left_view).sum() > 10
    # The painted half takes the kept table's colour.
    assert (right_view[CanonicalView.of(both, side="right").other_half] == 200).all()
    assert not red(CanonicalView.of(both, side="right")(cv2.circle(image.copy(), tuple(int(round(c)) for c in right_dot),
                                                                     3, (200, 30, 30), -1))).sum() == 0


def test_an_arms_view_is_never_the_identity_and_a_bad_side_is_named(scenes):
    _, default = scenes
    assert not CanonicalView.of(default, side="right").identity  # the other half is painted even at home
    with pytest.raises(ValueError, match=r"side = 'middle'; expected None \(the whole view\), 'right' or 'left'"):
        CanonicalView.of(default, side="middle")
