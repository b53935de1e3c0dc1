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

import numpy as np

from mpp.cp.model import DEPOT, MissionModel
from mpp.cp.precheck import reach
from mpp.model import OBJECTIVES

SUMMED = ("flight_time_h", "distance_nm", "fuel_kg", "cost")
"""The objectives that are sums over the UAVs' legs and tasks."""


def leg_values(mission: MissionModel) -> dict[str, np.ndarray]:
    """For each arc of ``mission.arcs`` (in order), the least each summed objective counts
    for it: its leg, and the loiter the time network forces before the next task
    (``wait_units``, less its CP rounding: at most a unit for each difference constraint
    and start offset on the way)."""
    inst, arcs = mission.instance, mission.arcs
    uav = np.array([a.u for a in arcs], dtype=np.int64)
    hours = np.array([a.hours for a in arcs], dtype=float)
    length = np.array([a.length_nm for a in arcs], dtype=float)
    wait_units = np.array([a.wait_units for a in arcs], dtype=float)
    wait_h = np.maximum(0.0, wait_units - len(inst.tasks) - 4) * mission.time_unit_h
    burn = np.array([inst.uavs[a.u].profiles[a.profile].fuel_rate_kg_h for a in arcs],
                    dtype=float)
    loiter_speed = np.array([u.loiter.speed_kt for u in inst.uavs])[uav]
    loiter_burn = np.array([u.loiter.fuel_rate_kg_h for u in inst.uavs])[uav]
    cost_rate = np.array([u.cost_per_h for u in inst.uavs])[uav]
    return {
        "flight_time_h": hours + wait_h,
        "distance_nm": length + loiter_speed * wait_h,
        "fuel_kg": hours * burn + wait_h * loiter_burn,
        "cost": cost_rate * (hours + wait_h),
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
    pairs = list(mission.x)  # (task, UAV)
    row = {pair: k for k, pair in enumerate(pairs)}
    entering = [k for k, arc in enumerate(mission.arcs) if arc.j != DEPOT]
    of_pair = np.array([row[mission.nodes[arc.u][arc.j - 1], arc.u]
                        for arc in (mission.arcs[k] for k in entering)], dtype=np.int64)
    legs = leg_values(mission)
    tasks = [task_values(mission, t, u) for t, u in pairs]
    pairs_of: dict[int, list[int]] = defaultdict(list)
    for k, (t, _) in enumerate(pairs):
        pairs_of[t].append(k)
    out = dict.fromkeys(OBJECTIVES, 0.0)
    for name in SUMMED:  # each (task, UAV): its cheapest way in, then the task
        way_in = np.full(len(pairs), np.inf)
        np.minimum.at(way_in, of_pair, legs[name][entering])
        way_in += np.array([values[name] for values in tasks])
        for t, task in enumerate(inst.tasks):
            ways = np.sort(way_in[pairs_of[t]])
            out[name] += float(ways[np.isfinite(ways)][: task.uavs_required].sum())
    tables = {u: reach(inst, u).hours for u in {u for _, u in mission.x}}
    for t, task in enumerate(inst.tasks):
        flyers = mission.flyers[t]
        if not flyers:
            continue
        start = task.window[0] if task.fixed else min(
            tables[u][geo.base_point[u], geo.entry_point[t]] for u in flyers)
        home = min(tables[u][geo.exit_point[t], geo.base_point[u]] for u in flyers)
        out["makespan_h"] = max(out["makespan_h"], float(start + task.duration_h + home))
    out["uavs"] = float(max((task.uavs_required for task in inst.tasks), default=0))
    return out
