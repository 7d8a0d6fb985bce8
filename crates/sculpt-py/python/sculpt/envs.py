"""Gymnasium environments over sculpt's seeded simulator.

Observation ``Discrete(n)``: the via-point the robot is at
(``env.unwrapped.via_points`` names them). Action ``Discrete(k)``, ``k`` the
largest out-degree of the graph: action ``i`` runs the ``i``-th controller
applicable where the robot is (``env.unwrapped.actions(obs)`` names their
targets, in the graph's order). ``info["action_mask"]`` (``np.int8``, 1 =
the action exists: Gymnasium's convention, so
``env.action_space.sample(mask=info["action_mask"])`` draws a legal action)
and ``env.unwrapped.action_masks()`` (bool: sb3-contrib's convention) say
which actions exist there.

An action outside the mask (an index with no controller at the robot's
via-point) leaves the robot where it is, pays nothing, costs the step and
sets ``info["invalid_action"]``.

A step executes the controller in sculpt's simulator: it succeeds with the
scenario's ``P`` (then the robot is at the controller's target and is paid
the task reward of the pair), otherwise the robot stays where it was, as in
the paper, and is paid nothing (``info["success"]``). The episode
terminates at a goal; states to avoid pay their negative reward and do not
end it (in sculpt's model goals alone are absorbing). Episodes are
truncated after ``max_episode_steps`` (100 for the registered ids).

Seeding follows Gymnasium's ``np_random``: ``reset(seed=…)`` restarts the
simulator's random stream (the same seed and actions give the same
episode); the first ``reset()`` without a seed, on an environment made
without one, draws fresh entropy, so two unseeded environments do not
replay one another.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import _sculpt
from ._sculpt import Scenario

#: Steps after which the registered environments truncate an episode.
MAX_EPISODE_STEPS = 100

_BUNDLED = ("paper", "adversarial", "turtlebot3", "generated")

#: Seeds drawn from entropy are below this (the simulator takes a u64).
_SEED_RANGE = 2**63


def _scenario(scenario: Scenario | str) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str):
        if scenario in _BUNDLED:
            return Scenario.bundled(scenario)
        return Scenario.load(scenario)
    raise TypeError(
        f"scenario must be a sculpt.Scenario, a bundled name {_BUNDLED} or a path, "
        f"not {type(scenario).__name__}"
    )


class SculptEnv(gym.Env):
    """One robot on a scenario's world (see the module's docs)."""

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}

    def __init__(
        self,
        scenario: Scenario | str = "paper",
        render_mode: str | None = None,
        seed: int | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"not {render_mode!r}"
            )
        self.scenario = _scenario(scenario)
        self.render_mode = render_mode
        self._core = _sculpt.EnvCore(self.scenario, seed)
        # Seeded at construction, or not yet: the first unseeded reset then
        # draws from entropy.
        self._seeded = seed is not None
        self.via_points: list[str] = self.scenario.via_points
        self.observation_space = spaces.Discrete(self._core.states)
        self.action_space = spaces.Discrete(self._core.width)
        self._route: list[int] = []

    # The action layout.
    def actions(self, obs: int) -> list[str]:
        """The target via-points of the actions at ``obs``, in order."""
        return [self.via_points[t] for t in self._core.action_targets(int(obs))]

    def action_masks(self) -> np.ndarray:
        """Which actions exist where the robot is (bool, length ``k``:
        sb3-contrib's ``MaskablePPO`` reads it)."""
        return self._core.action_mask(self._core.state).astype(bool)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            # Gymnasium's np_random was seeded from entropy by super().reset.
            seed = int(self.np_random.integers(_SEED_RANGE))
        if seed is not None:
            self._seeded = True
        state = self._core.reset(seed)
        self._route = [state]
        return int(state), {"action_mask": self._core.action_mask(state)}

    def step(self, action: Any) -> tuple[int, float, bool, bool, dict[str, Any]]:
        try:
            a = int(action)
        except (TypeError, ValueError):
            raise ValueError(f"action must be an integer index, got {action!r}") from None
        if a != action:
            raise ValueError(f"action must be an integer index, got {action!r}")
        state, reward, terminated, success, invalid = self._core.step(a)
        if success:
            self._route.append(state)
        info = {
            "action_mask": self._core.action_mask(state),
            "success": success,
            "invalid_action": invalid,
            "task_reward": reward,
        }
        return int(state), float(reward), bool(terminated), False, info

    def render(self) -> str | np.ndarray | None:
        if self.render_mode == "ansi":
            return _sculpt.render_ansi(self.scenario, self._core.state, self._route)
        if self.render_mode == "rgb_array":
            return _sculpt.render_rgb(self.scenario, self._core.state, self._route)
        return None


def _seeds(seed: int | list[int] | None, n: int) -> list[int]:
    """Gymnasium's vector seeding: an int seeds environment ``i`` with
    ``seed + i``; a list gives one seed per environment."""
    if isinstance(seed, (list, tuple, np.ndarray)):
        seeds = [int(s) for s in seed]
        if len(seeds) != n:
            raise ValueError(f"seed lists one seed per environment: expected {n}, got {len(seeds)}")
    else:
        seeds = [int(seed) + i for i in range(n)]
    for s in seeds:
        if not 0 <= s < 2**64:
            raise ValueError(f"seeds must be integers in [0, 2**64), got {s}")
    return seeds


class SculptVectorEnv(VectorEnv):
    """``num_envs`` robots stepped together in Rust (rayon), in one call.

    Autoreset is ``NEXT_STEP``: the step after an episode ended resets that
    environment (observation: the start, reward 0) instead of acting.
    ``reset(seed=s)`` seeds environment ``i`` with ``s + i`` (or takes a
    list of one seed per environment), so it steps exactly as a single
    environment seeded ``s + i``; the first unseeded reset draws fresh
    entropy. ``infos`` holds ``"action_mask"`` (``(N, k)`` int8),
    ``"invalid_action"`` and ``"success"`` arrays, each with Gymnasium's
    ``"_key"`` mask (every environment reports every key);
    ``action_masks()`` gives the ``(N, k)`` bool masks. ``render_mode``
    ``"ansi"`` or ``"rgb_array"`` renders each robot where it is (a tuple of
    frames; the single environment also draws its route).
    """

    metadata = {
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": ["ansi", "rgb_array"],
        "render_fps": 4,
    }

    def __init__(
        self,
        num_envs: int,
        scenario: Scenario | str = "paper",
        max_episode_steps: int = MAX_EPISODE_STEPS,
        seed: int | None = None,
        render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        if kwargs:
            raise TypeError(f"unexpected arguments: {sorted(kwargs)}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"not {render_mode!r}"
            )
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        self.scenario = _scenario(scenario)
        self.render_mode = render_mode
        base = self.scenario.seed if seed is None else seed
        self._core = _sculpt.VecEnvCore(
            self.scenario, max_episode_steps, _seeds(base, num_envs)
        )
        self._seeded = seed is not None
        self.num_envs = num_envs
        self.via_points: list[str] = self.scenario.via_points
        self.single_observation_space = spaces.Discrete(self._core.states)
        self.single_action_space = spaces.Discrete(self._core.width)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self._obs = np.zeros(num_envs, dtype=np.int64)
        self._reward = np.zeros(num_envs, dtype=np.float64)
        self._terminated = np.zeros(num_envs, dtype=np.bool_)
        self._truncated = np.zeros(num_envs, dtype=np.bool_)
        self._invalid = np.zeros(num_envs, dtype=np.bool_)
        self._success = np.zeros(num_envs, dtype=np.bool_)
        self._terminal = np.zeros(num_envs, dtype=np.int64)
        self._masks = np.zeros((num_envs, self._core.width), dtype=np.int8)
        self._every = np.ones(num_envs, dtype=np.bool_)

    def action_masks(self) -> np.ndarray:
        """Which actions exist where each robot is: ``(num_envs, k)`` bool."""
        self._core.masks_into(self._masks)
        return self._masks.astype(bool)

    def _mask_info(self) -> dict[str, np.ndarray]:
        self._core.masks_into(self._masks)
        return {"action_mask": self._masks.copy(), "_action_mask": self._every.copy()}

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        listed = isinstance(seed, (list, tuple, np.ndarray))
        super().reset(seed=None if listed else seed)
        seeds = None
        if seed is not None:
            seeds = _seeds(seed, self.num_envs)
        elif not self._seeded:
            seeds = [int(s) for s in self.np_random.integers(2**63, size=self.num_envs)]
        if seeds is not None:
            self._seeded = True
        self._core.reset(self._obs, seeds)
        return self._obs.copy(), self._mask_info()

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        a = np.asarray(actions)
        if a.shape != (self.num_envs,):
            raise ValueError(
                f"actions must have shape ({self.num_envs},), one per environment, got {a.shape}"
            )
        if not np.issubdtype(a.dtype, np.integer):
            raise ValueError(f"actions must be integers, got dtype {a.dtype}")
        self._core.step(
            np.ascontiguousarray(a, dtype=np.int64),
            self._obs,
            self._reward,
            self._terminated,
            self._truncated,
            self._invalid,
            self._success,
            self._terminal,
        )
        infos = {
            "invalid_action": self._invalid.copy(),
            "_invalid_action": self._every.copy(),
            "success": self._success.copy(),
            "_success": self._every.copy(),
            **self._mask_info(),
        }
        return (
            self._obs.copy(),
            self._reward.copy(),
            self._terminated.copy(),
            self._truncated.copy(),
            infos,
        )

    def render(self) -> tuple[Any, ...] | None:
        """Each robot where it is: a tuple of ``num_envs`` frames (Gymnasium's
        vector convention)."""
        if self.render_mode == "ansi":
            return tuple(_sculpt.render_ansi(self.scenario, int(s), [int(s)]) for s in self._obs)
        if self.render_mode == "rgb_array":
            return tuple(_sculpt.render_rgb(self.scenario, int(s), [int(s)]) for s in self._obs)
        return None


def make_env(scenario: Scenario | str, **kwargs: Any) -> gym.Env:
    """A :class:`SculptEnv` of any scenario (an object, a bundled name or a
    path), wrapped in ``TimeLimit`` (``max_episode_steps``, default 100) as
    the registered ids are."""
    steps = kwargs.pop("max_episode_steps", MAX_EPISODE_STEPS)
    env = SculptEnv(scenario, **kwargs)
    return gym.wrappers.TimeLimit(env, max_episode_steps=steps)


def register_envs() -> None:
    """Registers ``sculpt/Paper-v0`` and ``sculpt/TurtleBot3-v0`` (done on
    ``import sculpt``)."""
    for env_id, name in (("sculpt/Paper-v0", "paper"), ("sculpt/TurtleBot3-v0", "turtlebot3")):
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="sculpt.envs:SculptEnv",
            vector_entry_point="sculpt.envs:SculptVectorEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs={"scenario": name},
        )
