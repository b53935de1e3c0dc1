"""The judge of MODEL.md: `evaluate(instance, plan)` checks the seven rule families and
computes the six objectives and a per-UAV timeline. Every solver's plans pass through it.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from mpp.model import ALLEN_CONDITIONS, OBJECTIVES, FrozenMap, Instance, Plan, Uav

TIME_TOLERANCE_H = 1e-6
"""Equalities and timing rules hold within this many hours (MODEL.md)."""
LIMIT_TOLERANCE = 1e-6
"""Limits (autonomy, range, fuel) hold within this relative tolerance (MODEL.md)."""


@dataclass(frozen=True, slots=True)
class Violation:
    """A broken rule: its number in MODEL.md (1-7), a sentence, and the elements named."""

    rule: int
    message: str
    elements: tuple[str, ...]

    def __str__(self) -> str:
        return f"rule {self.rule}: {self.message}"


@dataclass(frozen=True, slots=True)
class Leg:
    """A flight between two points: to a task (``task`` set) or home (``task`` None)."""

    task: str | None
    profile: str
    depart_h: float
    arrive_h: float
    length_nm: float
    fuel_kg: float
    from_point: int
    to_point: int


@dataclass(frozen=True, slots=True)
class Visit:
    """One task as one UAV performs it, with the loiter that precedes it."""

    task: str
    sensor: str
    loiter_h: float
    start_h: float
    end_h: float
    distance_nm: float
    fuel_kg: float


@dataclass(frozen=True, slots=True)
class Timeline:
    """What one flying UAV does, leg by leg, and its totals."""

    uav: str
    departure_h: float
    legs: tuple[Leg, ...]
    visits: tuple[Visit, ...]
    return_h: float
    flight_time_h: float
    distance_nm: float
    fuel_kg: float
    cost: float


@dataclass(frozen=True, slots=True)
class Evaluation:
    """The verdict on a plan. ``objectives`` is None when the plan cannot be timed."""

    feasible: bool
    violations: tuple[Violation, ...]
    objectives: FrozenMap[str, float] | None
    timelines: FrozenMap[str, Timeline]


def allen_holds(relation: str, a: tuple[float, float], b: tuple[float, float],
                eps: float = TIME_TOLERANCE_H) -> bool:
    """Whether intervals ``a = (s_a, e_a)`` and ``b`` satisfy an Allen relation."""
    value = {"start_a": a[0], "end_a": a[1], "start_b": b[0], "end_b": b[1]}
    for lhs, op, rhs in ALLEN_CONDITIONS[relation]:
        gap = value[lhs] - value[rhs]
        if gap > eps or (op == "==" and gap < -eps):
            return False
    return True


def within_limit(value: float, limit: float) -> bool:
    """``value <= limit`` within MODEL.md's relative tolerance."""
    return value <= limit * (1 + LIMIT_TOLERANCE) + 1e-9


def evaluate(instance: Instance, plan: Plan) -> Evaluation:
    """Judge ``plan`` against every rule of MODEL.md and compute its objectives."""
    violations: list[Violation] = []

    def bad(rule: int, message: str, *elements: str) -> None:
        violations.append(Violation(rule, message, elements))

    flying = {u: p for u, p in plan.uavs.items() if p.sequence}
    _check_assignments(instance, plan, flying, bad)
    _check_gcss(instance, plan, flying, bad)
    timelines: dict[str, Timeline] = {}
    timeable = True
    for uid, uplan in flying.items():
        timeline = _timeline(instance, plan, instance.uav(uid), uplan.sequence,
                             uplan.return_profile, bad)
        if timeline is None:
            timeable = False
        else:
            timelines[uid] = timeline
    _check_dependencies(instance, plan, bad)

    objectives = None
    if timeable:
        objectives = FrozenMap(dict(zip(OBJECTIVES, (
            float(len(timelines)),
            sum(t.flight_time_h for t in timelines.values()),
            sum(t.fuel_kg for t in timelines.values()),
            sum(t.distance_nm for t in timelines.values()),
            sum(t.cost for t in timelines.values()),
            max((t.return_h for t in timelines.values()), default=0.0),
        ), strict=False)))
    return Evaluation(not violations, tuple(violations), objectives, FrozenMap(timelines))


