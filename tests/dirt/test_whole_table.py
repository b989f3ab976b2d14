"""Whole-table dirt: the placements' shares, the workspace, the split between the arms, the mirror."""

import numpy as np
import pytest

from icub_drake.dirt.spec import DirtSpec, Scribble, check_in_workspace, dirt_from_dict
from icub_drake.dirt.whole_table import (
    MAX_LENTILS,
    PLACEMENT_SHARES,
    PLACEMENTS,
    SIDE_WORKSPACES,
    WHOLE_TABLE,
    arm_half,
    arm_placements,
    mirror_spec,
    sample_arm_table,
    sample_whole_table,
    split,
    to_root,
)


def _length(strokes):
    return sum(float(np.linalg.norm(np.diff(s, axis=0), axis=1).sum()) for s in strokes)


@pytest.mark.parametrize("task", ["wipe", "sweep"])
def test_the_sampler_draws_every_placement_inside_the_whole_table(task):
    drawn = [sample_whole_table(np.random.default_rng(seed), task) for seed in range(300)]
    names = [spec.meta["placement"] for spec in drawn]
    share = {name: names.count(name) / len(names) for name in PLACEMENTS}
    assert share["both"] >= 0.28 and share["middle"] >= 0.28 and min(share.values()) >= 0.1, share
    for spec in drawn:
        check_in_workspace(spec, WHOLE_TABLE)
        assert task == "wipe" or len(spec.lentils) <= MAX_LENTILS
        dirt_from_dict(spec.to_dict(), WHOLE_TABLE)  # a user's spec of it is accepted as it is
        where = spec.meta["placement"]
        if where in ("right", "left"):
            assert SIDE_WORKSPACES[where].contains(spec.points()).all()
        if where == "both":
            y = spec.points()[:, 1]
            assert (y > 0).any() and (y < 0).any()
        if where == "middle":
            assert SIDE_WORKSPACES["middle"].contains(spec.points()).all()
    middle = [spec for spec in drawn if spec.meta["placement"] == "middle"]
    crossing = [spec for spec in middle if (spec.points()[:, 1] > 0).any() and (spec.points()[:, 1] < 0).any()]
    assert len(crossing) >= 0.3 * len(middle)  # the middle's dirt lies across it, for both arms to meet
    assert WHOLE_TABLE.y == (-0.25, 0.25)
    area = lambda w: (w.x[1] - w.x[0]) * (w.y[1] - w.y[0])
    assert area(WHOLE_TABLE) / area(SIDE_WORKSPACES["right"]) >= 2.2


def test_a_stroke_across_the_middle_is_cut_at_the_crossing():
    stroke = np.array([[-0.22, -0.10], [-0.22, -0.02], [-0.24, 0.04], [-0.24, 0.10]])
    spec = DirtSpec("wipe", scribble=Scribble((stroke,), 0.006))
    halves = split(spec)
    right, left = halves["right"].scribble.strokes, halves["left"].scribble.strokes
    assert _length(right) + _length(left) == pytest.approx(_length(spec.scribble.strokes), abs=1e-12)
    assert all((s[:, 1] >= -1e-12).all() for s in right) and all((s[:, 1] <= 1e-12).all() for s in left)
    np.testing.assert_allclose(left[0][-1], [-0.22 - 0.02 * (0.02 / 0.06), 0.0], atol=1e-12)  # the crossing
    np.testing.assert_allclose(right[0][0], left[0][-1])


def test_lentils_go_to_the_side_they_lie_on_and_a_clean_side_is_none():
    lentils = np.array([[-0.22, 0.05], [-0.23, -0.04], [-0.21, 0.12]])
    halves = split(DirtSpec("sweep", lentils=lentils))
    np.testing.assert_array_equal(halves["right"].lentils, lentils[[0, 2]])
    np.testing.assert_array_equal(halves["left"].lentils, lentils[[1]])
    assert split(DirtSpec("sweep", lentils=lentils[[0]]))["left"] is None


def test_mirror_spec_is_its_own_inverse_and_carries_the_left_side_to_the_right():
    spec = sample_whole_table(np.random.default_rng(4), "wipe", "left")
    mirrored = mirror_spec(spec)
    assert SIDE_WORKSPACES["right"].contains(mirrored.points()).all()
    np.testing.assert_array_equal(mirror_spec(mirrored).points(), spec.points())
    assert mirrored.scribble.width == spec.scribble.width


@pytest.mark.parametrize("side", ["right", "left"])
def test_an_arms_table_holds_dirt_on_its_half_in_the_placements_shares(side):
    shares = arm_placements(side)
    assert set(shares) == {side, "middle", "both"} and sum(shares.values()) == pytest.approx(1.0)
    assert shares["middle"] / shares[side] == pytest.approx(PLACEMENT_SHARES["middle"] / PLACEMENT_SHARES[side])
    drawn = [sample_arm_table(np.random.default_rng(seed), "wipe", side) for seed in range(200)]
    names = [spec.meta["placement"] for spec in drawn]
    for name, share in shares.items():
        assert abs(names.count(name) / len(names) - share) < 0.1, (name, names.count(name))
    assert all(split(spec)[side] is not None for spec in drawn)


def test_a_middle_stroke_gives_each_arm_a_stump_cut_at_the_middle_in_its_own_frame():
    stroke = np.array([[-0.22, -0.06], [-0.23, -0.01], [-0.24, 0.02], [-0.235, 0.05]])
    spec = DirtSpec("wipe", scribble=Scribble((stroke,), 0.006))
    for side in ("right", "left"):
        (stump,) = arm_half(spec, side).scribble.strokes
        assert (stump[:, 1] >= 0).all()  # in the arm's frame, as the right arm would see it
        ends = stump[[0, -1], 1]
        assert np.min(np.abs(ends)) < 1e-12  # one end on the middle line
        np.testing.assert_allclose(to_root(arm_half(spec, side), side).points(), split(spec)[side].points())
    (left,) = arm_half(spec, "left").scribble.strokes
    np.testing.assert_allclose(left, split(spec)["left"].scribble.strokes[0] * [1.0, -1.0])
    assert arm_half(DirtSpec("sweep", lentils=np.array([[-0.22, 0.05]])), "left") is None
    with pytest.raises(ValueError, match=r"side = 'centre'; expected one of \['right', 'left'\]"):
        arm_half(spec, "centre")


def test_a_bad_placement_is_named():
    with pytest.raises(ValueError, match=r"placement = 'centre'; expected one of \['right', 'left', 'middle', 'both'\]"):
        sample_whole_table(np.random.default_rng(0), "wipe", "centre")
