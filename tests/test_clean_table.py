"""CleanTableCheck on the eye's renders: a clean table, one lentil, ink at the visible threshold, the bin."""

import numpy as np
import pytest

from icub_drake.clean_table import MIN_PIXELS, CleanTableCheck
from icub_drake.dirt.sampling import sample_dirt
from icub_drake.dirt.spec import DirtSpec, Scribble


@pytest.fixture(scope="module")
def view():
    from icub_drake.eye_view import EyeView

    return EyeView()


@pytest.fixture(scope="module")
def check(view):
    return CleanTableCheck(view.scenario)


def test_a_clean_table_is_clean_and_one_lentil_anywhere_in_reach_is_not(view, check):
    assert check(view.render(None)) and check.dirt_pixels(view.render(None)) == 0
    for xy in ((-0.28, 0.03), (-0.28, 0.26), (-0.16, 0.03), (-0.16, 0.26), (-0.155, 0.2)):
        image = view.render(DirtSpec("sweep", lentils=np.array([xy])))
        assert not check(image) and check.dirt_pixels(image) >= MIN_PIXELS + 1, xy


def test_faint_ink_still_counts_and_fainter_traces_do_not(view, check):
    # Far fainter than systems.remaining_dirt.INK_VISIBLE = 0.2, so that the last passes wipe faint traces.
    strokes = sample_dirt(np.random.default_rng(3), "wipe").scribble
    for amount, clean in ((0.015, True), (0.02, False), (0.05, False), (0.2, False), (1.0, False)):
        spec = DirtSpec("wipe", scribble=Scribble(strokes.strokes, strokes.width, amount))
        assert check(view.render(spec)) == clean, amount


def test_lentils_in_the_bin_do_not_count(view, check):
    from icub_drake.dirt.partial import bin_positions

    binned = bin_positions(np.full(20, 0.12), np.random.default_rng(0))
    spec = DirtSpec("sweep", lentils=np.array([[-0.22, 0.1]]), binned=binned)
    lone = check.dirt_pixels(view.render(DirtSpec("sweep", lentils=np.array([[-0.22, 0.1]]))))
    assert check.dirt_pixels(view.render(spec)) == lone


def test_an_image_of_the_wrong_shape_is_refused(check):
    with pytest.raises(ValueError, match=r"image has shape \(10, 10, 3\)"):
        check(np.zeros((10, 10, 3), np.uint8))


@pytest.mark.parametrize("families", [("texture",), ("light",), ("texture", "light", "distractors", "pose")])
def test_on_a_textured_or_coloured_table_a_clean_top_is_clean_and_one_lentil_is_not(scenario, families):
    from icub_drake.appearance import randomize
    from icub_drake.eye_view import EyeView

    for seed in (0, 3):
        scene = randomize(scenario, np.random.default_rng(seed), families)
        check, view = CleanTableCheck(scene), EyeView(scene, lentil_pool=1)
        assert check.reference is not None
        assert check(view.render(None)), f"seed {seed}: a clean {scene.appearance.table_texture or 'plain'} table"
        one = DirtSpec("sweep", lentils=np.array([[-0.22, 0.15]]))
        assert not check(view.render(one)), f"seed {seed}: one lentil"


def test_each_arm_sees_its_half_up_to_the_cut_and_nothing_of_the_other_half():
    """A both-arm table: clean for both arms, plain and drawn; a stump of a stroke across the middle that
    ends 8 mm past the cut is seen by that arm's check alone (ink inside |y| < 0.02 counts for an arm)."""
    from icub_drake.appearance import episode_scene
    from icub_drake.clean_table import ArmCleanCheck
    from icub_drake.config import load_scenario
    from icub_drake.eye_view import EyeView

    both = load_scenario("both_arms")
    for scene in (both, episode_scene(both, "random", 2)):
        clean = EyeView(scene, lentil_pool=0).render(None)
        assert all(ArmCleanCheck(scene, side)(clean) for side in ("right", "left"))
    view, checks = EyeView(both, lentil_pool=0), {side: ArmCleanCheck(both, side) for side in ("right", "left")}
    for side, sign in (("right", 1.0), ("left", -1.0)):
        stump = view.render(DirtSpec("wipe", scribble=Scribble([np.array([[-0.23, -0.06 * sign], [-0.23, 0.008 * sign]])], 0.006)))
        other = "left" if side == "right" else "right"
        assert checks[side].dirt_pixels(stump) >= MIN_PIXELS + 1, side  # the 8 mm past the cut are this arm's
        assert checks[other].dirt_pixels(stump) >= MIN_PIXELS + 1  # the rest of the stroke is the other's
        short = view.render(DirtSpec("wipe", scribble=Scribble([np.array([[-0.23, -0.06 * sign], [-0.23, -0.015 * sign]])], 0.006)))
        assert checks[side](short), side  # ends 15 mm before the cut: nothing on this arm's half
