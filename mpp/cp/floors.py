"""Floors: the least value each objective can take, from the CP model's legs, no solve.

Every task t is flown by ``uavs_required`` distinct UAVs, and each of them enters t by
one leg the model keeps (`MissionModel.arcs`: the legs the time network and the UAV's
reach allow) and then flies t for its duration. A UAV's flight time, distance, fuel and
cost are at least the sum over its tasks of that entering leg and that task, so each
total is at least the sum, over tasks, of the ``uavs_required`` cheapest UAVs' cheapest
ways in. The makespan is at least each task's earliest end plus the shortest way home
of a UAV that can fly it (`reach`: the least time over any path). These floors make
the ideal point of a front's certificate (`mpp.mobb`) non-zero before any sub-solve has
finished: at 100 tasks, none does within a minute.
"""

from __future__ import annotations

from collections import defaultdict

from mpp.cp.model import MissionModel
from mpp.cp.precheck import reach
from mpp.model import OBJECTIVES

SUMMED = ("flight_time_h", "distance_nm", "fuel_kg", "cost")


def floors(mission: MissionModel) -> dict[str, float]:
    """A lower bound on every objective (real units) over all plans of ``mission``."""
    inst = mission.instance
    geo = inst.geometry
    way_in: dict[tuple[int, int], dict[str, float]] = defaultdict(
        lambda: dict.fromkeys(SUMMED, float("inf")))
    for arc in mission.arcs:
        t = mission.nodes[arc.u][arc.j - 1]
        uav, task = inst.uavs[arc.u], inst.tasks[t]
        sensors = inst.capable_sensors(task, uav)
        hours = arc.hours + task.duration_h
        cheapest = {
            "flight_time_h": hours,
            "distance_nm": arc.length_nm + task.duration_h * min(
                inst.task_speed_kt(uav, s) for s in sensors),
            "fuel_kg": arc.hours * uav.profiles[arc.profile].fuel_rate_kg_h
            + task.duration_h * uav.loiter.fuel_rate_kg_h,
            "cost": uav.cost_per_h * hours,
        }
        best = way_in[t, arc.u]
        for name, value in cheapest.items():
            best[name] = min(best[name], value)
    by_task: dict[int, list[dict[str, float]]] = defaultdict(list)
    for (t, _), best in way_in.items():
        by_task[t].append(best)
    out = dict.fromkeys(OBJECTIVES, 0.0)
    for t, task in enumerate(inst.tasks):
        for name in SUMMED:
            out[name] += sum(sorted(v[name] for v in by_task[t])[: task.uavs_required])
    flyers_of: dict[int, list[int]] = defaultdict(list)
    for t, u in mission.x:
        flyers_of[t].append(u)
    tables = {u: reach(inst, u).hours for u in {u for _, u in mission.x}}
    for t, task in enumerate(inst.tasks):
        flyers = flyers_of[t]
        if not flyers:
            continue
        start = task.window[0] if task.fixed else min(
            tables[u][geo.base_point[u], geo.entry_point[t]] for u in flyers)
        home = min(tables[u][geo.exit_point[t], geo.base_point[u]] for u in flyers)
        out["makespan_h"] = max(out["makespan_h"], float(start + task.duration_h + home))
    out["uavs"] = float(max((task.uavs_required for task in inst.tasks), default=0))
    return out
