"""The planner's main job: the best front a time budget allows.

`solve` picks by size: the exact front where it can be proven, otherwise the hybrid
heuristic (regret insertion and large-neighbourhood search), seeded with the exact
points found, for the rest of the budget (after an exact attempt, half of it goes to
CP-SAT neighbourhoods aimed at the attempt's certificate).
`write_solution` (in `mpp.solution`, re-exported here) writes its output folder.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from dataclasses import replace
from typing import TYPE_CHECKING

from mpp.distributed import Pool
from mpp.errors import MppError, NoPlanError
from mpp.front import Front
from mpp.model import FrozenMap, Instance
from mpp.solution import write_solution

if TYPE_CHECKING:
    from mpp.cp.solve import Solver

__all__ = ["EXACT_MAX_TASKS", "EXACT_SHARE", "METHODS", "solve", "write_solution"]

METHODS = ("auto", "exact", "hybrid", "ga")
EXACT_MAX_TASKS = 12
"""``auto`` tries to prove the front up to this many tasks (docs/benchmarks.md: 12-task
fronts prove in about 20 s, 18-task ones not in 300 s)."""
EXACT_SHARE = {"auto": 0.5, "exact": 0.9}
"""Share of the budget the exact attempt may use before the heuristic takes over (with
``exact``, t18_s1's certificate closes after 101 s of a 120 s budget: docs/benchmarks.md,
"No level just below the top")."""
WARM_STEPS_PER_TASK = 20
"""Steps of the large-neighbourhood search, per task, that warm-start an exact attempt:
its plans hint every sub-solve (under most bounds one of them is a feasible start)."""
WARM_SHARE = 0.1
"""At most this share of the budget goes to the warm start."""
NEIGHBOURHOOD_SHARE = 0.5
"""Share of an unproven exact front's completion for CP-SAT neighbourhoods aimed at its
lower bound set (`mpp.cp.neighbourhoods.close_gap`), after the hybrid's search."""


def solve(instance: Instance, objectives: Sequence[str] = ("distance_nm", "makespan_h"), *,
          method: str = "auto", time_limit: float = 60.0, seed: int = 0,
          max_subsolves: int | None = None, on_point: Callable | None = None,
          on_generation: Callable | None = None,
          on_progress: Callable[[int, list[tuple[float, ...]]], None] | None = None,
          scheduler: str | None = None, searches: int | None = None) -> Front:
    """The Pareto front of ``instance`` within ``time_limit`` seconds in all.

    ``exact``: the epsilon-constraint front (`mpp.mobb`), warm-started by the hybrid's
    search; if it is not proven within `EXACT_SHARE` of the budget, the hybrid goes on
    from its points, then CP-SAT neighbourhoods aimed at the corners of the lower bound
    set that set the certified gap (`NEIGHBOURHOOD_SHARE` of the rest), and the fronts
    merge (``exact: false``, each point's provenance and the certified gap in
    ``stats``).
    ``hybrid``: regret insertion and large-neighbourhood search (`mpp.heuristic`).
    ``ga``: the MOGA-CSP seeded with the regret-insertion plans.
    ``auto``: ``exact`` up to `EXACT_MAX_TASKS` tasks (half the budget to the proof),
    ``hybrid`` beyond. ``max_subsolves`` caps the exact attempt's CP-SAT sub-solves
    (a budget independent of the machine's speed).

    ``scheduler`` (a Dask scheduler address) or ``searches`` (local processes) run
    independent work side by side: the exact front's ranges of f2 (two objectives), and
    the hybrid as ``searches`` independent searches (default: one per worker thread) whose
    fronts are merged (`mpp.heuristic.parallel`; ``on_progress`` is then not called).
    Without either, everything runs in this process.

    Raises `NoPlanError` when no feasible plan was found, `InfeasibleError` when the
    mission is proven to have none.
    """
    from mpp.cp.solve import Solver
    from mpp.ga import GAParams, nsga2
    from mpp.heuristic import construct, lns_front
    from mpp.heuristic.parallel import split_lns_front
    from mpp.mobb import exact_front

    if method not in METHODS:
        raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    if not time_limit or time_limit <= 0:
        raise MppError(f"the time limit must be positive seconds, not {time_limit!r}")
    objectives = tuple(objectives)
    started = time.monotonic()
    with ExitStack() as stack:
        pool = stack.enter_context(Pool(scheduler, searches)) if scheduler or searches else None
        exact, warm, solver = None, (), None
        if method == "exact" or (method == "auto" and len(instance.tasks) <= EXACT_MAX_TASKS):
            warm = _warm_start(instance, objectives, time_limit, seed)
            share = EXACT_SHARE[method]
            solver = Solver(instance)
            exact = exact_front(instance, objectives,
                                time_limit=max(0.01, share * time_limit - _since(started)),
                                max_subsolves=max_subsolves, on_point=on_point, hints=warm,
                                executor=pool.executor if pool else None, solver=solver)
            if exact.exact:
                return _found(exact, time_limit)
        rest = max(0.0, time_limit - _since(started))
        if solver is not None:
            rest *= 1 - NEIGHBOURHOOD_SHARE
        seeds = (*exact.plans, *warm) if exact is not None else ()
        if method == "ga":
            seeds = (*seeds, *(p for p in (construct(instance, o) for o in objectives)
                               if p is not None))
            front = nsga2(instance, objectives, seed=seed, params=GAParams.fast(),
                          initial=seeds, time_limit=rest, progress=on_generation).front
        elif pool is None:
            front, _ = lns_front(instance, objectives, time_limit=rest, seed=seed,
                                 initial=seeds, progress=on_progress)
        else:
            front = split_lns_front(instance, objectives, pool,
                                    searches=searches or pool.workers, seed=seed,
                                    time_limit=rest, initial=seeds)
    if exact is not None:
        merged = merge(exact, front)
        if solver is not None and not merged.exact:
            merged = merge(exact, front, _aim(solver, merged, started + time_limit, seed))
        front = merged
    return _found(replace(front, seconds=_since(started)), time_limit)


