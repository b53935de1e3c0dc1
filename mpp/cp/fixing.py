"""Reduced-cost fixing from the route relaxation's duals, and Lagrangian route cuts:
what a plan no dearer than a known one cannot do, for CP-SAT to prove it optimal.

Take the duals of a column generation's best iteration (`Duals`: pi_t >= 0 per task,
charge_u >= 0 per UAV from the GCS rows, least_u a lower bound on the least reduced cost
of u's routes, L the Lagrangian bound). With rc_u(P) the reduced cost of UAV u's route in
plan P (its cost less its tasks' pi) and m_u = min(0, least_u + charge_u), every plan has

    f(P) >= L + sum_u (rc_u(P) + charge_u [u flies] - m_u),

each term at least 0. So in a plan with f(P) <= L + Delta each UAV flies a route of
reduced cost at most m_u + Delta - charge_u, and a UAV with -m_u > Delta flies. A
(task, UAV) pair is **barred** when CP-SAT bounds the reduced cost of every route of the
UAV through the task above that: no plan within Delta flies it (reduced-cost variable
fixing, as in Irnich, Desaulniers, Desrosiers and Hadjar 2010, "Path-reduced costs for
eliminating arcs in routing and scheduling", INFORMS Journal on Computing 22(2); in CP,
cost-based filtering: Focacci, Lodi and Milano 1999, "Cost-based domain filtering", CP).

The **cuts** hold for every plan: each UAV's value in the CP model is at least
least_u [u flies] + sum_t pi_t x[t, u]. Their sum over the UAVs is L, which CP-SAT's own
LP is far below at 18 tasks and more; with them, the barred pairs and f <= L + Delta,
CP-SAT proved t18_s1's distance optimum and that t25_s2 has no plan within 80 NM of L
(`docs/benchmarks.md`), neither of which it does in minutes without them.

Interchangeable UAVs (`mpp.cp.symmetry`) get the same barred pairs (the widest of their
thresholds, from one pricing problem: theirs are the same), so that the model's order
among them keeps every plan; only a UAV without such a twin is made to fly.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import NamedTuple

from ortools.sat.python import cp_model

from mpp.cp.columns import PRICING_THREADS, ColumnGeneration, Duals
from mpp.cp.model import MissionModel
from mpp.cp.solve import Result, Solver, Status
from mpp.cp.symmetry import interchangeable
from mpp.cp.task_sets import TaskSets, task_sets
from mpp.model import Plan

FIX_EFFORT = 0.5
"""CP-SAT's deterministic time for the bound of one (task, UAV) pair."""

FIX_SHARE = 0.3
"""Share of a `Ladder`'s time left for the pairs' bounds (`through_bounds`, shared by
its levels) of the UAVs whose task sets a level does not list."""

FIXING_STEP = 0.0025
"""The first level of `levels` above the relaxation's bound (relative), and the least
step between two of its levels: a level that would lie closer below the last one (the
best plan's, or ``close`` below it) is skipped for the last one where the last is
expected to fit in the time left (t18_s1's ladders under makespan caps proved levels
0.13 % and 0.02 % below their tops empty in 10.6 and 10.9 s, then the tops in 30.6 and
21.7 s; docs/benchmarks.md)."""

TOP_MARGIN = 5e-5
"""A front's ladders (`Ladder`'s ``close``) end this far (relative) below the best plan
known: within the sweep's tie step (`mpp.mobb.region.TIE_TOLERANCE`, 1e-4), so the plan
attains the bound, and its proof is several times faster than the best plan's (t18_s1
under a 6.38805 h cap: 14.9 s against 57.5 s for the plan at 3276.12 NM, its later
makespan stage included; under 9.08585 h, 17.9 against 25.7 s; docs/benchmarks.md)."""

