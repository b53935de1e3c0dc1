"""The exact Pareto front by epsilon-constraint over the CP-SAT model.

Two objectives: minimise (f1, f2) lexicographically, bound f2 below the point found,
repeat until infeasible. k objectives: recursively, the front of the first k-1 under a
bound on f_k, then the bound tightened below the largest f_k of that slice; every
Pareto point appears in some slice because each slice's points are lexicographically
optimal. All steps work on CP integer values, so ties and steps are exact; each point's
reported vector is `evaluate`'s. With an executor, a 2-objective front is split into
ranges of f2 solved independently.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field

from mpp.cp.precheck import precheck
from mpp.cp.solve import Result, Solver, Status
from mpp.errors import MppError
from mpp.front import Front
from mpp.model import OBJECTIVES, Instance

TIE_TOLERANCE = 1e-4
"""Relative step of the epsilon bound below a point (see `_below`)."""


LEXICOGRAPHIC_TIE = 1e-4
"""Slack on earlier objectives in each lexicographic sub-solve: CP rounding differs by
up to ~2e-5 relative between plans of equal true value; without the slack the
loop walks through a chain of such near-ties, one sub-solve each."""


@dataclass
class _Search:
    """One epsilon-constraint search: its solver, deadline and what it has found."""

    instance: Instance
    objectives: tuple[str, ...]
    deadline: float | None
    workers: int | None = None
    on_point: Callable[[Result], None] | None = None
    max_subsolves: int | None = None
    solver: Solver = field(init=False)
    found: dict[tuple[int, ...], Result] = field(default_factory=dict)
    subsolves: int = 0
    proven: bool = True

    def __post_init__(self) -> None:
        self.solver = Solver(self.instance)

    def solve(self, bounds: dict[str, int], hint) -> Result | None:
        """One lexicographic sub-solve under ``bounds``; None when no point remains."""
        if self.max_subsolves is not None and self.subsolves >= self.max_subsolves:
            self.proven = False
            return None
        remaining = None
        if self.deadline is not None:
            remaining = self.deadline - time.monotonic()
            if remaining <= 0:
                self.proven = False
                return None
        order = self.objectives + tuple(n for n in OBJECTIVES if n not in self.objectives)
        stages = order[: len(self.objectives)] + order[:1]
        result = self.solver.solve(stages, bounds,
                                   time_limit=remaining, workers=self.workers, hint=hint,
                                   tie=LEXICOGRAPHIC_TIE)
        self.subsolves += 1
        if result.status == Status.INFEASIBLE:
            return None
        if result.status != Status.OPTIMAL:
            self.proven = False
        if result.plan is None:
            return None
        key = tuple(result.cp_values[n] for n in self.objectives)
        if key not in self.found:
            self.found[key] = result
            if self.on_point is not None:
                self.on_point(result)
        return result

    def slice_front(self, m: int, bounds: dict[str, int], hint=None) -> list[Result]:
        """Lexicographically optimal points of objectives[:m] under ``bounds``."""
        if m == 1:
            r = self.solve(bounds, hint)
            return [] if r is None else [r]
        name = self.objectives[m - 1]
        out: list[Result] = []
        limit = bounds.get(name)
        while True:
            sub = dict(bounds)
            if limit is not None:
                sub[name] = limit
            points = self.slice_front(m - 1, sub, hint)
            if not points:
                return out
            out += points
            hint = points[-1].plan
            limit = _below(max(p.cp_values[name] for p in points))
            if self.deadline is not None and time.monotonic() > self.deadline:
                self.proven = False
                return out

    def range_front(self, low: int, high: int) -> None:
        """The 2-objective front restricted to CP values of f2 in [low, high]."""
        name, limit, hint = self.objectives[1], high, None
        while True:
            r = self.solve({name: limit}, hint)
            if r is None or r.cp_values[name] < low:
                return
            hint, limit = r.plan, _below(r.cp_values[name])


def _below(value: int) -> int:
    """The next epsilon bound under a point's CP value. A point skipped by the step is
    within 1e-4 relative of the point just found in this objective and no better in the
    earlier ones (that point was optimal for them): it is represented within MODEL.md's
    1e-3 tolerance, and the loop does not walk a near-continuum of such points."""
    return value - max(1, int(TIE_TOLERANCE * abs(value)))


def _range_job(instance: Instance, objectives: tuple[str, ...], low: int, high: int,
               deadline: float | None, workers: int | None, max_subsolves: int | None
               ) -> tuple[list[Result], int, bool]:
    search = _Search(instance, objectives, deadline, workers, max_subsolves=max_subsolves)
    search.range_front(low, high)
    return list(search.found.values()), search.subsolves, search.proven


def exact_front(instance: Instance, objectives: Sequence[str], *,
                time_limit: float | None = None, executor: Executor | None = None,
                workers: int | None = None, parts: int = 2,
                on_point: Callable[[Result], None] | None = None,
                max_subsolves: int | None = None) -> Front:
    """The Pareto front of ``instance`` on ``objectives`` (exact unless interrupted).

    On a time limit, Ctrl-C or after ``max_subsolves`` CP-SAT sub-solves (a budget that,
    unlike the clock, stops at the same point on every machine; with an executor, each
    range of f2 has its own) the points found so far come back with ``exact=False``.
    ``on_point`` is called with each new point's `Result` (progress reporting).
    """
    objectives = tuple(objectives)
    if not objectives or len(set(objectives)) != len(objectives):
        raise MppError("give one or more distinct objectives")
    for name in objectives:
        if name not in OBJECTIVES:
            raise MppError(f"unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
    precheck(instance)
    began = time.monotonic()
    deadline = None if time_limit is None else began + time_limit
    search = _Search(instance, objectives, deadline, workers, on_point, max_subsolves)
    interrupted = False
    try:
        if executor is not None and len(objectives) == 2 and parts > 1:
            _parallel(search, executor, parts)
        else:
            search.slice_front(len(objectives), {})
    except KeyboardInterrupt:
        interrupted = True
        search.proven = False
    if not search.found and search.proven and not interrupted:
        from mpp.cp.explain import explain_infeasibility

        explain_infeasibility(instance, time_limit=time_limit)
    evaluated = [(r.objectives, r.plan) for r in search.found.values()]
    stats = {"subsolves": search.subsolves,
             "interrupted": interrupted,
             "resolution": {n: search.solver.mission.resolution(n) for n in objectives}}
    return Front.from_plans(instance.name, objectives, "exact", search.proven, evaluated, stats,
                            seconds=time.monotonic() - began)


def _parallel(search: _Search, executor: Executor, parts: int) -> None:
    """Split the 2-objective front into ranges of f2 between its two extreme points."""
    f1, f2 = search.objectives
    top = search.solve({}, None)  # min f1, then f2: the largest f2 on the front
    if top is None:
        return
    bottom = search.solver.solve((f2, f1), time_limit=None if search.deadline is None
                                 else max(0.01, search.deadline - time.monotonic()),
                                 workers=search.workers)
    search.subsolves += 1
    if bottom.status != Status.OPTIMAL:
        search.proven = False
    low, high = bottom.cp_values[f2], top.cp_values[f2] - 1
    if high < low:
        return
    step = max(1, (high - low + 1) // parts)
    cuts = [(max(low, high - (k + 1) * step + 1) if k < parts - 1 else low, high - k * step)
            for k in range(parts) if high - k * step >= low]
    futures = [executor.submit(_range_job, search.instance, search.objectives, lo, hi,
                               search.deadline, search.workers, search.max_subsolves)
               for lo, hi in cuts]
    for future in futures:
        results, subsolves, proven = future.result()
        search.subsolves += subsolves
        search.proven &= proven
        for r in results:
            key = tuple(r.cp_values[n] for n in search.objectives)
            if key not in search.found:
                search.found[key] = r
                if search.on_point is not None:
                    search.on_point(r)
