"""One robosuite `Wipe` episode with a scripted policy, timed; prints one JSON line. Run by
`bench_vs_robosuite.py` with the Python of an environment where robosuite is installed (never this
project's: robosuite is not one of its dependencies), e.g.

    python3.11 -m venv /tmp/rs && /tmp/rs/bin/pip install robosuite==1.5.2 mujoco==3.3.7
    /tmp/rs/bin/python benchmarks/robosuite_wipe_episode.py --seed 0 --steps 720

The scene is robosuite's default Wipe: a Panda with its wiping tool, the default OSC_POSE controller at
20 Hz, MuJoCo at 2 ms steps, no renderer and no camera. The policy keeps the tool pressed and moving: it
aims the end effector along a figure-eight over the dirt's region of the table, 1 cm below the top (so the
controller presses the tool onto it), orientation held. When the episode ends early (every marker wiped, a
joint limit, the arm touching the table) the environment is reset and the count goes on, so every run
simulates `--steps` control steps. Wall time excludes `suite.make`; it includes the resets.
Standard library, numpy and robosuite only.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np


def policy(obs: dict, t: float, table_top: np.ndarray, action_dim: int) -> np.ndarray:
    """OSC_POSE delta action (6 or 7,) towards a figure-eight 1 cm into the table, orientation held."""
    target = table_top + np.array([0.10 * np.sin(2 * np.pi * t / 6.0), 0.18 * np.sin(2 * np.pi * t / 12.0), -0.01])
    action = np.zeros(action_dim)
    # The controller scales an action of 1 to 5 cm: 20 per metre saturates at 5 cm of error.
    action[:3] = np.clip(20.0 * (target - obs["robot0_eef_pos"]), -1.0, 1.0)
    return action


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--steps", type=int, default=720, help="control steps at 20 Hz (default 720: 36 s)")
    args = ap.parse_args(argv)
    import mujoco
    import robosuite

    # hard_reset=False: a reset puts the markers back instead of rebuilding the MuJoCo model.
    env = robosuite.make("Wipe", robots="Panda", has_renderer=False, has_offscreen_renderer=False,
                         use_camera_obs=False, control_freq=20, horizon=args.steps, seed=args.seed, hard_reset=False)
    low, _ = env.action_spec
    table_top = np.array(env.table_offset, dtype=float)
    start = time.perf_counter()
    obs, t, wiped, ends = env.reset(), 0.0, 0, []
    for step in range(args.steps):
        obs, _, done, _ = env.step(policy(obs, t, table_top, low.shape[0]))
        t += 1.0 / env.control_freq
        if done and step < args.steps - 1:
            wiped += len(env.wiped_markers)
            ends.append("every marker wiped" if env._check_success() else
                        "arm on the table" if env.check_contact(env.robots[0].robot_model) else
                        "joint limit" if env.robots[0].check_q_limits() else "other")
            obs = env.reset()
    wall = time.perf_counter() - start
    wiped += len(env.wiped_markers)
    print(json.dumps({"simulated_s": args.steps / env.control_freq, "wall_s": wall,
                      "physics_dt_s": float(env.sim.model.opt.timestep), "early_ends": ends, "markers_wiped": wiped,
                      "markers": env.num_markers,
                      "robosuite": robosuite.__version__, "mujoco": mujoco.__version__}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
