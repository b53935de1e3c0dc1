"""The planner's main job: the best front a time budget allows.

`solve` picks by size: the exact front where it can be proven, otherwise the hybrid
heuristic (regret insertion and large-neighbourhood search), seeded with the exact
points found, for the rest of the budget.
`write_solution` (in `mpp.solution`, re-exported here) writes its output folder.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import replace

from mpp.errors import MppError, NoPlanError
from mpp.front import Front
from mpp.model import FrozenMap, Instance
from mpp.solution import write_solution

__all__ = ["EXACT_MAX_TASKS", "EXACT_SHARE", "METHODS", "solve", "write_solution"]

METHODS = ("auto", "exact", "hybrid", "ga")
EXACT_MAX_TASKS = 12
"""``auto`` tries to prove the front up to this many tasks (docs/benchmarks.md: 12-task
fronts prove in about 20 s, 18-task ones not in 300 s)."""
EXACT_SHARE = 0.5
"""Share of ``auto``'s budget the exact attempt may use before the heuristic takes over."""


def solve(instance: Instance, objectives: Sequence[str] = ("distance_nm", "makespan_h"), *,
          method: str = "auto", time_limit: float = 60.0, seed: int = 0,
          max_subsolves: int | None = None, on_point: Callable | None = None,
          on_generation: Callable | None = None,
          on_progress: Callable[[int, list[tuple[float, ...]]], None] | None = None) -> Front:
    """The Pareto front of ``instance`` within ``time_limit`` seconds in all.

    ``exact``: the epsilon-constraint front (`mpp.mobb`), ``exact: false`` if unproven.
    ``hybrid``: regret insertion and large-neighbourhood search (`mpp.heuristic`).
    ``ga``: the MOGA-CSP seeded with the regret-insertion plans.
    ``auto``: up to `EXACT_MAX_TASKS` tasks the exact front, if it is proven within
    `EXACT_SHARE` of the budget; otherwise (and beyond that size) the hybrid for the
    rest of the budget, seeded with the exact points found. ``max_subsolves`` caps the
    exact attempt's CP-SAT sub-solves (a budget independent of the machine's speed).

    Raises `NoPlanError` when no feasible plan was found, `InfeasibleError` when the
    mission is proven to have none.
    """
    from mpp.ga import GAParams, nsga2
    from mpp.heuristic import construct, lns_front
    from mpp.mobb import exact_front

    if method not in METHODS:
        raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    if not time_limit or time_limit <= 0:
        raise MppError(f"the time limit must be positive seconds, not {time_limit!r}")
    objectives = tuple(objectives)
    started = time.monotonic()
    exact = None
    if method == "exact" or (method == "auto" and len(instance.tasks) <= EXACT_MAX_TASKS):
        share = 1.0 if method == "exact" else EXACT_SHARE
        exact = exact_front(instance, objectives, time_limit=share * time_limit,
                            max_subsolves=max_subsolves, on_point=on_point)
        if method == "exact" or exact.exact:
            return _found(exact, time_limit)
    rest = max(0.0, time_limit - (time.monotonic() - started))
    if method == "ga":
        seeds = [p for p in (construct(instance, o) for o in objectives) if p is not None]
        front = nsga2(instance, objectives, seed=seed, params=GAParams.fast(),
                      initial=seeds, time_limit=rest, progress=on_generation).front
    else:
        front, _ = lns_front(instance, objectives, time_limit=rest, seed=seed,
                             initial=exact.plans if exact else (), progress=on_progress)
    if exact is not None:
        front = replace(front, method=f"exact+{front.method}", stats=FrozenMap({
            **front.stats, "exact_points": len(exact),
            "exact_subsolves": exact.stats["subsolves"]}))
    return _found(replace(front, seconds=time.monotonic() - started), time_limit)


def _found(front: Front, time_limit: float) -> Front:
    """``front``, or `NoPlanError` if it is empty."""
    if not len(front):
        raise NoPlanError(f"no feasible plan found within {time_limit:g} s "
                          "(this does not prove the mission infeasible: try a longer "
                          "--time-limit)")
    return front
