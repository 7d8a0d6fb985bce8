"""The bounded composite reward on any Gymnasium environment of sculpt.

:class:`CompositeRewardWrapper` adds the frozen user reward ``r_v(s, a)``
where sculpt's model pays rewards: when the controller succeeds, as the
task reward is paid. The task reward stays in ``info["task_reward"]`` and
the added part is ``info["user_reward"]``. On the paper world the optimum
of the frozen composite reward is then exactly sculpt's converged greedy
policy.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import VectorWrapper

from ._sculpt import CompositeReward


def _check(composite: Any) -> CompositeReward:
    if not isinstance(composite, CompositeReward):
        raise TypeError(
            f"composite must be a sculpt.CompositeReward, not {type(composite).__name__}"
        )
    return composite


class CompositeRewardWrapper(gym.Wrapper):
    """Adds ``r_v(s, a)`` of ``composite`` on every successful step."""

    def __init__(self, env: gym.Env, composite: CompositeReward) -> None:
        super().__init__(env)
        self.composite = _check(composite)
        if len(composite.pairs) != len(env.unwrapped.scenario.pairs):
            raise ValueError("the composite reward was made for another scenario's graph")
        self._state: int | None = None

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._state = int(obs)
        return obs, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        state = self._state
        obs, reward, terminated, truncated, info = self.env.step(action)
        user = 0.0
        if info.get("success"):
            user = self.composite.user_reward_of(state, int(action))
        info["task_reward"] = reward
        info["user_reward"] = user
        self._state = int(obs)
        return obs, reward + user, terminated, truncated, info


class CompositeRewardVectorWrapper(VectorWrapper):
    """The vector twin, for :class:`sculpt.SculptVectorEnv`."""

    def __init__(self, env: gym.vector.VectorEnv, composite: CompositeReward) -> None:
        super().__init__(env)
        self.composite = _check(composite)
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._obs = np.asarray(obs, dtype=np.int64)
        return obs, info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self._obs is None:
            raise RuntimeError("call reset() before step()")
        states = self._obs
        obs, reward, terminated, truncated, info = self.env.step(actions)
        success = np.asarray(info["success"], dtype=bool)
        user = np.zeros_like(reward)
        if success.any():
            a = np.asarray(actions, dtype=np.int64)
            user[success] = self.composite.user_rewards(states[success], a[success])
        info["task_reward"] = reward
        info["user_reward"] = user
        self._obs = np.asarray(obs, dtype=np.int64)
        return obs, reward + user, terminated, truncated, info
