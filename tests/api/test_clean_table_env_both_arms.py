"""`CleanTableEnv` where both arms work (scenario "both_arms"): gymnasium's checks, both arms wiping their halves
in one step, an arm that rests, the whole-table draw, the flat action of both arms, the CNN as both arms'
policy, and the actions it refuses."""

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.utils import env_checker

import icub_drake
from icub_drake.clean_table_env import ARM_REACH, REST, FlatAction, cnn_policy
from icub_drake.learning.mirror import mirror_poses
from icub_drake.robot.pass_plan import PassTiming

SHORT = PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)
# A wipe of the right half (root frame), and the stroke it wipes; the left half's are their mirror images.
FRAMES = np.array([[-0.25, 0.08, 1.2], [-0.22, 0.13, 1.0], [-0.21, 0.19, 1.4]])
STROKE = [[-0.23, 0.11], [-0.22, 0.13], [-0.21, 0.15]]
BOTH_HALVES = {"task": "wipe", "scribble": {"strokes": [STROKE, [[x, -y] for x, y in STROKE]], "width": 0.006}}
RIGHT_HALF = {"task": "wipe", "scribble": {"strokes": [STROKE], "width": 0.006}}


@pytest.fixture(scope="module")
def env():
    env = icub_drake.CleanTableEnv(task="wipe", scenario="both_arms", max_passes=2, timing=SHORT)
    yield env
    env.close()


def resting():
    return {"right": {"task": REST}, "left": {"task": REST}}


def test_its_action_holds_each_arms_task_and_frames_within_that_arms_reach(env):
    assert env.arms == ("right", "left")
    for side in env.arms:
        arm = env.action_space[side]
        assert arm["task"] == spaces.Discrete(3)
        assert np.allclose(arm["frames"].low[:, :2], [ARM_REACH[side].x[0], ARM_REACH[side].y[0]])
        assert np.allclose(arm["frames"].high[:, :2], [ARM_REACH[side].x[1], ARM_REACH[side].y[1]])
    assert env.action_space["right"]["frames"].low[0, 1] == 0.03 and env.action_space["left"]["frames"].high[0, 1] == -0.03


def test_it_passes_gymnasiums_checks_of_its_spaces_resets_and_a_step():
    # check_env's own steps are real passes (two minutes for both arms: the slow test below); here its checks of the
    # spaces and resets, and one step in which both arms rest. Made by gymnasium, so that its spec has the
    # checker compare the seeded resets' images.
    env = gymnasium.make(icub_drake.ENV_ID, task="wipe", scenario="both_arms", timing=SHORT).unwrapped
    assert env.spec is not None and env.arms == ("right", "left")
    env_checker.check_action_space(env.action_space)
    env_checker.check_observation_space(env.observation_space)
    env_checker.check_reset_return_type(env)
    env_checker.check_reset_seed_determinism(env)
    env_checker.check_reset_options(env)
    env_checker.env_reset_passive_checker(env)
    env_checker.env_step_passive_checker(env, resting())
    env.reset(seed=0)
    image, reward, terminated, truncated, info = env.step(resting())
    assert reward == 0.0 and info["skipped"] and all(info["arms"][side]["skipped"] for side in env.arms)


@pytest.mark.slow
def test_it_passes_gymnasiums_env_checker():
    env = icub_drake.CleanTableEnv(task="wipe", scenario="both_arms", max_passes=2, timing=SHORT)
    env_checker.check_env(env, skip_render_check=True)


def test_both_arms_wipe_their_halves_in_one_step_from_frames_in_the_root_frame(env):
    env.reset(options={"dirt": BOTH_HALVES})
    action = {"right": {"task": 0, "frames": FRAMES}, "left": {"task": 0, "frames": mirror_poses(FRAMES)}}
    image, reward, terminated, truncated, info = env.step(action)
    assert reward == pytest.approx(info["cleaned"]) and reward > 0.8
    assert info["arm_contacts"] == 0
    for side in env.arms:
        arm = info["arms"][side]
        assert not arm["skipped"] and not arm["path_clipped"] and arm["cleaned"] > 0.8, (side, arm)
    assert np.allclose(info["arms"]["left"]["frames_predicted"], mirror_poses(FRAMES))  # reported in the root frame


def test_an_arm_that_rests_stays_at_home_and_leaves_its_half(env):
    env.reset(options={"dirt": BOTH_HALVES})
    image, reward, terminated, truncated, info = env.step({"right": {"task": 0, "frames": FRAMES}, "left": {"task": REST}})
    left, right = info["arms"]["left"], info["arms"]["right"]
    assert left["skipped"] and left["cleaned"] == 0.0 and left["max_contact_force_N"] == 0.0
    assert not right["skipped"] and right["cleaned"] > 0.8 and 0.3 < reward < 0.7
    q = env._episode.diagram.GetOutputPort("left_arm.position_measured").Eval(env._simulator.get_context())
    assert np.allclose(q, env._episode.station.arm_home("left"), atol=1e-3)
    assert not terminated  # the left half still shows its ink