def _since(started: float) -> float:
    return time.monotonic() - started


def _warm_start(instance: Instance, objectives: tuple[str, ...], time_limit: float,
                seed: int) -> tuple:
    """The plans of a short search (`WARM_STEPS_PER_TASK` steps a task, at most
    `WARM_SHARE` of the budget): hints for the exact sub-solves."""
    from mpp.heuristic import lns_front

    front, _ = lns_front(instance, objectives, time_limit=WARM_SHARE * time_limit,
                         seed=seed, iterations=WARM_STEPS_PER_TASK * len(instance.tasks))
    return front.plans


def _aim(solver: Solver, front: Front, deadline: float, seed: int) -> Front:
    """The plans of CP-SAT neighbourhoods aimed at ``front``'s lower bound set from its
    points until ``deadline`` (`time.monotonic`), as a front of their own."""
    from mpp.cp.neighbourhoods import close_gap

    found = close_gap(solver, front.objectives,
                      list(zip(front.points, front.plans, strict=True)),
                      front.stats["lower_bounds"], deadline, seed)
    return Front.from_plans(front.instance, front.objectives, "neighbourhood", False,
                            [(r.objectives, r.plan) for r in found])


def merge(exact: Front, heuristic: Front, *more: Front) -> Front:
    """An unproven exact front completed by heuristic ones: the non-dominated points of
    all, each with its provenance (``exact``, or the method of the first front that has
    it), and the certified gap of the result against the exact run's lower bound set;
    exact if they close it (`closed_points`: then only the points no plan beats). The
    method and other stats are ``heuristic``'s."""
    from mpp.mobb.region import certified_gap, closed_points

    found: dict[tuple[float, ...], str] = {}
    evaluated = []
    for part in (exact, heuristic, *more):
        for p, plan in zip(part.points, part.plans, strict=True):
            found.setdefault(p, part.method)
            evaluated.append((dict(zip(exact.objectives, p, strict=True)), plan))
    merged = Front.from_plans(exact.instance, exact.objectives, f"exact+{heuristic.method}",
                              False, evaluated)
    lower = exact.stats["lower_bounds"]
    closed = closed_points(merged.points, lower)
    if closed is not None:
        merged = Front.from_plans(exact.instance, exact.objectives, merged.method, True,
                                  [(values, plan) for values, plan in evaluated
                                   if tuple(values.values()) in closed])
    stats = {**heuristic.stats, "exact_points": len(exact),
             "exact_subsolves": exact.stats["subsolves"],
             "provenance": [found.get(p, heuristic.method) for p in merged.points],
             "lower_bounds": lower, "gap": certified_gap(merged.points, lower)}
    return replace(merged, stats=FrozenMap(stats))


def _found(front: Front, time_limit: float) -> Front:
    """``front``, or `NoPlanError` if it is empty."""
    if not len(front):
        raise NoPlanError(f"no feasible plan found within {time_limit:g} s "
                          "(this does not prove the mission infeasible: try a longer "
                          "--time-limit)")
    return front
