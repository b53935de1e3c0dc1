"""Floors: the least value each objective can take, from the CP model's legs, no solve.

Every task t is flown by ``uavs_required`` distinct UAVs, and each of them enters t by
one leg the model keeps (`MissionModel.arcs`: the legs the time network and the UAV's
reach allow), loiters as long as the time network forces, and then flies t for its
duration. A UAV's flight time, distance, fuel and cost are at least the sum over its
tasks of that entering leg and that task, so each total is at least the sum, over
tasks, of the ``uavs_required`` cheapest UAVs' cheapest ways in. The makespan is at
least each task's earliest end plus the shortest way home of a UAV that can fly it
(`reach`: the least time over any path). These floors make the ideal point of a front's
certificate (`mpp.mobb`) non-zero before any sub-solve has finished: at 100 tasks, none
does within a minute. `mpp.cp.relaxation` bounds the summed objectives more tightly,
with an LP.
"""

from __future__ import annotations

from collections import defaultdict

from mpp.cp.model import DEPOT, Arc, MissionModel
from mpp.cp.precheck import reach
from mpp.model import OBJECTIVES

SUMMED = ("flight_time_h", "distance_nm", "fuel_kg", "cost")
"""The objectives that are sums over the UAVs' legs and tasks."""


def leg_values(mission: MissionModel, arc: Arc) -> dict[str, float]:
    """The least each summed objective counts for ``arc``: its leg, and the loiter the
    time network forces before the next task (``wait_units``, less its CP rounding: at
    most a unit for each difference constraint and start offset on the way)."""
    inst = mission.instance
    uav = inst.uavs[arc.u]
    wait_h = max(0, arc.wait_units - len(inst.tasks) - 4) * mission.time_unit_h
    hours = arc.hours + wait_h
    return {
        "flight_time_h": hours,
        "distance_nm": arc.length_nm + uav.loiter.speed_kt * wait_h,
        "fuel_kg": arc.hours * uav.profiles[arc.profile].fuel_rate_kg_h
        + wait_h * uav.loiter.fuel_rate_kg_h,
        "cost": uav.cost_per_h * hours,
    }


def task_values(mission: MissionModel, t: int, u: int) -> dict[str, float]:
    """The least each summed objective counts for UAV u performing task t: at its least
    task speed over its capable sensors, fuel at the loiter rate."""
    inst = mission.instance
    uav, task = inst.uavs[u], inst.tasks[t]
    speed = min(inst.task_speed_kt(uav, s) for s in inst.capable_sensors(task, uav))
    return {
        "flight_time_h": task.duration_h,
        "distance_nm": speed * task.duration_h,
        "fuel_kg": task.duration_h * uav.loiter.fuel_rate_kg_h,
        "cost": uav.cost_per_h * task.duration_h,
    }


def floors(mission: MissionModel) -> dict[str, float]:
    """A lower bound on every objective (real units) over all plans of ``mission``."""
    inst = mission.instance
    geo = inst.geometry
    way_in: dict[tuple[int, int], dict[str, float]] = defaultdict(
        lambda: dict.fromkeys(SUMMED, float("inf")))
    for arc in mission.arcs:
        if arc.j == DEPOT:
            continue
        t = mission.nodes[arc.u][arc.j - 1]
        leg, task = leg_values(mission, arc), task_values(mission, t, arc.u)
        best = way_in[t, arc.u]
        for name in SUMMED:
            best[name] = min(best[name], leg[name] + task[name])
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
