"""The exact Pareto front by epsilon-constraint over the CP-SAT model.

Every sub-solve is lexicographic: minimise f_1, then f_2, ..., f_k, then f_1 again, with
f_i <= b_i for i >= 2. Its plan is non-dominated. Only the first stage's proof is needed:
the later stages are capped (`STAGE_EFFORT`), and a plan they leave dominated is dropped
when the point that beats it turns up below it. The bounds come from the local upper
bounds of the points found so far (`mpp.mobb.region`): each open bound u either holds a
new point (which splits it) or is proven empty. A solve is skipped when an earlier one
under looser bounds returned a plan that meets the tighter ones, or none: its answer is
the same (the region-reuse rule of Kirlik and Sayin 2014, "A new algorithm for
generating all nondominated solutions of multiobjective discrete optimization
problems", EJOR 232; with local upper bounds as in Dächert and Klamroth 2015, "A linear
bound on the number of scalarizations needed to solve discrete tricriteria optimization
problems", J. Global Optim. 61). Two objectives reduce to the classic sweep: one solve
per point and one to prove the end.

All bounds are CP integer values, so ties and steps are exact; each point's reported
vector is `evaluate`'s. Each finished solve also gives a lower bound ("no plan under
these bounds has f_1 below LB"); together with the ideal point they form a lower bound
set, from which `mpp.mobb.region.certified_gap` bounds how far any plan can be better
than the front returned: the certificate of a front cut short by the time limit, which
`mpp.mobb.certificate` then lifts with the time kept for it.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace

from mpp.cp.floors import floors
from mpp.cp.precheck import precheck
from mpp.cp.solve import Result, Solver, Status, gap_limit
from mpp.distributed import payload, rebuild
from mpp.errors import MppError
from mpp.evaluate import evaluate
from mpp.front import Front, nondominated
from mpp.mobb.certificate import Certificate
from mpp.mobb.region import (
    CLOSED_GAP,
    INF,
    LowerBoundSet,
    bound_below,
    certified_gap,
    closed_points,
    inside,
    split,
)
from mpp.model import OBJECTIVES, FrozenMap, Instance, Plan

log = logging.getLogger("mpp.mobb")

STAGE_EFFORT = 1.0
"""Each later lexicographic stage starts with as much time as the first took: the first
stage's optimum is the proof; a plan the later ones leave dominated is found again
below it (`Search.stage_effort`)."""

LEXICOGRAPHIC_TIE = 1e-4
"""Slack on earlier objectives in each lexicographic sub-solve: CP rounding differs by
up to ~2e-5 relative between plans of equal true value; without the slack the
loop walks through a chain of such near-ties, one sub-solve each."""


@dataclass(frozen=True)
class _Solved:
    """A proven sub-solve: its bounds (CP values, `INF` for none, objectives 2..k) and
    the key of its point (None: no plan under the bounds)."""

    bounds: tuple[int, ...]
    key: tuple[int, ...] | None


@dataclass
class Search:
    """One enumeration: its solver, deadline, what it has found and what it proved."""

    instance: Instance
    objectives: tuple[str, ...]
    deadline: float | None
    workers: int | None = None
    on_point: Callable[[Result], None] | None = None
    max_subsolves: int | None = None
    hints: Sequence[Plan] = ()
    first_deadline: float | None = None
    """When the first sub-solve stops at the latest (`FIRST_SOLVE_SHARE`)."""
    given: Solver | None = None
    """The model to solve, if one is built already."""
    solver: Solver = field(init=False)
    found: dict[tuple[int, ...], Result] = field(default_factory=dict)
    solved: list[_Solved] = field(default_factory=list)
    statements: list[tuple[tuple[float | None, ...], float]] = field(default_factory=list)
    """Each finished solve's "plans with f_i <= b_i (i >= 2, real units) have f_1 >= LB"."""
    ideal: list[float] = field(default_factory=list)
    subsolves: int = 0
    proven: bool = True
    stage_effort: float = field(init=False)
    """The later stages' time cap, as a multiple of the first stage's seconds
    (`Solver.solve`); from `STAGE_EFFORT`, doubled whenever a point it left unrefined
    turns out dominated."""
    f1_gap: int = field(init=False)
    """How far above its least f1 a proven first stage may stop (CP units)."""
    unrefined: set[tuple[int, ...]] = field(default_factory=set)
    """Points whose later stages were cut short: possibly dominated, they are dropped
    when a later point is no worse (f1 up to the tie and the gap limit: `no_worse`)."""

    def __post_init__(self) -> None:
        self.solver = self.given or Solver(self.instance)
        self.stage_effort = STAGE_EFFORT
        self.f1_gap = gap_limit(self.solver.mission, self.objectives[0])
        low = floors(self.solver.mission)  # the certificate's ideal point before any solve
        self.ideal = [low[n] for n in self.objectives]
        verdicts = [(evaluate(self.instance, p), p) for p in self.hints]
        self.hinted = [(v.objectives, p) for v, p in verdicts if v.feasible]

    # ------------------------------------------------------------------ solves
    def budget_spent(self) -> bool:
        """Whether ``max_subsolves`` sub-solves have run."""
        return self.max_subsolves is not None and self.subsolves >= self.max_subsolves

    def out_of_budget(self) -> bool:
        if self.budget_spent():
            return True
        # loading the model into CP-SAT and its presolve are not cut by a solve's limit
        # (about 5 s at 100 tasks): no sub-solve starts with less time left than that
        return self.deadline is not None and (
            time.monotonic() + self.solver.overrun >= self.deadline)

    def solve(self, order: tuple[str, ...], bounds: dict[str, int]) -> Result:
        """One lexicographic sub-solve of ``order`` (then the first again) under CP
        ``bounds``, hinted with the best known plan that meets them."""
        time_limit = None
        deadline = self.deadline
        if self.subsolves == 0 and self.first_deadline is not None:
            deadline = min(self.first_deadline, math.inf if deadline is None else deadline)
        if deadline is not None:
            time_limit = max(0.01, deadline - time.monotonic())
        hint, meets = self._hint(order[0], bounds)
        stages = order + order[:1]
        result = self.solver.solve(stages, bounds, time_limit=time_limit,
                                   workers=self.workers, hint=hint, complete_hint=meets,
                                   tie=LEXICOGRAPHIC_TIE, stage_effort=self.stage_effort)
        self.subsolves += 1
        if result.plan is not None:
            key = self.key(result)
            cut = 1 <= result.proven_stages < len(stages)
            if cut and any(k != key and self.no_worse(k, key) for k in self.found):
                self.stage_effort *= 2  # a cut stage left a plan the front already beats
                return result
            beaten = {k for k in self.unrefined if k != key and self.no_worse(key, k)}
            if beaten:  # a stage was cut that should have gone on
                self.stage_effort *= 2
                self.unrefined -= beaten
                for k in beaten:
                    self.found.pop(k, None)
            if cut:
                self.unrefined.add(key)
            self._keep(key, result)
        return result

    def _keep(self, key: tuple[int, ...], result: Result) -> bool:
        """Keep ``result`` as the point of ``key`` unless one is kept there already, and
        tell ``on_point``; whether it is new."""
        if key in self.found:
            return False
        self.found[key] = result
        if self.on_point is not None:
            self.on_point(result)
        return True

    def no_worse(self, a: tuple[int, ...], b: tuple[int, ...]) -> bool:
        """Whether key ``a`` is no worse than ``b``, f1 up to the lexicographic tie (a
        later stage's plan may sit anywhere within it) and the first stage's gap limit
        (its proof stops within f1's resolution, `Solver.solve`): a cut plan's true
        better twin may be found that much above it."""
        allowance = max(1, int(LEXICOGRAPHIC_TIE * abs(b[0]))) + self.f1_gap
        return a[0] <= b[0] + allowance and all(
            x <= y for x, y in zip(a[1:], b[1:], strict=True))

    def key(self, result: Result) -> tuple[int, ...]:
        return tuple(result.cp_values[n] for n in self.objectives)

    def _hint(self, first: str, bounds: dict[str, int]) -> tuple[Plan | None, bool]:
        """The known plan (found or given) best in ``first`` among those whose values
        surely meet ``bounds``, and True: CP-SAT gets it completed to every variable, a
        first solution at once. Else the last point found, and False: CP-SAT repairs it."""
        mm = self.solver.mission
        fits = [(values[first], k, plan) for k, (values, plan) in enumerate(
            [(r.objectives, r.plan) for r in self.found.values()] + self.hinted)
            if all(values[n] <= b * mm.unit[n] - mm.resolution(n) for n, b in bounds.items())]
        if fits:
            return min(fits, key=lambda f: f[:2])[2], True
        return (next(reversed(self.found.values())).plan if self.found else None), False

    def real_bounds(self, bounds: tuple[int, ...]) -> tuple[float | None, ...]:
        """Objective values below which every plan meets CP ``bounds`` (objectives 2..k;
        a CP value exceeds the true value by at most the model's resolution)."""
        mm = self.solver.mission
        return (None,) + tuple(None if b >= INF else b * mm.unit[n] - mm.resolution(n)
                               for n, b in zip(self.objectives[1:], bounds, strict=True))

    # -------------------------------------------------------------- enumeration
    def extremes(self) -> None:
        """Each objective i >= 2 first in turn: the far ends of an unfinished front and
        the ideal point for its certificate (objective 1's bound comes from the sweep's
        first, unbounded solve). The plans are non-dominated points, or, unproven, plans
        no worse than some point of the front."""
        for i, name in enumerate(self.objectives[1:], start=1):
            if self.out_of_budget():
                return
            order = (name,) + tuple(n for n in self.objectives if n != name)
            result = self.solve(order, {})
            if result.status == Status.INFEASIBLE:
                return
            if result.bound is not None:
                self.ideal[i] = max(self.ideal[i], result.bound)

    def run(self) -> None:
        """Open local upper bounds until none is left or the budget ends."""
        k = len(self.objectives)
        open_bounds: list[tuple[int, ...]] = [(INF,) * k]
        for key in self.found:
            open_bounds = split(open_bounds, key)
        while open_bounds:
            u = max(open_bounds, key=lambda v: (v[0], v[1:]))
            bounds = tuple(b if b >= INF else bound_below(b) for b in u[1:])
            answer = self._known(bounds)
            if answer is None:
                if self.out_of_budget():
                    self.proven = False
                    return
                result = self._solve_bounds(bounds)
                if not settled(result):
                    self.proven = False
                    return
                answer = self.solved[-1]
            if answer.key is not None:
                open_bounds = split(open_bounds, answer.key)
            if u in open_bounds:  # the point (if any) is not below u: u is empty
                assert answer.key is None or not inside(answer.key, u)
                open_bounds.remove(u)

    def _known(self, bounds: tuple[int, ...]) -> _Solved | None:
        """A proven solve under looser bounds whose answer meets ``bounds``: it is the
        answer under ``bounds`` too."""
        for s in self.solved:
            if all(b <= c for b, c in zip(bounds, s.bounds, strict=True)) and (
                    s.key is None or all(v <= b for v, b in zip(s.key[1:], bounds,
                                                                 strict=True))):
                return s
        return None

    def _solve_bounds(self, bounds: tuple[int, ...]) -> Result:
        """The sweep's solve under ``bounds`` on objectives 2..k; its lower bound becomes
        a statement, and a proven answer is kept for reuse."""
        named = {n: b for n, b in zip(self.objectives[1:], bounds, strict=True) if b < INF}
        result = self.solve(self.objectives, named)
        if result.status == Status.INFEASIBLE:
            self.statements.append((self.real_bounds(bounds), float("inf")))
        elif result.bound is not None:
            self.statements.append((self.real_bounds(bounds), result.bound))
        if settled(result):
            self.solved.append(_Solved(bounds, None if result.plan is None
                                       else self.key(result)))
        return result

    def sweep(self, low: int, high: int) -> None:
        """Two objectives: the front restricted to CP values of f2 in [low, high]."""
        limit = high
        while not self.out_of_budget():
            result = self._solve_bounds((limit,))
            if not settled(result):
                self.proven = False
                return
            if result.plan is None or result.cp_values[self.objectives[1]] < low:
                return
            limit = bound_below(result.cp_values[self.objectives[1]])
        self.proven = False

    def closed(self) -> bool:
        """Whether the certificate has closed (`closed_front`): nothing is left to prove."""
        return self.closed_front() is not None

    def closed_front(self) -> list[Sequence[float]] | None:
        """The points known, if they close the certificate (`closed_points`): an exact
        front. None otherwise."""
        return closed_points(self.known_front(), self.lower_bound_set().corners)

    def known_front(self) -> list[tuple[float, ...]]:
        """The non-dominated points of the plans found and hinted."""
        known = self.known()
        return [known[k] for k in nondominated(known)]

    def known(self) -> list[tuple[float, ...]]:
        """The objective values of the points found and the plans hinted."""
        return [tuple(values[n] for n in self.objectives)
                for values in [r.objectives for r in self.found.values()]
                + [values for values, _ in self.hinted]]

    def lower_bound_set(self) -> LowerBoundSet:
        lower = LowerBoundSet(self.ideal)
        for bounds, first in self.statements:
            lower.cut(bounds, first)
        return lower