def _check_assignments(instance: Instance, plan: Plan, flying: dict, bad) -> None:
    """Rules 1 and 2: who performs each task, when it starts, with which sensor."""
    for task in instance.tasks:
        tp = plan.tasks.get(task.id)
        if tp is None:
            bad(1, f"task {task.id} is not planned", task.id)
            continue
        if len(tp.uavs) != task.uavs_required:
            bad(1, f"task {task.id} has {len(tp.uavs)} UAVs, needs {task.uavs_required}",
                task.id)
        if tp.start_h < -TIME_TOLERANCE_H:
            bad(1, f"task {task.id} starts at {tp.start_h:g} h < 0", task.id)
        if task.fixed and abs(tp.start_h - task.window[0]) > TIME_TOLERANCE_H:
            bad(1, f"fixed task {task.id} starts at {tp.start_h:g} h, "
                f"not at its window start {task.window[0]:g} h", task.id)
        for uid, a in tp.uavs.items():
            uav = instance.uav(uid)
            if uid not in flying or task.id not in flying[uid].sequence:
                bad(1, f"UAV {uid} is assigned task {task.id} but its sequence lacks it",
                    task.id, uid)
            if a.sensor not in instance.capable_sensors(task, uav):
                bad(2, f"sensor {a.sensor} of UAV {uid} cannot perform {task.kind} task "
                    f"{task.id} (UAV sensors: {', '.join(uav.sensors)})", task.id, uid)
            if a.profile not in uav.profiles:
                bad(2, f"UAV {uid} has no flight profile {a.profile} (leg to {task.id})",
                    task.id, uid)
    for uid, up in flying.items():
        for tid in up.sequence:
            tp = plan.tasks.get(tid)
            if tp is not None and uid not in tp.uavs:
                bad(1, f"UAV {uid} lists task {tid} in its sequence but is not assigned it",
                    tid, uid)
        if up.return_profile not in instance.uav(uid).profiles:
            bad(2, f"UAV {uid} has no flight profile {up.return_profile} (return)", uid)


def _check_gcss(instance: Instance, plan: Plan, flying: dict, bad) -> None:
    """Rule 3: each flying UAV's GCS allows its type, has room and covers its flight."""
    load: Counter[str] = Counter()
    for uid, up in flying.items():
        uav = instance.uav(uid)
        if up.gcs not in instance.gcs_index:
            bad(3, f"UAV {uid} names an unknown GCS {up.gcs}", uid)
            continue
        g = instance.gcs_index[up.gcs]
        gcs = instance.gcss[g]
        load[gcs.id] += 1
        if uav.type not in gcs.types:
            bad(3, f"GCS {gcs.id} does not accept type {uav.type} of UAV {uid}", gcs.id, uid)
        if not _covered(instance, g, uid, up.sequence):
            bad(3, f"UAV {uid} leaves the {gcs.coverage_nm:g} NM coverage of GCS {gcs.id}",
                gcs.id, uid)
    for gid, n in load.items():
        limit = instance.gcs(gid).max_uavs
        if n > limit:
            bad(3, f"GCS {gid} controls {n} UAVs, more than its {limit}", gid)


def _covered(instance: Instance, g: int, uid: str, sequence: tuple[str, ...]) -> bool:
    """Whether GCS ``g`` covers the base, every path vertex and every task point."""
    geo = instance.geometry
    base = int(geo.base_point[instance.uav_index[uid]])
    if not geo.point_covered[g, base]:
        return False
    here = base
    for tid in sequence:
        t = instance.task_index[tid]
        if not (geo.leg_covered[g, here, geo.entry_point[t]] and geo.task_covered[g, t]):
            return False
        here = int(geo.exit_point[t])
    return bool(geo.leg_covered[g, here, base])


