"""What one UAV's route must keep in the route relaxation (`mpp.cp.columns`), computed
once and read by both its pricing solvers: CP-SAT's circuit (`columns._Pricing`) and the
ng-route labelling (`mpp.cp.labelling`).

Nodes are 0 (the base) and k + 1 for the UAV's k-th task. Times are CP units, every one
rounded towards the relaxation (a leg's least time floored, less a unit; a window one
unit wider; a least difference between two starts two units less), and each resource
is an integer sum of floored terms against a ceiled budget.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mpp.cp.model import DEPOT
from mpp.cp.relaxation import RoutingLP
from mpp.evaluate import LIMIT_TOLERANCE

RESOURCES = ("flight_time_h", "distance_nm", "fuel_kg")
"""The summed values a UAV's limits bound: autonomy, range and fuel."""


@dataclass(frozen=True)
class Budget:
    """One resource of a route: what each leg and each task spends, and the most it may
    spend in all."""

    legs: dict[tuple[int, int], int]
    tasks: tuple[int, ...]
    most: int


@dataclass(frozen=True)
class RouteRules:
    """UAV ``u``'s route rules: ``tasks[k]`` is node k + 1; ``early``/``late`` bound
    each task's start; ``apart[a, b]`` is the least ``start[b] - start[a]`` of two of
    its tasks (positions) where the time network asks more than their windows;
    ``least[i, j]`` is the least time of leg i -> j from the start of i (the base's
    departure) to the start of j (the return); ``span`` bounds return less departure;
    ``together`` pairs are flown both or neither, ``exclusive`` pairs not both, and
    ``barred`` tasks not at all (a same-UAV partner u cannot fly)."""

    u: int
    tasks: tuple[int, ...]
    early: tuple[int, ...]
    late: tuple[int, ...]
    apart: dict[tuple[int, int], int]
    least: dict[tuple[int, int], int]
    span: int
    budgets: tuple[Budget, ...]
    together: tuple[tuple[int, int], ...]
    exclusive: tuple[tuple[int, int], ...]
    barred: frozenset[int]
    horizon: int


def route_rules(relaxation: RoutingLP, u: int) -> RouteRules:
    """UAV u's route rules in ``relaxation``'s mission (its least leg values)."""
    mission = relaxation.mission
    inst, q, n = mission.instance, mission.time_unit_h, len(mission.instance.tasks)
    tasks = tuple(mission.nodes[u])
    diff = mission.min_diff
    if diff is None:
        early, late = (0,) * len(tasks), (mission.horizon + 1,) * len(tasks)
    else:
        early = tuple(max(0, int(diff[n, t]) - 1) for t in tasks)
        late = tuple(int(-diff[t, n]) + 1 for t in tasks)
    apart = {}
    if diff is not None:
        for a, ta in enumerate(tasks):
            for b, tb in enumerate(tasks):
                if a != b and diff[ta, tb] > diff[ta, n] + diff[n, tb]:
                    apart[a, b] = int(diff[ta, tb]) - 2
    fastest: dict[tuple[int, int], float] = {}
    for arc in mission.arcs_of[u]:
        fastest[arc.i, arc.j] = min(fastest.get((arc.i, arc.j), math.inf), arc.hours)
    least = {}
    for (i, j), hours in fastest.items():
        before = 0.0 if i == DEPOT else inst.tasks[tasks[i - 1]].duration_h
        least[i, j] = math.floor((before + hours) / q) - 1
    uav = inst.uavs[u]
    budgets = []
    for name, limit in zip(RESOURCES, (uav.autonomy_h, uav.range_nm, uav.fuel_kg), strict=True):
        scale = 1e6 / max(limit, 1e-9)
        budgets.append(Budget(
            {leg: math.floor(scale * relaxation.cheapest[u, *leg][name]) for leg in least},
            tuple(math.floor(scale * relaxation.task_cost[t, u][name]) for t in tasks),
            math.ceil(scale * limit * (1 + LIMIT_TOLERANCE))))
    position = {t: k for k, t in enumerate(tasks)}
    together, exclusive, barred = [], [], set()
    for dep in inst.dependencies:
        if dep.type not in ("same_uav", "diff_uav"):
            continue
        a, b = (position.get(inst.task_index[t]) for t in (dep.a, dep.b))
        if dep.type == "diff_uav" and a is not None and b is not None:
            exclusive.append((a, b))
        elif dep.type == "same_uav":
            if a is not None and b is not None:
                together.append((a, b))
            elif a is not None or b is not None:  # the other is not u's
                barred.add(b if a is None else a)
    return RouteRules(u, tasks, early, late, apart, least,
                      math.ceil(uav.autonomy_h * (1 + LIMIT_TOLERANCE) / q) + 2,
                      tuple(budgets), tuple(together), tuple(exclusive), frozenset(barred),
                      2 * mission.horizon)