LATER_STAGE_EFFORT = 0.25
"""A level's later lexicographic stages (`Ladder`'s ``then``) may each take this share
of the time its first took (`Solver.solve`'s ``stage_effort``): the level's statement
is its first stage's, and the later ones only pick the fastest of its plans, which
CP-SAT finds long before it proves it (t18_s1 under a 6.388 h cap: 39.5 s to prove
the 6.168 h plan after a 49.4 s first stage; in another run, capped at a quarter, the
stage found the same plan in 7.7 s; docs/benchmarks.md)."""

MIN_SETTLED = 2 / 3
"""A `Ladder` whose first level bars too few pairs is still climbed where it settles this
share of them (`settled`; every pair where that level lies more than `SETTLED_REACH`
above L): t18_s1's first level, with 30 of 88 pairs barred and every UAV's task sets, is
proven in 2.4 s and the next (at its best plan) in 12.4 s; t25_s1's, with 44 of 180
barred, was not in 120 s with five UAVs' sets (about 40 % settled) and was in 8.3 s with
nine (`docs/benchmarks.md`)."""

SETTLED_REACH = 0.008
"""How far above L (relative) a `Ladder`'s first level may lie for settling `MIN_SETTLED`
of the pairs to count; farther, it must settle every pair. Above the start tree's bound
t25_s1's first levels, 2.3-2.5 % above L, settled two thirds with 34-41 of 180 pairs
barred and were cut short after 133-358 s, and t25_s3's, 0.98 % above L with 65 of 174
barred, after 172 s; under a makespan cap of t18_s1, 0.62 % above L (the ideal distance
known 0.37 % above it), one that settled every pair with 33-41 of 88 barred was proven in
2.8 s, and where settling did not count above a known bound the certificate skipped that
ladder and left its last 20 s unused; t12_s1's, 1.32 % above L over the tree's bound,
settles all 36 pairs with 8-9 barred, and skipped, left its front unproven
(`docs/benchmarks.md`)."""

FAR_OPEN_PAIRS = 64
"""A first level more than `SETTLED_REACH` above L that settles every pair is solved only
where it leaves at most this many pairs open (not barred): t12_s1's, 1.32 % above L
over the start tree's bound, leaves 27 of 36 open, and its front is proven in 51.5 s;
t25_s1's, 1.79 % above L under a makespan cap, left 127 of 180 open and was cut short
after 237.8 s (t25_s3's, 0.98 % above, 109 of 174, after 172 s; `docs/benchmarks.md`)."""

LEVEL_RATIO = 1.5
"""How much farther above the bound each level of a `Ladder` lies than the last proven
empty: t25_s2's levels took 2.4-3.3 times as long half as far again, 8.8 times twice as
far (`docs/benchmarks.md`)."""

LEVEL_GROWTH = 3.0
"""How much longer a `Ladder`'s level `LEVEL_RATIO` as far above L as the last proven
empty takes: about three times (t25_s2, above; t25_s1's levels under a makespan cap 1.6,
1.8, 4.1, 22.7, then 119.0 s), and for other ratios the power law through that
(`expected_seconds`). No level starts with less time left than it is expected to take:
started anyway, it is cut short and proves next to nothing, and the time goes to what
follows: the caps, the next ladder or the front's completion."""


def expected_seconds(seconds: float, solved: float, step: float) -> float:
    """How long a level ``step`` (relative) above L may take, after the one ``solved``
    above L was proven empty in ``seconds``: `LEVEL_GROWTH` times as long for each
    `LEVEL_RATIO` times as far (t18_s1's top under a 9.08585 h cap, 1.38 times as far
    as the level before it, was not started with 22.5 s left, three times that level's
    7.8 s, and took about 14 s; `docs/benchmarks.md`)."""
    return seconds * LEVEL_GROWTH ** (math.log(step / solved) / math.log(LEVEL_RATIO))


