"""Why a task cannot be performed: per (task, UAV) necessary conditions, checked first.

Each condition is necessary for any feasible plan, so the CP model may drop a pair that
fails one, and an instance where some task keeps fewer capable UAVs than it needs is
infeasible for a reason that can be said in one sentence.
"""

from __future__ import annotations

from mpp.errors import InfeasibleError
from mpp.evaluate import within_limit
from mpp.model import Instance, Task, Uav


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
    elif not any(geo.point_covered[g, base] and geo.task_covered[g, t]
                 and geo.leg_covered[g, base, entry] and geo.leg_covered[g, exit_, base]
                 for g in gcss):
        reasons.append(f"no GCS accepting {uav.type} covers both its base and the task")
    out_nm, back_nm = geo.length_nm[base, entry], geo.length_nm[exit_, base]
    task_nm = min(instance.task_speed_kt(uav, s) for s in sensors) * task.duration_h
    if not within_limit(out_nm + task_nm + back_nm, uav.range_nm):
        reasons.append(f"the round trip of {out_nm + task_nm + back_nm:.1f} NM exceeds its "
                       f"range {uav.range_nm:g} NM")
    fastest = max(p.speed_kt for p in uav.profiles.values())
    hours = (out_nm + back_nm) / fastest + task.duration_h
    if not within_limit(hours, uav.autonomy_h):
        reasons.append(f"the round trip of {hours:.2f} h exceeds its autonomy "
                       f"{uav.autonomy_h:g} h")
    thriftiest = min(p.fuel_rate_kg_h / p.speed_kt for p in uav.profiles.values())
    fuel = (out_nm + back_nm) * thriftiest + task.duration_h * uav.loiter.fuel_rate_kg_h
    if not within_limit(fuel, uav.fuel_kg):
        reasons.append(f"the round trip needs {fuel:.1f} kg of fuel, it carries "
                       f"{uav.fuel_kg:g} kg")
    if task.fixed and task.window[0] < out_nm / fastest - 1e-6:
        reasons.append(f"it cannot reach the task by {task.window[0]:g} h "
                       f"(needs {out_nm / fastest:.2f} h)")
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
