"""The types of sculpt's Python face: the names a string argument may take
(``Literal``) and the dicts it returns (``TypedDict``), for annotations and
type checkers: ``from sculpt.types import Guarantee``."""

from __future__ import annotations

from typing import Literal, TypedDict

__all__ = [
    "AdvisedPair",
    "BundledName",
    "FailingState",
    "Guarantee",
    "RewardsName",
    "RouteEnd",
    "RouteEndKind",
    "RunReport",
    "SafeDiscounts",
]

BundledName = Literal["paper", "adversarial", "turtlebot3", "generated"]
RewardsName = Literal["paper", "unbounded"]
RouteEndKind = Literal["goal", "loop", "dead_end"]

class RunReport(TypedDict):
    """What ``Learner.run`` reports."""

    sweeps: int
    converged: bool

class RouteEnd(TypedDict, total=False):
    """How a greedy route ends: ``{"kind": "goal"}``, ``{"kind": "loop",
    "at": name}`` or ``{"kind": "dead_end"}``."""

    kind: RouteEndKind
    at: str

class AdvisedPair(TypedDict):
    """A pair with a user reward (or outside its bounds), at the built γ."""

    pair: tuple[str, str]
    user_reward: float
    lower: float
    upper: float
    within: bool

class FailingState(TypedDict, total=False):
    """A via-point with ``V > 0`` whose optimal route does not reach the
    goal loop-free at the agent's discount."""

    state: str
    route: list[str]
    end: RouteEndKind
    at: str

class SafeDiscounts(TypedDict):
    """The agent discounts around the built one for which the frozen reward
    is loop-free: every lattice discount ``k · resolution`` in
    ``[low, high]`` was checked; ``fails_below`` and ``fails_above`` are the
    lattice points just outside (``None`` at the lattice's ends).
    ``low`` and ``high`` are ``None`` when it loops at its own γ."""

    low: float | None
    high: float | None
    resolution: float
    fails_below: float | None
    fails_above: float | None
    built_at: float

class Guarantee(TypedDict):
    """``CompositeReward.guarantee(gamma)``: loop-freedom decided exactly
    for an agent at ``gamma``, the route from the start, the safe
    discounts, and the bounds at the built γ."""

    gamma: float
    built_at: float
    rewards: str
    route: list[str]
    route_end: RouteEndKind
    loop_free: bool
    looping_from: list[str]
    failing: list[FailingState]
    checked_states: int
    safe_discounts: SafeDiscounts
    advised_pairs: list[AdvisedPair]
    outside_bounds: int
    within_bounds: bool
    sweeps: int
    converged: bool