@dataclass(frozen=True)
class Fixing:
    """What every plan with ``duals.name`` at most ``most`` (real units) keeps: none
    of the ``barred`` (task, UAV) pairs, every UAV of ``flying`` in the air, and each
    UAV's route cut."""

    duals: Duals
    most: float
    barred: frozenset[tuple[int, int]]
    flying: frozenset[int]
    sets: Mapping[int, TaskSets] = field(default_factory=dict)
    """The UAVs whose sets of tasks are listed (`mpp.cp.task_sets`): each flies one."""

    def apply(self, mission: MissionModel, model: cp_model.CpModel) -> None:
        """Add the bound on the objective, the fixings and the cuts to ``model`` (a
        clone of ``mission.model``)."""
        name = self.duals.name
        unit = mission.unit[name]
        model.add(mission.objective[name]
                  <= mission.to_units(name, self.most + mission.resolution(name)))
        for t, u in self.barred:
            model.add(mission.x[t, u] == 0)
        for u in self.flying:
            model.add(mission.fly[u] == 1)
        for u, least in self.duals.least.items():
            tasks = [(t, x) for (t, w), x in mission.x.items() if w == u]
            model.add(mission.uav_objective[name][u]
                      >= sum(math.floor(self.duals.tasks[t] / unit) * x for t, x in tasks
                             if self.duals.tasks[t] > 0)
                      + (math.floor(least / unit) - 1) * mission.fly[u])
        for u, sets in self.sets.items():
            pick = [model.new_bool_var("") for _ in sets]
            model.add_exactly_one(pick)
            for (t, w), x in mission.x.items():
                if w == u:
                    model.add(x == sum(z for z, (flown, _) in zip(pick, sets, strict=True)
                                       if t in flown))
            model.add(mission.uav_objective[name][u]
                      >= sum((math.floor(cost / unit) - 1) * z
                             for z, (flown, cost) in zip(pick, sets, strict=True) if flown))


def through_bounds(columns: ColumnGeneration, duals: Duals, deadline: float = math.inf,
                   effort: float = FIX_EFFORT,
                   give_up: Callable[[Mapping[tuple[int, int], float]], bool] | None = None,
                   uavs: Collection[int] | None = None) -> dict[tuple[int, int], float]:
    """(task, UAV) -> a lower bound on the reduced cost under ``duals`` of the UAV's
    routes through the task (`_Pricing.least_visiting`; one solve for interchangeable
    UAVs), for the pairs of ``uavs`` (all if None) reached by ``deadline``
    (`time.monotonic`), or before ``give_up`` says yes to the bounds found so far. They
    do not depend on the level a `Fixing` is for."""
    twins = _twins(columns.relaxation.mission)
    groups = [twins.get(u, (u,)) for u in columns.flyers if twins.get(u, (u,))[0] == u
              and (uavs is None or any(w in uavs for w in twins.get(u, (u,))))]
    jobs = [(group, k) for group in groups if group[0] in duals.least
            for k in range(len(columns.pricing(group[0]).tasks))]  # built before the threads

    found: dict[tuple[int, int], float] = {}

    def bound(job: tuple[tuple[int, ...], int]) -> None:
        group, k = job
        if time.monotonic() >= deadline or (give_up is not None and give_up(dict(found))):
            return
        pricing = columns.pricing(group[0])
        least = pricing.least_visiting(duals.name, duals.tasks, k, effort, duals.back_by)
        found.update({(pricing.tasks[k], u): least for u in group})

    with ThreadPoolExecutor(PRICING_THREADS) as pool:
        list(pool.map(bound, jobs))
    return found


def fix(mission: MissionModel, duals: Duals, through: Mapping[tuple[int, int], float],
        most: float, columns: ColumnGeneration | None = None,
        listed: Mapping[int, TaskSets] | None = None) -> Fixing:
    """The `Fixing` of the plans with ``duals.name`` at most ``most``, from the pairs'
    ``through`` bounds (`through_bounds`; a pair without one stays open), with each
    priced UAV's sets of tasks where ``columns`` (their route relaxation) are given and
    the labelling lists them (`mpp.cp.task_sets`), or as ``listed`` already at this
    level: a UAV's tasks in none of its sets are barred too."""
    m, twins = _floors(mission, duals)
    delta = most - duals.bound
    flying = frozenset(u for u in m if -m[u] > delta and u not in twins)
    threshold = thresholds(mission, duals, most)
    bars = set(barred(through, threshold))
    sets: dict[int, TaskSets] = {}
    for u in () if columns is None else m:
        own = (listed or {}).get(u)
        if own is None:
            own = task_sets(columns, duals.name, u, duals.tasks, threshold[u],
                            {t for t, w in bars if w == u}, u not in flying, duals.back_by)
        if own is not None:
            sets[u] = own
            flown = frozenset().union(*(tasks for tasks, _ in own))
            bars |= {(t, w) for t, w in mission.x if w == u and t not in flown}
    return Fixing(duals, most, frozenset(bars), flying, sets)