def test_a_reset_seed_draws_the_whole_table_as_simulate_does(env):
    from icub_drake.dirt.sampling import episode_dirt

    for seed in (4, 5):
        _, info = env.reset(seed=seed)
        expected = episode_dirt("wipe", None, seed, arms=("right", "left"))
        drawn = env._episode.spec.scribble.strokes
        assert len(drawn) == len(expected.scribble.strokes)
        assert all(np.array_equal(a, b) for a, b in zip(drawn, expected.scribble.strokes))
        assert info["placement"] == expected.meta["placement"]


def test_the_flat_action_of_both_arms_maps_onto_the_dict_action_and_back(env):
    flat = FlatAction(env)
    assert flat.action_space == spaces.Box(-1.0, 1.0, (20,), np.float32)
    a = np.zeros(20)
    a[0], a[10] = -0.5, 0.5  # right: a wipe; left: a rest
    a[11:] = -1.0  # left's frames at their lower bounds
    action = flat.action(a)
    assert action["right"]["task"] == 0 and action["left"]["task"] == REST
    assert np.allclose(action["left"]["frames"], env.action_space["left"]["frames"].low)
    assert np.allclose(action["right"]["frames"][:, 1], np.mean(ARM_REACH["right"].y))
    assert [flat.action(np.full(20, t))["right"]["task"] for t in (-1.0, -0.34, -0.33, 0.33, 0.34, 1.0)] == [0, 0, 1, 1, 2, 2]
    rng = np.random.default_rng(0)
    for _ in range(5):
        given = {side: {"task": int(rng.integers(3)), "frames": env.action_space[side]["frames"].sample()} for side in env.arms}
        back = flat.action(flat.flat(given))
        for side in env.arms:
            assert back[side]["task"] == given[side]["task"]
            assert np.allclose(back[side]["frames"], given[side]["frames"], atol=1e-5)
    assert flat.action(flat.flat(resting()))["left"]["task"] == REST  # a rest's frames may be left out
    with pytest.raises(ValueError, match=r"action has shape \(10,\) or non-finite values; expected 20 .* arms \['right', 'left'\]"):
        flat.action(np.zeros(10))


def test_the_cnn_policy_gives_each_arm_its_reading_of_its_half_and_rests_an_arm_whose_half_is_clean(env):
    from icub_drake.estimators import make_estimator

    policy = cnn_policy(env=env)
    readers, _ = make_estimator("cnn", "wipe", env.scenario, 0, task_per_look=True)  # each in its arm's frame
    image, _ = env.reset(options={"dirt": BOTH_HALVES})
    action = policy(image)
    assert action["right"]["task"] == action["left"]["task"] == 0
    assert np.allclose(action["right"]["frames"], readers["right"](image)[1])
    assert np.allclose(action["left"]["frames"], mirror_poses(readers["left"](image)[1]))
    assert (action["left"]["frames"][:, 1] < 0).all() and (action["right"]["frames"][:, 1] > 0).all()
    image, _ = env.reset(options={"dirt": RIGHT_HALF})
    action = policy(image)
    assert action["right"]["task"] == 0 and action["left"]["task"] == REST


@pytest.mark.slow
def test_the_cnn_policy_wipes_both_halves_in_a_step(env):
    image, _ = env.reset(options={"dirt": BOTH_HALVES})
    image, reward, terminated, truncated, info = env.step(cnn_policy(env=env)(image))
    assert reward > 0.5 and all(info["arms"][side]["cleaned"] > 0.5 for side in env.arms), info["arms"]


@pytest.mark.parametrize("action, message", [
    ({"right": {"task": 0, "frames": FRAMES}}, r"action has keys \['right'\]; expected one action per arm \['right', 'left'\]"),
    ({"task": 0, "frames": FRAMES}, r"action has keys \['frames', 'task'\]; expected one action per arm"),
    ({"right": {"task": 0, "frames": np.zeros((2, 3))}, "left": {"task": REST}}, r"action\['right'\]\['frames'\] has shape \(2, 3\)"),
    ({"right": {"task": 0, "frames": FRAMES}, "left": {"task": 3, "frames": FRAMES}},
     r"action\['left'\]\['task'\] = 3; expected 0 \(wipe\), 1 \(sweep\) or 2 \(rest\)"),
    ({"right": {"task": 1}, "left": {"task": REST}}, r"action\['right'\] = \{'task': 1\} has no 'frames'"),
    ({"right": {"task": 0, "frames": FRAMES}, "left": "wipe"}, r"action\['left'\] = 'wipe'; expected a dict with 'task'"),
    ([FRAMES, FRAMES], r"action = \[array.*; expected a dict with one action per arm"),
])
def test_a_malformed_action_is_refused(env, action, message):
    env.reset(options={"dirt": RIGHT_HALF})
    with pytest.raises(ValueError, match=message):
        env.step(action)
