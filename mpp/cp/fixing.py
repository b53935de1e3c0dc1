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
from collections.abc import Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import NamedTuple

from ortools.sat.python import cp_model

from mpp.cp.columns import PRICING_THREADS, ColumnGeneration, Duals
from mpp.cp.model import MissionModel
from mpp.cp.solve import Result, Solver, Status
from mpp.cp.symmetry import interchangeable
from mpp.model import Plan

FIX_EFFORT = 0.5
"""CP-SAT's deterministic time for the bound of one (task, UAV) pair."""

FIX_SHARE = 0.3
"""Share of `levels`' time for the pairs' bounds (`through_bounds`, shared by the
levels)."""

FIXING_STEP = 0.0025
"""The first level of `levels` above the relaxation's bound (relative)."""


@dataclass(frozen=True)
class Fixing:
    """What every plan with ``duals.name`` at most ``most`` (real units) keeps: none
    of the ``barred`` (task, UAV) pairs, every UAV of ``flying`` in the air, and each
    UAV's route cut."""

    duals: Duals
    most: float
    barred: frozenset[tuple[int, int]]
    flying: frozenset[int]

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


def through_bounds(columns: ColumnGeneration, duals: Duals, deadline: float = math.inf,
                   effort: float = FIX_EFFORT) -> dict[tuple[int, int], float]:
    """(task, UAV) -> a lower bound on the reduced cost under ``duals`` of the UAV's
    routes through the task (`_Pricing.least_visiting`; one solve for interchangeable
    UAVs), for the pairs reached by ``deadline`` (`time.monotonic`). They do not depend
    on the level a `Fixing` is for."""
    twins = {u: members for members in interchangeable(columns.relaxation.mission.instance)
             for u in members}
    groups = [twins.get(u, (u,)) for u in columns.flyers if twins.get(u, (u,))[0] == u]
    jobs = [(group, k) for group in groups if group[0] in duals.least
            for k in range(len(columns.pricing(group[0]).tasks))]  # built before the threads

    def bound(job: tuple[tuple[int, ...], int]) -> dict[tuple[int, int], float]:
        group, k = job
        if time.monotonic() >= deadline:
            return {}
        pricing = columns.pricing(group[0])
        least = pricing.least_visiting(duals.name, duals.tasks, k, effort, duals.back_by)
        return {(pricing.tasks[k], u): least for u in group}

    with ThreadPoolExecutor(PRICING_THREADS) as pool:
        return {pair: least for found in pool.map(bound, jobs) for pair, least in found.items()}


def fix(mission: MissionModel, duals: Duals, through: Mapping[tuple[int, int], float],
        most: float) -> Fixing:
    """The `Fixing` of the plans with ``duals.name`` at most ``most``, from the pairs'
    ``through`` bounds (`through_bounds`; a pair without one stays open)."""
    delta = most - duals.bound
    m = {u: min(0.0, duals.least[u] + duals.charge[u]) for u in duals.least}
    twins = {u: members for members in interchangeable(mission.instance) for u in members}
    threshold = {u: max(m[w] + delta - duals.charge[w] for w in twins.get(u, (u,)))
                 for u in m}
    barred = frozenset(pair for pair, least in through.items()
                       if least > threshold[pair[1]] + 1e-6 * (1 + abs(least)))
    flying = frozenset(u for u in m if -m[u] > delta and u not in twins)
    return Fixing(duals, most, barred, flying)


class Level(NamedTuple):
    """One level of `levels`: CP-SAT's ``result`` over the plans of f at most ``most``
    with the `Fixing` (``barred`` pairs of it) in ``seconds``, and what it proves,
    ``bound``: every plan has f >= bound."""

    most: float
    bound: float
    result: Result
    barred: int
    seconds: float


def levels(solver: Solver, columns: ColumnGeneration, duals: Duals, best: float,
           hint: Plan | None = None, deadline: float | None = None,
           workers: int | None = None, min_barred: float = 0.0) -> Iterator[Level]:
    """CP-SAT minimises ``duals.name`` over the plans of the mission at most a level,
    fixed and cut by `Fixing`. The level starts `FIXING_STEP` (relative) above the
    duals' bound L and doubles its distance to L while CP-SAT proves it has no plan, up
    to ``best``, the value of a known plan (``hint``, hinted at that level): a proof
    there makes it the optimum. A level with a plan, proven or cut short by
    ``deadline`` (`time.monotonic`), is the last. The fewer plans a level keeps, the
    more pairs it bars, so the low levels are proven fast where L is close to the
    optimum. Nothing is solved if the first level bars fewer than ``min_barred`` of
    the (task, UAV) pairs: there CP-SAT rarely proves a level (`docs/benchmarks.md`)."""
    def left() -> float:
        return math.inf if deadline is None else max(0.0, deadline - time.monotonic())

    began = time.monotonic()
    through = through_bounds(columns, duals, time.monotonic() + FIX_SHARE * left())
    step = FIXING_STEP
    while left() > 0:
        most = min(best, duals.bound + step * abs(duals.bound))
        fixing = fix(solver.mission, duals, through, most)
        if step == FIXING_STEP and len(fixing.barred) < min_barred * len(solver.mission.x):
            return
        result = solver.solve((duals.name,), fixing=fixing, hint=hint if most >= best else None,
                              complete_hint=most >= best, workers=workers,
                              time_limit=None if deadline is None else max(0.01, left()))
        # a plan above the level is above its bound too: the bound holds for every plan,
        # as L does (a level cut short at once may prove less)
        if result.status == Status.INFEASIBLE:
            bound = most
        else:
            bound = max(duals.bound, min(most, -math.inf if result.bound is None
                                         else result.bound))
        yield Level(most, bound, result, len(fixing.barred), time.monotonic() - began)
        began = time.monotonic()
        if result.status != Status.INFEASIBLE or most >= best:
            return
        step *= 2
