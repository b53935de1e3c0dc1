"""Why a task cannot be performed: per (task, UAV) necessary conditions, checked first.

Each condition is necessary for any feasible plan, so the CP model may drop a pair that
fails one, and an instance where some task keeps fewer capable UAVs than it needs is
infeasible for a reason that can be said in one sentence.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from mpp.errors import InfeasibleError
from mpp.evaluate import within_limit
from mpp.model import Instance, Task, Uav


@dataclass(frozen=True)
class Reach:
    """Least hours, NM and kg of fuel for one UAV between any two points of the Geometry.

    Routes may pass through tasks the UAV can perform, each costing its duration (and the
    task's distance and fuel): a UAV flying an escort moves from the line's entry to its
    exit in the task's duration, so a route through tasks can beat the direct path.
    """

    hours: np.ndarray
    nm: np.ndarray
    kg: np.ndarray


@lru_cache(maxsize=32)
def reach(instance: Instance, u: int) -> Reach:
    """The `Reach` of UAV ``u`` (Floyd-Warshall over legs and task traversals)."""
    geo, uav = instance.geometry, instance.uavs[u]
    fastest = max(p.speed_kt for p in uav.profiles.values())
    thriftiest = min(p.fuel_rate_kg_h / p.speed_kt for p in uav.profiles.values())
    tables = [geo.length_nm / fastest, geo.length_nm.copy(), geo.length_nm * thriftiest]
    for t, task in enumerate(instance.tasks):
        sensors = instance.capable_sensors(task, uav)
        if not sensors:
            continue
        i, j = geo.entry_point[t], geo.exit_point[t]
        through = (task.duration_h,
                   min(instance.task_speed_kt(uav, s) for s in sensors) * task.duration_h,
                   uav.loiter.fuel_rate_kg_h * task.duration_h)
        for table, cost in zip(tables, through, strict=True):
            table[i, j] = min(table[i, j], cost)
    for table in tables:
        for k in range(len(table)):
            np.minimum(table, table[:, k : k + 1] + table[k : k + 1, :], out=table)
    return Reach(*tables)


def pair_obstacles(instance: Instance, task: Task, uav: Uav) -> list[str]:
    """The reasons ``uav`` can never perform ``task`` (empty: it may)."""
    geo = instance.geometry
    t, u = instance.task_index[task.id], instance.uav_index[uav.id]
    sensors = instance.capable_sensors(task, uav)
    if not sensors:
        return [f"no sensor for {task.kind} (has {', '.join(uav.sensors) or 'none'})"]
    base, entry, exit_ = geo.base_point[u], geo.entry_point[t], geo.exit_point[t]
    reasons = []
    gcss = [g for g, gcs in enumerate(instance.gcss) if uav.type in gcs.types]
    if not gcss:
        reasons.append(f"no GCS accepts type {uav.type}")
    elif not any(geo.point_covered[g, base] and geo.task_covered[g, t] for g in gcss):
        reasons.append(f"no GCS accepting {uav.type} covers both its base and the task")
    r = reach(instance, u)
    task_nm = min(instance.task_speed_kt(uav, s) for s in sensors) * task.duration_h
    nm = r.nm[base, entry] + task_nm + r.nm[exit_, base]
    if not within_limit(nm, uav.range_nm):
        reasons.append(f"the round trip of {nm:.1f} NM exceeds its range {uav.range_nm:g} NM")
    hours = r.hours[base, entry] + task.duration_h + r.hours[exit_, base]
    if not within_limit(hours, uav.autonomy_h):
        reasons.append(f"the round trip of {hours:.2f} h exceeds its autonomy "
                       f"{uav.autonomy_h:g} h")
    fuel = r.kg[base, entry] + task.duration_h * uav.loiter.fuel_rate_kg_h + r.kg[exit_, base]
    if not within_limit(fuel, uav.fuel_kg):
        reasons.append(f"the round trip needs {fuel:.1f} kg of fuel, it carries "
                       f"{uav.fuel_kg:g} kg")
    if task.fixed and task.window[0] < r.hours[base, entry] - 1e-6:
        reasons.append(f"it cannot reach the task by {task.window[0]:g} h "
                       f"(needs {r.hours[base, entry]:.2f} h)")
    return reasons


def capable_uavs(instance: Instance, task: Task) -> list[Uav]:
    """The UAVs that pass every necessary condition for ``task``."""
    return [u for u in instance.uavs if not pair_obstacles(instance, task, u)]


def precheck(instance: Instance) -> None:
    """Raise `InfeasibleError` naming a task that too few UAVs can ever perform."""
    for task in instance.tasks:
        capable = capable_uavs(instance, task)
        if len(capable) < task.uavs_required:
            why = "; ".join(f"{u.id}: {', '.join(pair_obstacles(instance, task, u))}"
                            for u in instance.uavs if u not in capable)
            raise InfeasibleError(
                f"task {task.id} needs {task.uavs_required} UAV(s) but only "
                f"{len(capable)} can perform it ({why})")
