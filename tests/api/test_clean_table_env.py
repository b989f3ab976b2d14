"""`CleanTableEnv`: gymnasium's own checker, a random-action rollout and the CNN as a policy; `gymnasium.make`,
and the flat action Stable-Baselines3 checks and trains on."""

import subprocess
import sys

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import icub_drake
from icub_drake.clean_table_env import CleanTableEnv, FlatAction, cnn_policy
from icub_drake.robot.pass_plan import PassTiming

SHORT = PassTiming(look=0.2, approach=1.5, descend=0.6, lift=0.4, ret=1.0, max_path=2.0)
SCRIBBLE = {"task": "wipe", "scribble": {"strokes": [[[-0.23, 0.11], [-0.22, 0.13], [-0.21, 0.15]]], "width": 0.006}}


@pytest.fixture(scope="module")
def env():
    env = icub_drake.CleanTableEnv(task="wipe", max_passes=2, timing=SHORT)
    yield env
    env.close()


def test_it_passes_gymnasiums_env_checker(env):
    check_env(env, skip_render_check=True)


def test_a_random_action_rollout_ends_within_the_pass_limit(env):
    env.action_space.seed(0)
    image, info = env.reset(seed=1)
    assert env.observation_space.contains(image) and info["task_true"] == "wipe"
    total, steps, done = 0.0, 0, False
    while not done:
        image, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total, steps, done = total + reward, steps + 1, terminated or truncated
        assert env.observation_space.contains(image) and -1e-9 <= info["cleaned"] <= 1.0
    assert steps <= 2 and total == pytest.approx(info["cleaned"])
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(env.action_space.sample())


def test_the_cnn_as_a_policy_wipes_a_scribble_and_the_reward_is_the_gain(env):
    policy = cnn_policy()
    image, _ = env.reset(options={"dirt": SCRIBBLE})
    image, reward, terminated, truncated, info = env.step(policy(image))
    assert info["task_predicted"] == "wipe" and reward == pytest.approx(info["cleaned"]) and reward > 0.5


def test_a_reset_seed_draws_the_dirt_as_simulate_does():
    from icub_drake.dirt.sampling import sample_dirt

    env = icub_drake.CleanTableEnv(task="sweep", timing=SHORT)
    env.reset(seed=7)
    expected = sample_dirt(np.random.default_rng(7), "sweep").lentils
    assert np.array_equal(env._episode.spec.lentils, expected)


def test_a_random_appearance_is_drawn_from_the_reset_seed_as_simulate_draws_it():
    from icub_drake.appearance import episode_scene
    from icub_drake.config import load_scenario

    env = icub_drake.CleanTableEnv(task="wipe", timing=SHORT, appearance="texture")
    image, _ = env.reset(seed=0, options={"dirt": SCRIBBLE})
    assert env.scenario == episode_scene(load_scenario("default"), "texture", 0)
    assert env.scenario.appearance.table_texture == "wood"  # seed 0's draw
    plain, _ = icub_drake.CleanTableEnv(task="wipe", timing=SHORT).reset(seed=0, options={"dirt": SCRIBBLE})
    assert np.abs(image.astype(float) - plain).mean() > 10  # the wood is what the eye sees
    assert not env._clean(image)  # and its clean check still sees the ink on it


@pytest.mark.parametrize("action, message", [
    ({"task": 2, "frames": np.zeros((3, 3))}, r"action\['task'\] = 2"),
    ({"task": 0, "frames": np.zeros((2, 3))}, r"action\['frames'\] has shape \(2, 3\)"),
    ({"task": 0}, "expected a dict with 'task'"),
])
def test_a_malformed_action_is_refused(env, action, message):
    env.reset(options={"dirt": SCRIBBLE})
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="task = 'mop'"):
        icub_drake.CleanTableEnv(task="mop")
    with pytest.raises(ValueError, match="max_passes = 0"):
        icub_drake.CleanTableEnv(max_passes=0)
    with pytest.raises(ValueError, match="marble"):
        icub_drake.CleanTableEnv(appearance="marble")


def test_the_cnn_policy_of_an_env_reads_its_image_from_the_default_head_whatever_the_reset_drew():
    from icub_drake.config import load_scenario
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator

    env = icub_drake.CleanTableEnv(task="wipe", timing=SHORT, appearance="pose")
    image, _ = env.reset(seed=0, options={"dirt": SCRIBBLE})
    assert env.scenario.camera.eyes_tilt_deg != load_scenario().camera.eyes_tilt_deg
    network = load_estimator(icub_drake.config.DEFAULT_CHECKPOINT)
    _, expected = network(CanonicalView.of(env.scenario)(image))
    _, as_it_is = network(image)
    action = cnn_policy(env=env)(image)
    assert np.allclose(action["frames"], expected) and not np.allclose(action["frames"], as_it_is)


