"""Type stubs of the extension module sculpt._sculpt (the Rust half).

The exceptions are in :mod:`sculpt.errors` (Python, so that they pickle).
Checked against the built module by mypy's ``stubtest`` in CI.
"""

from os import PathLike
from typing import Any, final

from typing_extensions import Self

import numpy as np
import numpy.typing as npt

__all__ = [
    "Scenario",
    "Learner",
    "EnvCore",
    "VecEnvCore",
    "CompositeReward",
    "reproduce_paper",
    "bundled_path",
    "render_ansi",
    "render_rgb",
    "sweep_manifest",
    "sweep_shard",
    "sweep_merge",
    "bundled_sweep_path",
    "__version__",
]

__version__: str

from .types import (
    BundledName,
    Guarantee,
    RewardsName,
    RouteEnd,
    RunReport,
    SafeDiscounts,
)

@final
class Scenario:
    """A scenario: a world, a task, how learning runs, how advice becomes
    reward, a timeline and its expectations (docs/scenarios.md)."""

    @staticmethod
    def load(path: str | PathLike[str]) -> Scenario:
        """Loads the scenario file at ``path``; raises
        :class:`sculpt.ScenarioError` naming the place."""
    @staticmethod
    def parse(text: str, path: str | PathLike[str] | None = None) -> Scenario:
        """Parses scenario text; ``path`` stands for the file in messages."""
    @staticmethod
    def bundled(name: BundledName) -> Scenario:
        """A scenario bundled with the package."""
    @property
    def name(self) -> str:
        """Its name."""
    @property
    def seed(self) -> int:
        """Its seed (the simulator's, for environments made without one)."""
    @property
    def path(self) -> str:
        """Its file."""
    @property
    def via_points(self) -> list[str]:
        """The via-points' names, in state order."""
    @property
    def pairs(self) -> list[tuple[str, str]]:
        """Every pair ``(from, to)``, in the graph's order (of every array)."""
    @property
    def start(self) -> str:
        """The task's start."""
    def probabilities(self) -> npt.NDArray[np.float64]:
        """The true success probability of each pair."""
    def replay(self) -> dict[str, Any]:
        """Replays the timeline; the report as ``cargo xtask run --json``
        writes it (schema: docs/json-schema.json)."""

@final
class Learner:
    """LEARN-WITH-USER-REWARDS on a scenario's graph, ``P`` known."""

    def __new__(cls, scenario: Scenario) -> Self: ...
    def run(self) -> RunReport:
        """Sweeps to the tolerance (or the sweep budget)."""
    def sweep(self, n: int) -> None:
        """Runs ``n`` sweeps."""
    def advise(
        self,
        pair: tuple[str, str] | None = None,
        state: str | None = None,
        from_: str | None = None,
    ) -> list[tuple[str, str]]:
        """Recommends a pair, or a state (the pairs of a path to it);
        returns the pairs recommended."""
    def greedy_path(self, start: str | None = None) -> tuple[list[str], RouteEnd]:
        """The greedy route's via-points and how it ends."""
    @property
    def pairs(self) -> list[tuple[str, str]]: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def user_reward(self) -> npt.NDArray[np.float64]: ...
    @property
    def bias(self) -> npt.NDArray[np.int64]: ...
    @property
    def task_reward(self) -> npt.NDArray[np.float64]: ...
    @property
    def lower_bound(self) -> npt.NDArray[np.float64]: ...
    @property
    def upper_bound(self) -> npt.NDArray[np.float64]: ...
    @property
    def sweeps(self) -> int: ...