def _timeline(instance: Instance, plan: Plan, uav: Uav, sequence: tuple[str, ...],
              return_profile: str, bad) -> Timeline | None:
    """Rules 4 and 7 for one UAV; None when the plan lacks what timing needs."""
    geo = instance.geometry
    base = int(geo.base_point[instance.uav_index[uav.id]])
    ret = uav.profiles.get(return_profile)
    steps = []
    for tid in sequence:
        tp = plan.tasks.get(tid)
        a = tp.uavs.get(uav.id) if tp is not None else None
        if a is None or a.profile not in uav.profiles or a.sensor not in instance.sensor_speeds_kt:
            return None
        steps.append((instance.task(tid), tp.start_h, a))
    if ret is None:
        return None
    # Loading guarantees every leg a capable UAV needs; an incapable one may lack a path.
    here = base
    for task, _, _ in steps:
        t = instance.task_index[task.id]
        if math.isinf(geo.length_nm[here, geo.entry_point[t]]):
            bad(4, f"UAV {uav.id} has no path around the NFZs to {task.id}", uav.id, task.id)
            return None
        here = int(geo.exit_point[t])
    if math.isinf(geo.length_nm[here, base]):
        bad(4, f"UAV {uav.id} has no path around the NFZs back to its base", uav.id)
        return None

    legs: list[Leg] = []
    visits: list[Visit] = []
    here, free_at = base, 0.0
    distance = fuel = 0.0
    departure = 0.0
    for i, (task, start, a) in enumerate(steps):
        t = instance.task_index[task.id]
        entry = int(geo.entry_point[t])
        prof = uav.profiles[a.profile]
        length = float(geo.length_nm[here, entry])
        dur = length / prof.speed_kt
        if i == 0:
            departure = depart = start - dur
            loiter = 0.0
            if depart < -TIME_TOLERANCE_H:
                bad(4, f"UAV {uav.id} would have to depart at {depart:.4f} h < 0 "
                    f"to reach {task.id}", uav.id, task.id)
        else:
            depart = free_at
            loiter = start - free_at - dur
            if loiter < -TIME_TOLERANCE_H:
                bad(4, f"UAV {uav.id} reaches {task.id} {-loiter:.4f} h after its start",
                    uav.id, task.id)
            loiter = max(loiter, 0.0)
        leg_fuel = dur * prof.fuel_rate_kg_h
        legs.append(Leg(task.id, a.profile, depart, depart + dur, length, leg_fuel, here, entry))
        speed = instance.task_speed_kt(uav, a.sensor)
        end = start + task.duration_h
        task_nm = speed * task.duration_h + uav.loiter.speed_kt * loiter
        task_fuel = uav.loiter.fuel_rate_kg_h * (task.duration_h + loiter)
        visits.append(Visit(task.id, a.sensor, loiter, start, end, task_nm, task_fuel))
        distance += length + task_nm
        fuel += leg_fuel + task_fuel
        here, free_at = int(geo.exit_point[t]), end

    length = float(geo.length_nm[here, base])
    dur = length / ret.speed_kt
    legs.append(Leg(None, return_profile, free_at, free_at + dur, length,
                    dur * ret.fuel_rate_kg_h, here, base))
    distance += length
    fuel += dur * ret.fuel_rate_kg_h
    return_h = free_at + dur
    flight_time = return_h - departure
    for what, value, limit in (("flight time", flight_time, uav.autonomy_h),
                               ("distance", distance, uav.range_nm),
                               ("fuel", fuel, uav.fuel_kg)):
        if not within_limit(value, limit):
            bad(7, f"UAV {uav.id}'s {what} {value:.3f} exceeds its limit {limit:g}", uav.id)
    return Timeline(uav.id, departure, tuple(legs), tuple(visits), return_h, flight_time,
                    distance, fuel, uav.cost_per_h * flight_time)


def _check_dependencies(instance: Instance, plan: Plan, bad) -> None:
    """Rules 5 and 6: Allen relations on task intervals, same/different UAV sets."""
    for dep in instance.dependencies:
        pa, pb = plan.tasks.get(dep.a), plan.tasks.get(dep.b)
        if pa is None or pb is None:
            continue
        if dep.type == "same_uav":
            if set(pa.uavs) != set(pb.uavs):
                bad(6, f"same_uav: {dep.a} and {dep.b} have different UAVs", dep.a, dep.b)
        elif dep.type == "diff_uav":
            if set(pa.uavs) & set(pb.uavs):
                bad(6, f"diff_uav: {dep.a} and {dep.b} share a UAV", dep.a, dep.b)
        else:
            ia = (pa.start_h, pa.start_h + instance.task(dep.a).duration_h)
            ib = (pb.start_h, pb.start_h + instance.task(dep.b).duration_h)
            if not allen_holds(dep.type, ia, ib):
                bad(5, f"{dep.a} {dep.type} {dep.b} does not hold: "
                    f"[{ia[0]:g}, {ia[1]:g}] vs [{ib[0]:g}, {ib[1]:g}]", dep.a, dep.b)
