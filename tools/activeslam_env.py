"""Gymnasium environments over activeslam's C++ simulator (build/python/activeslam_py).

ActiveSlamEnv: one robot; actions are the (v, omega) pairs of a named table (`actions`:
"paper", the paper's ten, or "wait", those and stop and turn in place), held 0.2 s; the
observation is what the deployed policy sees (lidar sectors in [0, 1], stacked frames, goal
distance and bearing), built by the same C++ code. `world=""` draws a random world per
episode from the reset seed; `random_world` and `reward_params` (the keys of
activeslam_py.VecEnv's, e.g. people_min, collision_penalty) change that world's distribution
and the reward's terms, as train_dqn.py's make_envs sets them. Episode seeds stay below 2^61:
validation (2^61 +) and the test worlds (2^62 +) are never trained on.
"""
from __future__ import annotations

import os
import sys

import gymnasium as gym
import numpy as np

_BUILD = os.environ.get("ACTIVESLAM_BUILD_DIR",
                        os.path.join(os.path.dirname(__file__), "..", "build"))
sys.path.insert(0, os.path.join(_BUILD, "python"))
import activeslam_py  # noqa: E402  (the binding lives in the build folder)


class ActiveSlamEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, world: str = "", reward: str = "goal", sectors: int = 24,
                 stack: int = 3, with_goal: bool = True, motion_compensated: bool = False,
                 sensor: str = "lidar", actions: str = "paper", frame_offsets: list[int] | None = None,
                 clip_range_m: float | None = None, random_world: dict | None = None,
                 reward_params: dict | None = None):
        extra = {} if clip_range_m is None else {"clip_range_m": clip_range_m}
        common = dict(world=world, reward=reward, sectors=sectors, stack=stack, with_goal=with_goal,
                      motion_compensated=motion_compensated, sensor=sensor,
                      frame_offsets=frame_offsets or [], actions=actions, **extra)
        # The one-robot binding takes neither dict: a vector of one does, its next world seed
        # queued by reset(). Its auto-reset after an episode builds one world that is not used.
        self._vec = None
        if random_world or reward_params:
            self._vec = activeslam_py.VecEnv(1, random_world=random_world or {},
                                             reward_params=reward_params or {}, **common)
            self._env = self._vec
        else:
            self._env = activeslam_py.Env(**common)
        n = self._env.observation_size if self._vec is None else len(self._vec.reset()[0])
        low = np.zeros(n, dtype=np.float32)
        high = np.ones(n, dtype=np.float32)
        if with_goal:
            low[-1] = -1.0  # the goal's bearing / pi
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self.action_space = gym.spaces.Discrete(self._env.num_actions)
        self.actions = self._env.actions  # [(v_mps, omega_radps), ...], index = action
        self._need_reset = True

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        # The C++ side is seeded from here: the same seed gives the same episode.
        episode_seed = int(self.np_random.integers(0, 2**61))
        self._need_reset = False
        if self._vec is not None:
            self._vec.queue_seeds([episode_seed])
            return np.asarray(self._vec.reset()[0], dtype=np.float32), {}
        return np.asarray(self._env.reset(episode_seed), dtype=np.float32), {}

    def step(self, action):
        if self._need_reset:
            raise RuntimeError("call reset() before step()")
        if self._vec is not None:
            o, r, te, tr, out = self._vec.step([int(action)])
            obs, reward, terminated, truncated, outcome = o[0], r[0], te[0], tr[0], out[0]
            if terminated or truncated:
                obs = self._vec.final_observation(0)
        else:
            obs, reward, terminated, truncated, outcome = self._env.step(int(action))
        self._need_reset = terminated or truncated
        return (np.asarray(obs, dtype=np.float32), float(reward), bool(terminated),
                bool(truncated), {"outcome": outcome})
