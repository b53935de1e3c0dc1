"""Plans from the route relaxation's columns: the cheapest integer choice of routes,
each UAV's tasks then fixed and the rest (order, timing, profiles, sensors, GCSs) left
to CP-SAT. A choice no plan can fly (the routes leave out the rules across UAVs) gives
CP-SAT's infeasible core over the fixed pairs, which is cut from the next choice (the
choice itself, where no core is proven within `CORE_SECONDS`): a logic-based Benders
loop (Hooker and Ottosson 2003, "Logic-based Benders decomposition", Mathematical
Programming 96).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ortools.sat.python import cp_model

from mpp.cp.columns import ColumnGeneration
from mpp.cp.model import MissionModel
from mpp.cp.solve import Result, Solver, Status, configure
from mpp.cp.symmetry import relabelling

MAX_CHOICES = 30
"""Choices of routes tried at most."""

CORE_SECONDS = 2.0
"""CP-SAT's time (one worker) to find the infeasible core of a choice."""

FLIGHT_STAGE_EFFORT = 0.25
"""A flight's later lexicographic stages may each take this share of the time its first
took (at least `mpp.cp.solve.MIN_STAGE_SECONDS`): with the routes fixed, CP-SAT finds the
fastest timing long before it proves it (t18_s2's shortest choice: distance proven in
0.3 s, then the makespan stage unproven after 30 s at 14.80 h; capped, 1.4 s in all
for 14.30 h; docs/benchmarks.md)."""

PLAN_SECONDS = 10.0
"""The most time a caller spends on one `route_plan` (`mpp.mobb.certificate` for a front's
points, `mpp.cp.solve.optimize` for its plan before the fixing levels)."""

Pair = tuple[int, int]
"""(task, UAV)."""


@dataclass(frozen=True)
class Flies:
    """The plans in which each UAV of ``tasks`` flies exactly its tasks (none, for an
    empty set); the other UAVs are free. Fixed in the model, not assumed, so that the
    presolve drops every other pair (t25_s1's choice of routes is proven optimal in
    6-8 s, against 18-20 s under assumptions)."""

    tasks: Mapping[int, frozenset[int]]

    def apply(self, mission: MissionModel, model: cp_model.CpModel) -> None:
        for (t, u), flown in mission.x.items():
            if u in self.tasks:
                model.add(flown == int(t in self.tasks[u]))


def route_plan(solver: Solver, columns: ColumnGeneration, objectives: Sequence[str],
               bounds: Mapping[str, int], deadline: float, workers: int | None = None
               ) -> Result | None:
    """The lexicographic best plan for ``objectives`` under CP ``bounds`` whose UAVs
    fly the tasks of the cheapest choice of ``columns``' routes in ``objectives[0]``
    (back by the makespan bound, if any) that some plan can fly, its later stages
    capped by `FLIGHT_STAGE_EFFORT`; None if none is found by ``deadline``."""
    mm = solver.mission
    makespan = bounds["makespan_h"] * mm.unit["makespan_h"] if "makespan_h" in bounds else None
    uavs = sorted({u for _, u in mm.x})
    cuts: list[dict[Pair, bool]] = []
    for _ in range(MAX_CHOICES):
        left = deadline - time.monotonic()
        if left <= 0:
            return None
        cover = columns.cover(objectives[0], makespan, cuts, left)
        if cover is None:
            return None
        moves = relabelling(mm.instance, {u: min(tasks) for u, tasks in cover.items()}
                            ) if mm.symmetry_breaking else {}  # the model's order
        back = {new: old for old, new in moves.items()}
        choice = {moves.get(u, u): tasks for u, tasks in cover.items()}
        choice = {u: choice.get(u, frozenset()) for u in uavs}
        result = solver.solve(objectives, bounds, workers=workers, restriction=Flies(choice),
                              stage_effort=FLIGHT_STAGE_EFFORT,
                              time_limit=max(0.01, deadline - time.monotonic()))
        if result.plan is not None:
            return result
        if result.status != Status.INFEASIBLE:  # out of time
            return None
        core = _core(solver, bounds, choice, deadline) or [  # none: the choice's flights
            (t, u) for u, tasks in choice.items() for t in tasks]
        cuts.append({(t, back.get(u, u)): t in choice[u] for t, u in core})
    return None


def _core(solver: Solver, bounds: Mapping[str, int], choice: Mapping[int, frozenset[int]],
          deadline: float) -> list[Pair]:
    """The pairs of ``choice`` (flown or not) in an infeasible core of the mission
    under ``bounds`` ([] when none is proven within `CORE_SECONDS`)."""
    mm = solver.mission
    check = mm.model.clone()
    for name, limit in bounds.items():
        check.add(mm.objective[name] <= limit)
    fixed = {pair: (lit if pair[0] in choice[pair[1]] else ~lit) for pair, lit in mm.x.items()}
    check.add_assumptions(list(fixed.values()))
    cp = cp_model.CpSolver()
    configure(cp, 1, min(CORE_SECONDS, max(0.01, deadline - time.monotonic())))
    cp.parameters.cp_model_presolve = False  # a proof in presolve names no core
    if cp.solve(check) != cp_model.INFEASIBLE:
        return []
    pair_of = {lit.index: pair for pair, lit in fixed.items()}
    variables = (i if i >= 0 else -i - 1 for i in cp.sufficient_assumptions_for_infeasibility())
    return [pair_of[v] for v in variables if v in pair_of]
