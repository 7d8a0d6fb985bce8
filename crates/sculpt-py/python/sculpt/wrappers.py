"""The bounded composite reward on any Gymnasium environment of sculpt.

:class:`CompositeRewardWrapper` adds the frozen user reward ``r_v(s, a)``
where sculpt's model pays rewards: when the controller succeeds, as the
task reward is paid. The task reward stays in ``info["task_reward"]`` and
the added part is ``info["user_reward"]``. On the paper world the optimum
of the frozen composite reward, for an agent at the discount it was built
at, is then exactly sculpt's converged greedy policy.

The bounds that keep the composite reward loop-free are computed at one
discount. Each wrapper therefore takes the discount of the agent that will
learn from it (``gamma=``) and refuses one for which the frozen reward's
optimal policy loops, with a ``ValueError`` that names the safe discounts
and the fix: build the reward at the agent's discount,
``sculpt.CompositeReward(scenario, advice, gamma=agent_gamma)``. A user who
wants the loop (to study it) passes ``allow_loops=True``; the wrapper then
warns with :class:`LoopRiskWarning` and records the check in
``wrapper.guarantee``.
"""

from __future__ import annotations

import warnings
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


class LoopRiskWarning(UserWarning):
    """A composite reward used by an agent whose discount makes it loop
    (``allow_loops=True``)."""


def _for_agent(composite: CompositeReward, gamma: Any, allow_loops: bool) -> dict[str, Any]:
    """The guarantee at the agent's discount, or the refusal."""
    if isinstance(gamma, bool) or not isinstance(gamma, (int, float)):
        raise TypeError(
            "gamma must be the agent's discount, a number in (0, 1) "
            f"(for SB3, the algorithm's gamma), not {gamma!r}"
        )
    g = composite.guarantee(float(gamma))
    if g["loop_free"]:
        return g
    safe = g["safe_discounts"]
    where = (
        f"its safe discounts are [{safe['low']}, {safe['high']}]"
        if safe["low"] is not None
        else "it loops at every discount, its own included"
    )
    looping = ", ".join(g["looping_from"]) or ", ".join(f["state"] for f in g["failing"])
    message = (
        f"the composite reward was built at gamma = {composite.gamma}; an agent at "
        f"gamma = {float(gamma)} is not covered by its bounds: {where}, and the optimal "
        f"policy at {float(gamma)} does not reach the goal loop-free from {looping}. "
        f"Build the reward at the agent's discount: "
        f"sculpt.CompositeReward(scenario, advice, gamma={float(gamma)}); "
        f"or pass allow_loops=True to use it anyway."
    )
    if not allow_loops:
        raise ValueError(message)
    warnings.warn(message, LoopRiskWarning, stacklevel=3)
    return g


class CompositeRewardWrapper(gym.Wrapper):
    """Adds ``r_v(s, a)`` of ``composite`` on every successful step.

    ``gamma`` is the discount of the agent that learns from it (required):
    one for which the frozen reward's optimum loops is refused
    (``ValueError``) unless ``allow_loops=True``. ``wrapper.guarantee`` is
    ``composite.guarantee(gamma)``.
    """

    def __init__(
        self,
        env: gym.Env,
        composite: CompositeReward,
        *,
        gamma: float,
        allow_loops: bool = False,
    ) -> None:
        super().__init__(env)
        self.composite = _check(composite)
        if len(composite.pairs) != len(env.unwrapped.scenario.pairs):
            raise ValueError("the composite reward was made for another scenario's graph")
        self.guarantee = _for_agent(composite, gamma, allow_loops)
        self.gamma = float(gamma)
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
    """The vector twin, for :class:`sculpt.SculptVectorEnv`: the same
    ``gamma`` and ``allow_loops``."""

    def __init__(
        self,
        env: gym.vector.VectorEnv,
        composite: CompositeReward,
        *,
        gamma: float,
        allow_loops: bool = False,
    ) -> None:
        super().__init__(env)
        self.composite = _check(composite)
        if len(composite.pairs) != len(env.unwrapped.scenario.pairs):
            raise ValueError("the composite reward was made for another scenario's graph")
        self.guarantee = _for_agent(composite, gamma, allow_loops)
        self.gamma = float(gamma)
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
