"""sculpt for Stable-Baselines3: a ``VecEnv`` whose environments are stepped
in Rust, in one call (rayon, the GIL released), with the frozen composite
reward added there.

:class:`SculptVecEnv` follows SB3's ``VecEnv`` API: ``reset()`` returns the
observations (``(N,)`` int64; SB3 one-hot encodes ``Discrete``), ``step``
resets an environment whose episode ended in the same call and keeps the
last observation in ``infos[i]["terminal_observation"]``, a truncation is
``infos[i]["TimeLimit.truncated"]``, ``seed(s)`` seeds environment ``i``
with ``s + i`` at the next ``reset()``, and ``env_method("action_masks")``
(a list of ``(k,)`` bool arrays) and ``action_masks()`` (``(N, k)``) give
the masks sb3-contrib's ``MaskablePPO`` reads. It steps exactly as
``DummyVecEnv`` of :class:`sculpt.SculptEnv` in ``TimeLimit`` with the same
seeds (tested), only faster.

Importing this module needs ``stable-baselines3`` (``pip install
stable-baselines3``, or ``sb3-contrib`` for ``MaskablePPO``); ``import
sculpt`` does not.

Example::

    from sb3_contrib import MaskablePPO
    from stable_baselines3.common.vec_env import VecMonitor
    import sculpt
    from sculpt.sb3 import SculptVecEnv

    paper = sculpt.Scenario.bundled("paper")
    reward = sculpt.CompositeReward(paper, advice=[("start", "west-office")], gamma=0.99)
    venv = VecMonitor(SculptVecEnv(8, paper, composite=reward, gamma=0.99, seed=0))
    model = MaskablePPO("MlpPolicy", venv, gamma=0.99, seed=0).learn(20_000)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices
except ImportError as e:  # pragma: no cover - exercised without SB3 only
    raise ImportError(
        "sculpt.sb3 needs Stable-Baselines3: python3 -m pip install stable-baselines3 "
        "(or sb3-contrib, for MaskablePPO)"
    ) from e

from . import _sculpt
from ._sculpt import CompositeReward, Scenario
from .envs import MAX_EPISODE_STEPS, _scenario, _seeds
from .wrappers import _check, _for_agent

__all__ = ["SculptVecEnv"]


class SculptVecEnv(VecEnv):
    """``num_envs`` robots of one scenario as an SB3 ``VecEnv``.

    ``composite`` (a :class:`sculpt.CompositeReward`) adds its ``r_v`` on
    every successful step, in Rust; ``gamma``, the discount of the agent
    that learns from it, is then required and checked as
    :class:`sculpt.wrappers.CompositeRewardWrapper` checks it (a discount
    whose optimal policy loops is refused unless ``allow_loops=True``).
    Episodes are truncated after ``max_episode_steps``. Wrap it in SB3's
    ``VecMonitor`` for episode statistics.
    """

    def __init__(
        self,
        num_envs: int,
        scenario: Scenario | str = "paper",
        *,
        composite: CompositeReward | None = None,
        gamma: float | None = None,
        allow_loops: bool = False,
        max_episode_steps: int = MAX_EPISODE_STEPS,
        seed: int | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        self.scenario = _scenario(scenario)
        self.via_points: list[str] = self.scenario.via_points
        self.guarantee: dict[str, Any] | None = None
        user = None
        if composite is not None:
            _check(composite)
            if len(composite.pairs) != len(self.scenario.pairs):
                raise ValueError("the composite reward was made for another scenario's graph")
            if gamma is None:
                raise TypeError(
                    "gamma (the agent's discount) is required with a composite reward: "
                    "the bounds hold at the discount the reward was built at"
                )
            self.guarantee = _for_agent(composite, gamma, allow_loops)
            user = [float(x) for x in composite.user_reward]
        self.composite = composite
        self.gamma = None if gamma is None else float(gamma)
        base = self.scenario.seed if seed is None else seed
        self._core = _sculpt.VecEnvCore(
            self.scenario, max_episode_steps, _seeds(base, num_envs), True, user
        )
        self.render_mode = None
        super().__init__(
            num_envs,
            spaces.Discrete(self._core.states),
            spaces.Discrete(self._core.width),
        )
        self._obs = np.zeros(num_envs, dtype=np.int64)
        self._reward = np.zeros(num_envs, dtype=np.float64)
        self._terminated = np.zeros(num_envs, dtype=np.bool_)
        self._truncated = np.zeros(num_envs, dtype=np.bool_)
        self._invalid = np.zeros(num_envs, dtype=np.bool_)
        self._success = np.zeros(num_envs, dtype=np.bool_)
        self._terminal = np.zeros(num_envs, dtype=np.int64)
        self._masks = np.zeros((num_envs, self._core.width), dtype=np.int8)
        self._actions: np.ndarray | None = None

    # The masks MaskablePPO reads.
    def action_masks(self) -> np.ndarray:
        """Which actions exist where each robot is: ``(num_envs, k)`` bool."""
        self._core.masks_into(self._masks)
        return self._masks.astype(bool)

    # SB3's VecEnv API.
    def reset(self) -> np.ndarray:
        seeds = None
        if any(s is not None for s in self._seeds):
            if any(s is None for s in self._seeds):
                raise ValueError("seed() seeds every environment or none")
            seeds = [int(s) for s in self._seeds]
        self._core.reset(self._obs, seeds)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return self._obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        a = np.asarray(actions)
        if a.shape == ():
            a = a.reshape(1)
        if a.shape != (self.num_envs,):
            raise ValueError(
                f"actions must have shape ({self.num_envs},), one per environment, got {a.shape}"
            )
        if not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"actions must be integers, got dtype {a.dtype}")
        self._actions = np.ascontiguousarray(a, dtype=np.int64)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        if self._actions is None:
            raise RuntimeError("call step_async() before step_wait()")
        self._core.step(
            self._actions,
            self._obs,
            self._reward,
            self._terminated,
            self._truncated,
            self._invalid,
            self._success,
            self._terminal,
        )
        self._actions = None
        dones = self._terminated | self._truncated
        infos: list[dict[str, Any]] = []
        for i in range(self.num_envs):
            info: dict[str, Any] = {
                "success": bool(self._success[i]),
                "invalid_action": bool(self._invalid[i]),
                "TimeLimit.truncated": bool(self._truncated[i] and not self._terminated[i]),
            }
            if dones[i]:
                info["terminal_observation"] = np.int64(self._terminal[i])
            infos.append(info)
        return self._obs.copy(), self._reward.astype(np.float32), dones, infos

    def close(self) -> None:
        pass

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [_sculpt.render_rgb(self.scenario, int(s), [int(s)]) for s in self._obs]

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        return list(self._get_indices(indices))

    def has_attr(self, attr_name: str) -> bool:
        return hasattr(self, attr_name)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        value = getattr(self, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        if list(self._indices(None)) != self._indices(indices):
            raise ValueError(
                "SculptVecEnv's environments share their attributes: set them on all at once"
            )
        setattr(self, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        idx = self._indices(indices)
        if method_name == "action_masks":
            masks = self.action_masks()
            return [masks[i] for i in idx]
        raise AttributeError(
            f"SculptVecEnv has no per-environment method {method_name!r} (it has action_masks)"
        )

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._indices(indices)]