def settled(result: Result) -> bool:
    """Whether a sub-solve answers its bounds: proven empty, or its first stage proven
    optimal. Its plan then attains the least f1 under them, which is all the enumeration
    needs; the later stages only make the plan non-dominated sooner."""
    return result.status == Status.INFEASIBLE or result.proven_stages >= 1




FIRST_SOLVE_SHARE = 0.05
"""Share of a bounded run's time for its first sub-solve (f1 alone, unbounded), at most:
where CP-SAT cannot prove f1's optimum in it, the certificate's relaxation and fixing
levels (`Certificate.relax`) prove more with the time than CP-SAT does (`docs/benchmarks.md`,
"The first solve's share"; with a fifth, t18_s1's first solve took 19 s of a 120 s front
for one point that the routes' flight finds anyway, and with a twentieth and the
ladders' margin the front is proven in 101 s: "No level just below the top")."""

EXTREME_SHARE = 0.1
"""Share of a bounded run's time kept for each extreme solve after an unfinished sweep."""

RELAXATION_SHARE = 0.4
"""Share of a bounded run's time kept for the routing and route relaxations after an
unfinished enumeration (`Certificate.relax`): the route relaxation's column generation
takes 3-17 s at 18 tasks and 22-143 s at 25 when started from the sweep's plans; with a
quarter it did not always finish at 25 (`docs/benchmarks.md`, "Where the 25-task gap
comes from")."""



