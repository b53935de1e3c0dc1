"""Symmetry among interchangeable UAVs: which they are, and a plan in the order the model
requires of them.

Two UAVs are interchangeable when they differ in nothing but their id (type, base, fuel,
range, autonomy, cost, speeds, sensors and profiles: `Uav` less ``id``). Swapping two
such UAVs' routes, GCSs, sensors and profiles turns any plan into another with the same
objectives, so a search that meets both wastes its time on the twin. Within each class,
in instance order, `MissionModel` requires each UAV's first task (in instance order) to
come no later than the next UAV's (a UAV that flies nothing counts as last): every plan
has a relabelling that meets it (`canonical`), so no objective value is lost: the usual
ordering of identical vehicles in routing models.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace

from mpp.model import FrozenMap, Instance, Plan, Uav


def interchangeable(instance: Instance) -> list[tuple[int, ...]]:
    """The classes of two or more interchangeable UAVs, as UAV indices in instance order."""
    classes: dict[Uav, list[int]] = {}
    for u, uav in enumerate(instance.uavs):
        classes.setdefault(replace(uav, id=""), []).append(u)
    return [tuple(members) for members in classes.values() if len(members) > 1]


def relabelling(instance: Instance, first_task: Mapping[int, float]) -> dict[int, int]:
    """UAV index -> the index it takes in the order `MissionModel` requires, given the
    flying UAVs' ``first_task`` (least task index); only the UAVs that move."""
    moves: dict[int, int] = {}
    for members in interchangeable(instance):
        ordered = sorted(members, key=lambda u: (first_task.get(u, math.inf), u))
        moves.update({old: new for old, new in zip(ordered, members, strict=True) if old != new})
    return moves


def canonical(instance: Instance, plan: Plan) -> Plan:
    """``plan`` with each class's UAVs relabelled so that their first tasks come in the
    order `MissionModel` requires (the same plan if they already do); its objectives are
    the same."""
    index = instance.task_index

    first_task = {instance.uav_index[uid]: min(index[t] for t in up.sequence)
                  for uid, up in plan.uavs.items() if up.sequence}
    moves = relabelling(instance, first_task)
    if not moves:
        return plan
    rename = {instance.uavs[old].id: instance.uavs[new].id for old, new in moves.items()}
    uavs = FrozenMap({rename.get(uid, uid): up for uid, up in plan.uavs.items()})
    tasks = FrozenMap({tid: replace(tp, uavs=FrozenMap({rename.get(uid, uid): a
                                                        for uid, a in tp.uavs.items()}))
                       for tid, tp in plan.tasks.items()})
    return Plan(tasks, uavs)