def settled(mission: MissionModel, fixing: Fixing) -> int:
    """The (task, UAV) pairs that ``fixing`` bars or that lie on a UAV whose task sets it
    lists."""
    return sum(1 for pair in mission.x if pair in fixing.barred or pair[1] in fixing.sets)


def _floors(mission: MissionModel, duals: Duals
            ) -> tuple[dict[int, float], dict[int, tuple[int, ...]]]:
    """m_u = min(0, least_u + charge_u) of each priced UAV, and the interchangeable
    UAVs' groups by member."""
    return {u: min(0.0, duals.least[u] + duals.charge[u]) for u in duals.least}, _twins(mission)


def _twins(mission: MissionModel) -> dict[int, tuple[int, ...]]:
    """Each interchangeable UAV's group (`mpp.cp.symmetry`), by member."""
    return {u: members for members in interchangeable(mission.instance) for u in members}


def thresholds(mission: MissionModel, duals: Duals, most: float) -> dict[int, float]:
    """UAV -> the largest reduced cost of its route in a plan with ``duals.name`` at
    most ``most`` (the widest among interchangeable UAVs: theirs are one)."""
    m, twins = _floors(mission, duals)
    delta = most - duals.bound
    return {u: max(m[w] + delta - duals.charge[w] for w in twins.get(u, (u,))) for u in m}


def barred(through: Mapping[tuple[int, int], float], threshold: Mapping[int, float]
           ) -> frozenset[tuple[int, int]]:
    """The pairs of ``through`` whose routes all exceed their UAV's ``threshold``, or
    that no route flies (an infinite bound)."""
    return frozenset(pair for pair, least in through.items()
                     if least == math.inf
                     or least > threshold[pair[1]] + 1e-6 * (1 + abs(least)))


class Level(NamedTuple):
    """One level of a `Ladder`: CP-SAT's ``result`` over the plans of f at most ``most``
    with the `Fixing` (``barred`` pairs of it) in ``seconds``, and what it proves,
    ``bound``: every plan has f >= bound."""

    most: float
    bound: float
    result: Result
    barred: int
    seconds: float