# --- gymnasium.make and the flat action -------------------------------------------------------------------------

def test_importing_icub_drake_registers_the_env_and_loads_neither_drake_nor_torch():
    code = ("import sys, gymnasium, icub_drake\n"
            "spec = gymnasium.spec(icub_drake.ENV_ID)\n"
            "print(spec.entry_point, spec.max_episode_steps)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('pydrake', 'torch')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["icub_drake.clean_table_env:CleanTableEnv 3", "[]"], out.stdout


def test_gymnasium_make_gives_the_env_with_a_time_limit_at_its_own_pass_limit():
    env = gymnasium.make("icub_drake/CleanTable-v0", task="wipe", timing=SHORT)
    assert isinstance(env.unwrapped, CleanTableEnv) and env.unwrapped.task == "wipe"
    assert env.spec.max_episode_steps == env.unwrapped.max_passes == 3
    assert isinstance(env, gymnasium.wrappers.TimeLimit)  # make's outermost wrapper: the registered limit


def test_the_cnn_policy_follows_the_scene_of_an_env_made_by_gymnasium():
    from icub_drake.perception.canonical_view import CanonicalView
    from icub_drake.perception.estimator import load_estimator

    env = gymnasium.make("icub_drake/CleanTable-v0", task="wipe", timing=SHORT, appearance="pose")
    image, _ = env.reset(seed=0, options={"dirt": SCRIBBLE})
    _, expected = load_estimator(icub_drake.config.DEFAULT_CHECKPOINT)(CanonicalView.of(env.unwrapped.scenario)(image))
    assert np.allclose(cnn_policy(env=env)(image)["frames"], expected)


def test_the_flat_action_maps_onto_the_dict_action_and_back(env):
    flat = FlatAction(env)
    assert flat.action_space == gymnasium.spaces.Box(-1.0, 1.0, (10,), np.float32)
    low, high = env.action_space["frames"].low, env.action_space["frames"].high
    action = flat.action(np.r_[0.3, -np.ones(3), np.zeros(3), np.ones(3)])
    assert action["task"] == 1 and np.allclose(action["frames"], [low[0], (low[1] + high[1]) / 2, high[2]])
    assert flat.action(-np.ones(10))["task"] == 0
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = {"task": int(rng.integers(2)), "frames": rng.uniform(low, high)}
        back = flat.action(flat.flat(a))
        assert back["task"] == a["task"] and np.allclose(back["frames"], a["frames"], atol=1e-5)
    with pytest.raises(ValueError, match=r"action has shape \(9,\) or non-finite values; expected 10"):
        flat.action(np.zeros(9))


@pytest.fixture(scope="module")
def flat_env():
    env = FlatAction(gymnasium.make("icub_drake/CleanTable-v0", task="wipe", max_passes=2, max_episode_steps=2,
                                    timing=SHORT))
    yield env
    env.close()


def test_the_flat_env_made_by_gymnasium_steps_a_pass(flat_env):
    image, info = flat_env.reset(seed=2)
    image, reward, terminated, truncated, info = flat_env.step(flat_env.action_space.sample())
    assert flat_env.observation_space.contains(image) and info["pass"] == 1 and -1e-9 <= reward <= 1.0


@pytest.mark.slow
def test_the_flat_env_passes_stable_baselines3s_env_checker(flat_env):
    import warnings

    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # SB3 warns where it could not train (a Dict action, say)
        sb3_check_env(flat_env)  # resets and 11 steps of real passes (~40 s)


@pytest.mark.slow
def test_ppo_trains_on_the_flat_env_for_a_hundred_passes(flat_env):
    import torch
    from stable_baselines3 import PPO

    # Each step is a simulated pass (~5 s of wall time here): a hundred keep the slow suite within CI's time.
    model = PPO("CnnPolicy", flat_env, n_steps=50, batch_size=25, n_epochs=2, seed=0, device="cpu")
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=100)
    assert model.num_timesteps >= 100
    assert any(not torch.equal(a, b) for a, b in zip(before, model.policy.parameters()))  # it updated
    image, _ = flat_env.reset(seed=9)
    action, _ = model.predict(image, deterministic=True)
    assert flat_env.action_space.contains(action)