def exact_front(instance: Instance, objectives: Sequence[str], *,
                time_limit: float | None = None, executor: Executor | None = None,
                workers: int | None = None, parts: int = 2,
                on_point: Callable[[Result], None] | None = None,
                max_subsolves: int | None = None, hints: Sequence[Plan] = (),
                solver: Solver | None = None) -> Front:
    """The Pareto front of ``instance`` on ``objectives`` (exact unless interrupted).

    On a time limit, Ctrl-C or after ``max_subsolves`` CP-SAT sub-solves (a budget that,
    unlike the clock, stops at the same point on every machine; with an executor, each
    range of f2 has its own) the points found so far come back with ``exact=False``.
    The first sub-solve may take `FIRST_SOLVE_SHARE` of the time limit.
    A sweep cut short is followed by one solve per objective i >= 2 alone, for the far
    ends of the front and the ideal point (`EXTREME_SHARE` of the time and one
    sub-solve of the budget are kept for each), then by the routing and route
    relaxations for the ideal point of the summed objectives (`RELAXATION_SHARE` of the
    time; without a time limit, until their own limits).
    ``stats`` holds the lower bound set (``lower_bounds``) and the certified ``gap``.
    ``hints`` (plans, e.g. the heuristic's front) hint the sub-solves. With an
    ``executor``, a 2-objective front is split into ``parts`` ranges of f2 solved
    independently. ``on_point`` is called with each new point's `Result`. ``solver``:
    the instance's model, if built already (it is built otherwise).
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
    # the enumeration's deadline keeps the relaxation's share of the time
    solves_until = None if deadline is None else deadline - RELAXATION_SHARE * time_limit
    search = Search(instance, objectives, solves_until, workers, on_point, max_subsolves,
                     hints, None if deadline is None else began + FIRST_SOLVE_SHARE * time_limit,
                     solver)
    interrupted = False
    try:
        if executor is not None and len(objectives) == 2 and parts > 1:
            _parallel(search, executor, parts)
        else:
            reserve = len(objectives) - 1  # solves and seconds kept for the extremes
            if solves_until is not None:
                search.deadline = solves_until - reserve * EXTREME_SHARE * time_limit
            if max_subsolves is not None:
                search.max_subsolves = max(0, max_subsolves - reserve)
            search.run()
            search.max_subsolves = max_subsolves
            if solves_until is not None:  # a sweep cut early leaves the rest to `Certificate.relax`
                search.deadline = min(solves_until, time.monotonic()
                                      + reserve * EXTREME_SHARE * time_limit)
            if not search.proven:
                log.info("sweep cut short after %d sub-solve%s (%.1f s), %d points",
                         search.subsolves, "s" * (search.subsolves != 1),
                         time.monotonic() - began, len(search.found))
                search.extremes()
        if not search.proven:
            Certificate(search).relax(deadline)
    except KeyboardInterrupt:
        interrupted = True
        search.proven = False
    if not search.found and search.proven and not interrupted:
        from mpp.cp.explain import explain_infeasibility

        explain_infeasibility(instance, time_limit=time_limit)
    evaluated = [(r.objectives, r.plan) for r in search.found.values()]
    closed = None if search.proven or interrupted else search.closed_front()
    if closed is not None:  # its points, the hinted plans among them too
        evaluated = [(values, plan) for values, plan in evaluated + search.hinted
                     if tuple(values[n] for n in objectives) in closed]
        log.info("certified gap closed to within %.2g %%: the front is exact",
                 100 * CLOSED_GAP)
    front = Front.from_plans(instance.name, objectives, "exact",
                             search.proven or closed is not None,
                             evaluated, seconds=time.monotonic() - began)
    corners = search.lower_bound_set().corners
    stats = {"subsolves": search.subsolves, "interrupted": interrupted,
             "exact_by": "sweep" if search.proven else "certificate" if closed else None,
             "resolution": {n: search.solver.mission.resolution(n) for n in objectives},
             "lower_bounds": [list(c) for c in corners],
             "gap": certified_gap(front.points, corners)}
    return replace(front, stats=FrozenMap(stats))


def _range_job(mission: dict, objectives: tuple[str, ...], low: int, high: int,
               remaining: float | None, workers: int | None, max_subsolves: int | None
               ) -> tuple[list[Result], list, int, bool]:
    """One range of f2, on a worker: ``mission`` is the instance's JSON object (plain data
    any executor can send, a Dask cluster's too), rebuilt here; ``remaining`` seconds,
    not a deadline, since another machine's monotonic clock is not this one's."""
    instance = rebuild(mission)
    deadline = None if remaining is None else time.monotonic() + remaining
    search = Search(instance, objectives, deadline, workers, max_subsolves=max_subsolves)
    search.sweep(low, high)
    return list(search.found.values()), search.statements, search.subsolves, search.proven


def _parallel(search: Search, executor: Executor, parts: int) -> None:
    """Split the 2-objective front into ranges of f2 between its two extreme points."""
    f1, f2 = search.objectives
    top = search._solve_bounds((INF,))  # min f1, then f2: the largest f2 on the front
    if not settled(top):
        search.proven = False
    if top.plan is None:
        return
    bottom = search.solve((f2, f1), {})
    if not settled(bottom):
        search.proven = False
    if bottom.bound is not None:
        search.ideal[1] = max(search.ideal[1], bottom.bound)
    if bottom.plan is None:  # cut short before the makespan end: no ranges to split
        search.proven = False
        return
    low, high = bottom.cp_values[f2], bound_below(top.cp_values[f2])
    if high < low:
        return
    step = max(1, (high - low + 1) // parts)
    cuts = [(max(low, high - (k + 1) * step + 1) if k < parts - 1 else low, high - k * step)
            for k in range(parts) if high - k * step >= low]
    mission = payload(search.instance)
    remaining = None if search.deadline is None else search.deadline - time.monotonic()
    futures = [executor.submit(_range_job, mission, search.objectives, lo, hi,
                               remaining, search.workers, search.max_subsolves)
               for lo, hi in cuts]
    for future in futures:
        results, statements, subsolves, proven = future.result()
        search.subsolves += subsolves
        search.proven &= proven
        search.statements += statements
        for r in results:
            key = search.key(r)
            if key not in search.found:
                search.found[key] = r
                if search.on_point is not None:
                    search.on_point(r)