class Ladder:
    """The fixing levels over one generation's ``duals``: CP-SAT minimises ``duals.name`` over
    the plans of the mission at most a level, fixed and cut by `Fixing`, up to ``best``, the
    value of a known plan (``hint``, hinted at that level): a proof there makes it the
    optimum. The fewer plans a level keeps, the more pairs it bars, so the low levels are
    proven fast where L is close to the optimum, and the higher ones take ever longer
    (t25_s2's 1, 1.5 and 2 % levels: 17, 56 and 149 s). So the first level lies
    `FIXING_STEP` (relative) above the duals' bound L (or above ``known``, a bound already
    proven there, if it is higher), and each level proven empty is followed by one
    `LEVEL_RATIO` times as far above L, or by the last level where that one would lie
    within `FIXING_STEP` below it and the time left covers the last level's
    `expected_seconds` (a level that close proves little more than the one before it);
    after a level cut short, the next halves the way towards the
    last proven one, down to steps of `FIXING_STEP`. `climb` solves them until a deadline,
    and a later call goes on where the last stopped. Nothing is solved if the first level
    bars fewer than ``min_barred`` of the (task, UAV) pairs and settles fewer than
    `MIN_SETTLED` (fewer than all, or leaves more than `FAR_OPEN_PAIRS` open, where it lies
    more than `SETTLED_REACH` above L): there CP-SAT rarely proves a level
    (`docs/benchmarks.md`). With CP-unit ``bounds`` (a makespan cap, for the duals of a
    generation under it) the levels are over the plans within them. Objectives ``then``
    order a level's plans of the least f after it (lexicographic stages, each a share of the
    first's time: `LATER_STAGE_EFFORT`), so that a front's walk under makespan caps takes
    the fastest of them. With ``close`` > 0 the last level lies that far (relative) below
    ``best`` instead of at it: proven empty, it bounds f within ``close`` of the best plan,
    which is all a front's certificate needs, and it is proven several times faster than
    ``best`` itself, where CP-SAT must also prove the plans at ``best`` optimal
    (`TOP_MARGIN`)."""

    def __init__(self, solver: Solver, columns: ColumnGeneration, duals: Duals,
                 best: float, hint: Plan | None = None, workers: int | None = None,
                 min_barred: float = 0.0, bounds: Mapping[str, int] | None = None,
                 then: Sequence[str] = (), close: float = 0.0, known: float = -math.inf
                 ) -> None:
        self.solver, self.columns, self.duals, self.bounds = solver, columns, duals, bounds
        self.objectives = (duals.name, *then)
        self.best, self.hint, self.workers, self.min_barred = best, hint, workers, min_barred
        self.scale = abs(duals.bound) or max(best - duals.bound, 1e-9)
        self.last = best / (1 + close)
        """The last level: ``best``, or ``close`` below it."""
        self.top = (self.last - duals.bound) / self.scale
        """The step of the last level."""
        self.through: dict[tuple[int, int], float] = {}
        self.bounded: set[int] = set()
        """The pairs' bounds (`through_bounds`), computed only for the UAVs whose task
        sets a level does not list (theirs bar more: 84 pairs of t25_s1's at 0.25 %
        above L, where the bounds bar 44), and those UAVs."""
        self.known = max(0.0, (known - duals.bound) / self.scale)
        """The step of ``known``, a bound already proven over the ladder's plans (the
        start tree's, above L: `mpp.cp.start_tree`): no level lies at or below it."""
        self.proven, self.cut = self.known, math.inf
        self.step = min(self.known + FIXING_STEP, self.top)
        """The highest step proven empty, the least cut short, and the next."""
        self.over = self.known >= self.top
        """Whether the ladder has ended: the optimum is proven, a level has a plan or
        the first bars too few pairs."""
        self.skipped: tuple[int, int] | None = None
        """The first level's barred and settled pairs, where they were too few (or, far
        above L, too many pairs were open) for it to be solved."""

    def level(self, step: float) -> float:
        """The objective's value ``step`` (relative) above L, at most the last level."""
        return min(self.last, self.duals.bound + step * self.scale)

    def climb(self, deadline: float | None = None) -> Iterator[Level]:
        """The levels solved until ``deadline`` (`time.monotonic`): one cut short by it,
        or proven empty where the next is expected to take longer than the time left
        (`expected_seconds`), is the last of this call."""
        def left() -> float:
            return math.inf if deadline is None else max(0.0, deadline - time.monotonic())

        began = time.monotonic()
        mission = self.solver.mission
        pairs = len(mission.x)
        first = thresholds(mission, self.duals, self.level(self.step))

        def hopeless(found: Mapping[tuple[int, int], float]) -> bool:
            """Whether so many pairs are open at the first level that it cannot bar
            ``min_barred`` of them: the other bounds are not needed, as it is solved
            only if its task sets settle enough pairs, with the bounds found."""
            return len(found) - len(barred(found, first)) > (1 - self.min_barred) * pairs

        while not self.over and left() > 0:
            most = self.level(self.step)
            fixing = fix(mission, self.duals, self.through, most, self.columns)
            unbounded = [u for u in self.duals.least
                         if u not in fixing.sets and u not in self.bounded]
            if unbounded:  # the pairs' bounds of the UAVs whose sets are not listed
                self.through |= through_bounds(
                    self.columns, self.duals, time.monotonic() + FIX_SHARE * left(),
                    give_up=hopeless if self.min_barred > 0 and not self.bounded else None,
                    uavs=unbounded)
                self.bounded |= set(unbounded)  # the sets listed stay: their bars did not change
                fixing = fix(mission, self.duals, self.through, most, self.columns, fixing.sets)
            far = self.step > SETTLED_REACH
            too_open = far and pairs - len(fixing.barred) > FAR_OPEN_PAIRS
            settled_pairs = settled(mission, fixing)
            if self.proven == self.known and len(fixing.barred) < self.min_barred * pairs and (
                    too_open or settled_pairs < (1.0 if far else MIN_SETTLED) * pairs):
                self.over = True
                self.skipped = len(fixing.barred), settled_pairs
                return
            result = self._solve(fixing, most, deadline)
            # a plan above the level is above its bound too: the bound holds for every
            # plan, as L and ``known`` do (a level cut short at once may prove less)
            if result.status == Status.INFEASIBLE:
                bound = most
            else:
                bound = max(self.level(self.known), min(most, -math.inf if result.bound is None
                                                        else result.bound))
            yield Level(most, bound, result, len(fixing.barred), time.monotonic() - began)
            began = time.monotonic()
            if result.status == Status.INFEASIBLE:
                self.proven = self.step
                self.over = most >= self.last
            elif result.plan is None:
                self.cut = self.step
            else:
                self.over = True
            if not self.over:
                self._choose_next(result.seconds, left())
            if result.status != Status.INFEASIBLE or left() < expected_seconds(
                    result.seconds, self.proven, self.step):
                return

    def _choose_next(self, seconds: float, left: float) -> None:
        """The next step, after a level proven empty in ``seconds`` (``left`` seconds
        left) or cut short: `LEVEL_RATIO` times as far above L as the last proven, or
        the top where that lies within `FIXING_STEP` above it and the top is expected
        to fit in the time left; after a level cut short, halfway to the last proven,
        down to steps of `FIXING_STEP`."""
        if math.isinf(self.cut):
            self.step = min(self.top, LEVEL_RATIO * self.proven)
            if self.top - self.step < FIXING_STEP and left >= expected_seconds(
                    seconds, self.proven, self.top):  # no level just below the top
                self.step = self.top
        elif self.cut - self.proven > 1.5 * FIXING_STEP:
            self.step = (self.proven + self.cut) / 2
        else:
            self.over = True

    def _solve(self, fixing: Fixing, most: float, deadline: float | None) -> Result:
        """CP-SAT over the plans of the level ``most`` kept by ``fixing``: below the best
        plan, first whether there is one at all (`Solver.has_plan`, faster where there
        is none, as at most levels); where there is, the least f and the ``then``
        objectives after it."""
        def limit() -> float | None:
            return None if deadline is None else max(0.01, deadline - time.monotonic())

        began = time.monotonic()
        below = most < self.best
        if below and self.solver.has_plan(self.bounds, restriction=fixing, time_limit=limit(),
                                          workers=self.workers) is False:
            return Result(Status.INFEASIBLE, self.objectives, None, None, None, None, None,
                          time.monotonic() - began)
        return self.solver.solve(
            self.objectives, self.bounds, restriction=fixing,
            stage_effort=LATER_STAGE_EFFORT if len(self.objectives) > 1 else None,
            hint=None if below else self.hint, complete_hint=not below,
            workers=self.workers, time_limit=limit())


def levels(solver: Solver, columns: ColumnGeneration, duals: Duals, best: float,
           hint: Plan | None = None, deadline: float | None = None,
           workers: int | None = None, min_barred: float = 0.0) -> Iterator[Level]:
    """The levels of a `Ladder` climbed until ``deadline`` (`time.monotonic`)."""
    return Ladder(solver, columns, duals, best, hint, workers, min_barred).climb(deadline)