@final
class CompositeReward:
    """The composite reward ``r_τ + r_v`` frozen after advice, built at one
    discount: safe for agents whose discount lies in ``safe_discounts``."""

    def __new__(
        cls,
        scenario: Scenario,
        advice: list[tuple[str, str]] = ...,
        gamma: float | None = None,
        rewards: RewardsName | None = None,
        explore: int = 0,
        seed: int | None = None,
    ) -> Self: ...
    def reward(self, state: str | int, action: str | int) -> float:
        """``r_τ + r_v`` of a pair (names or indices)."""
    def user_reward_of(self, state: str | int, action: str | int) -> float:
        """``r_v`` of a pair."""
    def rewards(
        self, states: npt.NDArray[np.int64], actions: npt.NDArray[np.int64]
    ) -> npt.NDArray[np.float64]:
        """Batched ``r_τ + r_v``."""
    def user_rewards(
        self, states: npt.NDArray[np.int64], actions: npt.NDArray[np.int64]
    ) -> npt.NDArray[np.float64]:
        """Batched ``r_v``."""
    def __call__(
        self,
        state: npt.NDArray[np.int64],
        action: npt.NDArray[np.int64],
        next_state: npt.NDArray[np.int64],
        done: Any,
    ) -> npt.NDArray[np.float64]:
        """imitation's ``RewardFn``: paid on success, 0 when the robot stayed."""
    @property
    def pairs(self) -> list[tuple[str, str]]: ...
    @property
    def user_reward(self) -> npt.NDArray[np.float64]: ...
    @property
    def task_reward(self) -> npt.NDArray[np.float64]: ...
    @property
    def gamma(self) -> float:
        """The discount the learner converged at (the bounds')."""
    @property
    def safe_discounts(self) -> SafeDiscounts:
        """The agent discounts for which it is loop-free."""
    def guarantee(self, gamma: float | None = None) -> Guarantee:
        """The guarantee for an agent at ``gamma`` (default: the built γ)."""

@final
class EnvCore:
    """One robot in the seeded simulator (the Gymnasium env's core)."""

    def __new__(cls, scenario: Scenario, seed: int | None = None) -> Self: ...
    def reset(self, seed: int | None = None) -> int: ...
    def step(self, action: int) -> tuple[int, float, bool, bool, bool]:
        """``(state, reward, terminated, success, invalid)``."""
    @property
    def state(self) -> int: ...
    def set_state(self, state: int) -> None: ...
    @property
    def width(self) -> int: ...
    @property
    def states(self) -> int: ...
    def action_targets(self, state: int) -> list[int]: ...
    def action_mask(self, state: int) -> npt.NDArray[np.int8]:
        """int8, 1 where the action exists (Gymnasium's convention)."""
    def pair_of(self, state: int, action: int) -> int | None: ...
    def is_goal(self, state: int) -> bool: ...

@final
class VecEnvCore:
    """A batch of robots stepped in Rust in one call (the vector envs' core)."""

    def __new__(
        cls,
        scenario: Scenario,
        max_episode_steps: int,
        seeds: list[int],
        same_step: bool = False,
        user_reward: list[float] | None = None,
    ) -> Self: ...
    def reset(self, obs: npt.NDArray[np.int64], seeds: list[int] | None = None) -> None: ...
    def step(
        self,
        actions: npt.NDArray[np.int64],
        obs: npt.NDArray[np.int64],
        reward: npt.NDArray[np.float64],
        terminated: npt.NDArray[np.bool_],
        truncated: npt.NDArray[np.bool_],
        invalid: npt.NDArray[np.bool_],
        success: npt.NDArray[np.bool_],
        terminal: npt.NDArray[np.int64],
    ) -> None: ...
    def masks_into(self, masks: npt.NDArray[np.int8]) -> None:
        """Writes the ``(num_envs, width)`` masks."""
    def states_now(self) -> list[int]: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def states(self) -> int: ...

def reproduce_paper(seeds: int = 200) -> dict[str, Any]:
    """The paper's experiment as data (the ``run`` of report.json)."""

def bundled_path(name: BundledName) -> str:
    """The file of a bundled scenario (written once to the cache)."""

def render_ansi(scenario: Scenario, at: int, route: list[int], width: int = 64) -> str: ...
def render_rgb(
    scenario: Scenario, at: int, route: list[int], scale: int = 2
) -> npt.NDArray[np.uint8]: ...
def sweep_manifest(path: str, seeds: int | None = None) -> dict[str, Any]: ...
def sweep_shard(
    path: str, out: str, index: int = 1, count: int = 1, seeds: int | None = None, jobs: int = 1
) -> dict[str, int]: ...
def sweep_merge(out: str, file: str | None = None) -> str: ...
def bundled_sweep_path(name: str) -> str: ...
