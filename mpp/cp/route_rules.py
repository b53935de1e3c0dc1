"""What one UAV's route must keep in the route relaxation (`mpp.cp.columns`), computed
once and read by both its pricing solvers: CP-SAT's circuit (`columns._Pricing`) and the
ng-route labelling (`mpp.cp.labelling`).

Nodes are 0 (the base) and k + 1 for the UAV's k-th task. Times are CP units, every one
rounded towards the relaxation (a leg's least time floored, less a unit; its most time
ceiled, plus two; a window one unit wider; a least difference between two starts two
units less), and each resource is an integer sum of floored terms against a ceiled
budget. `route_costs` gives what a route's legs, tasks and loiter cost in a summed
objective.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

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
    departure) to the start of j (the return), ``slowest[i, j]`` between two tasks
    the most, at its slowest profile without loiter; ``span`` bounds return less departure;
    ``together`` pairs are flown both or neither, ``exclusive`` pairs not both, and
    ``barred`` tasks not at all (a same-UAV partner u cannot fly)."""

    u: int
    tasks: tuple[int, ...]
    early: tuple[int, ...]
    late: tuple[int, ...]
    apart: dict[tuple[int, int], int]
    least: dict[tuple[int, int], int]
    slowest: dict[tuple[int, int], int]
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
    slow: dict[tuple[int, int], float] = {}
    for arc in mission.arcs_of[u]:
        fastest[arc.i, arc.j] = min(fastest.get((arc.i, arc.j), math.inf), arc.hours)
        slow[arc.i, arc.j] = max(slow.get((arc.i, arc.j), 0.0), arc.hours)
    least, slowest = {}, {}
    for (i, j), hours in fastest.items():
        before = 0.0 if i == DEPOT else inst.tasks[tasks[i - 1]].duration_h
        least[i, j] = math.floor((before + hours) / q) - 1
        if DEPOT not in (i, j):
            slowest[i, j] = math.ceil((before + slow[i, j]) / q) + 2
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
    return RouteRules(u, tasks, early, late, apart, least, slowest,
                      math.ceil(uav.autonomy_h * (1 + LIMIT_TOLERANCE) / q) + 2,
                      tuple(budgets), tuple(together), tuple(exclusive), frozenset(barred),
                      2 * mission.horizon)


class RouteCosts(NamedTuple):
    """What a route of one UAV costs in one summed objective: each leg flown (its
    cheapest profile, loiter aside), each task (less its dual, where given), and each
    CP time unit of loiter."""

    legs: dict[tuple[int, int], float]
    tasks: list[float]
    loiter: float


def loiter_rates(relaxation: RoutingLP, u: int) -> dict[str, float]:
    """What an hour of loiter costs UAV u in each summed objective."""
    uav = relaxation.mission.instance.uavs[u]
    return {"flight_time_h": 1.0, "distance_nm": uav.loiter.speed_kt,
            "fuel_kg": uav.loiter.fuel_rate_kg_h, "cost": uav.cost_per_h}


def route_costs(relaxation: RoutingLP, rules: RouteRules, name: str,
                duals: Sequence[float] | None = None) -> RouteCosts:
    """What each of ``rules``' legs, tasks and loiter units costs a route in ``name``
    (the legs as the routing relaxation's, less the loiter it counts on each leg alone:
    the route's pricing bounds the route's loiter itself), each task less its dual if
    ``duals`` are given."""
    u = rules.u
    legs = {leg: relaxation.flying[u, *leg][name] for leg in rules.least}
    tasks = [relaxation.task_cost[t, u][name] - (0.0 if duals is None else duals[t])
             for t in rules.tasks]
    return RouteCosts(legs, tasks,
                      loiter_rates(relaxation, u)[name] * relaxation.mission.time_unit_h)
