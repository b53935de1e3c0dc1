"""The reference routes of a generated mission: fleet, tasks near each UAV's route, order.

Tasks are drawn *for* routes: each flying UAV gets a few tasks its sensors can perform,
placed in a sector around its base and visited in angular order (an out-and-back loop).
Then some MAP tasks get a second MAP-capable UAV. Each route is kept within about three
quarters of its UAV's range, autonomy and fuel on straight legs, so that NFZ detours and
waiting still fit.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

import numpy as np
import shapely

from mpp import catalogue
from mpp.generator.shapes import task_shape
from mpp.generator.theatre import Theatre
from mpp.geo import geodesic_nm
from mpp.model import Point

TYPES = tuple(catalogue.UAV_TYPES)
PREFIX = {"URAV": "R", "MALE": "M", "HALE": "H", "UCAV": "C"}
REACH_NM = {"URAV": 110.0, "MALE": 380.0, "HALE": 450.0, "UCAV": 220.0}
"""How far from its base a UAV's tasks are first drawn (shrunk if the route is too long)."""
MAX_TASKS = {"URAV": 4, "MALE": 6, "HALE": 6, "UCAV": 4}
"""Tasks per route before other UAVs are preferred (exceeded only when all are full)."""
BUDGET = 0.75
"""Share of range, autonomy and max fuel a straight-leg route may use."""
STANDARD_DURATIONS_H = (0.5, 1.0, 1.5)
"""Common task slots: equal durations make the Allen relation ``equals`` possible."""
SMALL_FLEETS = {1: ("HALE",), 2: ("UCAV", "HALE"), 3: ("URAV", "UCAV", "HALE")}
"""Fleets too small for all four types: the ones that still cover every task kind."""


@dataclass
class DraftTask:
    """A task under construction: geometry as written, duration, performers and sensors."""

    kind: str
    geometry_type: str
    coordinates: tuple[Point, ...]
    entry: Point
    exit: Point
    duration_h: float
    sensors: dict[int, str] = field(default_factory=dict)
    """Performing UAV (index) -> sensor; the first key is the UAV it was drawn for."""


@dataclass
class DraftUav:
    """A UAV under construction: type, base, reference GCS and route (task indices)."""

    type: str
    base: np.ndarray
    base_lonlat: Point
    gcs: int
    flying: bool = False
    route: list[int] = field(default_factory=list)


def spec(type_name: str) -> dict:
    return catalogue.UAV_TYPES[type_name]


def capable(type_name: str, kind: str) -> list[str]:
    """The sensors of a UAV type that a task kind accepts."""
    return [s for s in spec(type_name)["sensors"] if s in catalogue.TASK_KINDS[kind]["sensors"]]


def kinds_for(type_name: str) -> list[str]:
    return [k for k in catalogue.TASK_KINDS if capable(type_name, k)]


def task_speed(type_name: str, sensor: str) -> float:
    return min(catalogue.SENSOR_SPEEDS_KT[sensor], spec(type_name)["max_speed_kt"])


def fleet_types(m: int, rng: random.Random) -> list[str]:
    """``m`` UAV types: all four when ``m >= 4``, the rest drawn by weight, shuffled."""
    if m in SMALL_FLEETS:
        types = list(SMALL_FLEETS[m])
    else:
        types = list(TYPES) + rng.choices(TYPES, weights=(35, 25, 15, 25), k=m - len(TYPES))
    rng.shuffle(types)
    return types


def route_estimate(uav: DraftUav, tasks: list[DraftTask], u: int) -> tuple[float, float, float]:
    """Distance, flight time and fuel of ``uav``'s route on straight economy legs."""
    s = spec(uav.type)
    eco, loiter = s["profiles"]["economy"], s["loiter"]
    here, legs, task_nm, task_h = uav.base_lonlat, 0.0, 0.0, 0.0
    for t in uav.route:
        legs += geodesic_nm(here, tasks[t].entry)
        task_h += tasks[t].duration_h
        task_nm += task_speed(uav.type, tasks[t].sensors[u]) * tasks[t].duration_h
        here = tasks[t].exit
    legs += geodesic_nm(here, uav.base_lonlat)
    hours = legs / eco["speed_kt"]
    return (legs + task_nm, hours + task_h,
            hours * eco["fuel_rate_kg_h"] + task_h * loiter["fuel_rate_kg_h"])


def fits(uav: DraftUav, tasks: list[DraftTask], u: int, share: float = BUDGET) -> bool:
    """Whether the straight-leg route uses at most ``share`` of every limit."""
    s = spec(uav.type)
    limits = (s["range_nm"], s["autonomy_h"], s["max_fuel_kg"])
    return all(v <= share * lim for v, lim in zip(route_estimate(uav, tasks, u), limits,
                                                   strict=True))


def allocate(n_tasks: int, types: list[str], rng: random.Random) -> list[int]:
    """How many tasks each flying UAV is drawn with: at least one, about four at most."""
    counts = [1] * len(types)
    for _ in range(n_tasks - len(types)):
        room = [max(0, MAX_TASKS[t] - c) for t, c in zip(types, counts, strict=True)]
        weights = room if any(room) else [1] * len(types)
        counts[rng.choices(range(len(types)), weights=weights)[0]] += 1
    return counts


def draw_kinds(types: list[str], counts: list[int], rng: random.Random) -> list[list[str]]:
    """Task kinds per route, each one its UAV can perform; every kind present if possible."""
    kinds = [[rng.choice(kinds_for(t)) for _ in range(c)] for t, c in zip(types, counts,
                                                                             strict=True)]
    for kind in catalogue.TASK_KINDS:
        total = {k: sum(ks.count(k) for ks in kinds) for k in catalogue.TASK_KINDS}
        if total[kind]:
            continue
        slots = [(u, i) for u, ks in enumerate(kinds) for i, k in enumerate(ks)
                 if kind in kinds_for(types[u]) and total[k] > 1]
        if slots:
            u, i = rng.choice(slots)
            kinds[u][i] = kind
    return kinds


def draw_route(theatre: Theatre, uav: DraftUav, u: int, kinds: list[str],
               tasks: list[DraftTask], rng: random.Random) -> None:
    """Draw ``uav``'s tasks (appended to ``tasks``) and set its route.

    Centres lie in a sector around the base facing the theatre, visited by angle; the
    reach and durations shrink until the route fits the UAV's budget.
    """
    s = spec(uav.type)
    k = len(kinds)
    reach = min(REACH_NM[uav.type], 1.2 * theatre.radius_nm)
    fastest = max(task_speed(uav.type, x) for x in s["sensors"])
    longest = min(2.0, 0.45 * s["autonomy_h"] / k, 0.35 * s["range_nm"] / (k * fastest))
    longest = max(longest, 0.1)
    facing = math.atan2(-uav.base[1], -uav.base[0]) if np.hypot(*uav.base) > 1 else 0.0
    first = len(tasks)
    for _ in range(12):
        del tasks[first:]
        heading = facing + rng.uniform(-1.2, 1.2)
        drawn = []
        for kind in kinds:
            angle = heading + rng.uniform(-1.0, 1.0)
            dist = reach * rng.uniform(0.25, 1.0)
            centre = theatre.clip(uav.base + dist * np.array([math.cos(angle), math.sin(angle)]))
            drawn.append((angle, kind, centre))
        drawn.sort(key=lambda d: d[0])
        for _, kind, centre in drawn:
            duration = _duration(longest, rng)
            gtype, local = task_shape(kind, centre, duration, rng)
            tasks.append(make_task(theatre, kind, gtype, local, duration,
                                   {u: rng.choice(capable(uav.type, kind))}))
        uav.route = list(range(first, len(tasks)))
        if fits(uav, tasks, u):
            return
        reach *= 0.7
        longest = max(0.1, longest * 0.85)


def _duration(longest: float, rng: random.Random) -> float:
    """0.3 h to ``longest`` on a 0.05 h grid; often a standard 0.5, 1 or 1.5 h slot."""
    standard = [d for d in STANDARD_DURATIONS_H if d <= longest]
    if standard and rng.random() < 0.4:
        return rng.choice(standard)
    low = min(0.3, longest)
    return max(0.05, round(0.05 * rng.randint(round(low / 0.05), round(longest / 0.05)), 2))


def make_task(theatre: Theatre, kind: str, gtype: str, local: np.ndarray, duration: float,
              sensors: dict[int, str]) -> DraftTask:
    """A draft task from local vertices; entry and exit as MODEL.md defines them."""
    coords = tuple((float(x), float(y)) for x, y in theatre.lonlat(local))
    if gtype == "Polygon":
        c = shapely.Polygon(coords).centroid
        entry = exit_ = (float(c.x), float(c.y))
    else:
        entry, exit_ = coords[0], coords[-1]
    return DraftTask(kind, gtype, coords, entry, exit_, duration, sensors)


def share_maps(uavs: list[DraftUav], tasks: list[DraftTask], wanted: int,
               rng: random.Random) -> int:
    """Give up to ``wanted`` MAP tasks a second MAP-capable UAV; return how many.

    A UAV takes part in one shared task at most (chains of them would make UAVs wait
    for each other for hours). The partner is one of the three nearest free flying
    MAP-capable UAVs; the task goes where the partner would arrive closest to when the
    owner does, allowing for the detour, provided the routes stay acyclic and the
    partner's budget holds.
    """
    maps = [t for t, task in enumerate(tasks) if task.kind == "MAP"]
    rng.shuffle(maps)
    busy: set[int] = set()
    for t in maps:
        if len(busy) >= 2 * wanted:
            break
        owner = next(iter(tasks[t].sensors))
        if owner in busy:
            continue
        partners = [u for u, x in enumerate(uavs)
                    if x.route and u != owner and u not in busy and capable(x.type, "MAP")]
        partners.sort(key=lambda u: geodesic_nm(uavs[u].base_lonlat, tasks[t].entry))
        arrival = _arrivals(uavs[owner], tasks)[uavs[owner].route.index(t)]
        for u in partners[:3]:
            if _insert(uavs, tasks, u, t, arrival, rng):
                busy |= {owner, u}
                break
    return len(busy) // 2


def _arrivals(uav: DraftUav, tasks: list[DraftTask]) -> list[float]:
    """Rough arrival time at each task of the route: straight economy legs, no waiting."""
    speed = spec(uav.type)["profiles"]["economy"]["speed_kt"]
    here, now, out = uav.base_lonlat, 0.0, []
    for t in uav.route:
        now += geodesic_nm(here, tasks[t].entry) / speed
        out.append(now)
        now += tasks[t].duration_h
        here = tasks[t].exit
    return out


def _insert(uavs: list[DraftUav], tasks: list[DraftTask], u: int, t: int, arrival: float,
            rng: random.Random) -> bool:
    """Insert shared task ``t`` into UAV ``u``'s route, if a position suits it."""
    uav = uavs[u]
    route = uav.route
    speed = spec(uav.type)["profiles"]["economy"]["speed_kt"]
    tasks[t].sensors[u] = rng.choice(capable(uav.type, "MAP"))
    costs = []
    for pos in range(len(route) + 1):
        uav.route = route[:pos] + [t] + route[pos:]
        mismatch = abs(_arrivals(uav, tasks)[pos] - arrival)
        detour = route_estimate(uav, tasks, u)[0] / speed
        costs.append((mismatch + detour, pos))
    for _, pos in sorted(costs):
        uav.route = route[:pos] + [t] + route[pos:]
        if acyclic(uavs) and fits(uav, tasks, u):
            return True
    uav.route = route
    del tasks[t].sensors[u]
    return False


def acyclic(uavs: list[DraftUav]) -> bool:
    """Whether the routes' orders, joined at shared tasks, admit a timing (no cycle)."""
    return topological_order(uavs) is not None


def topological_order(uavs: list[DraftUav]) -> list[int] | None:
    """Task indices in an order every route respects (Kahn's algorithm), None on a cycle."""
    succ: dict[int, set[int]] = {}
    indeg: dict[int, int] = {}
    for uav in uavs:
        for t in uav.route:
            succ.setdefault(t, set())
            indeg.setdefault(t, 0)
        for a, b in zip(uav.route, uav.route[1:], strict=False):
            if b not in succ[a]:
                succ[a].add(b)
                indeg[b] += 1
    ready = sorted(t for t, d in indeg.items() if d == 0)
    order = []
    while ready:
        t = ready.pop(0)
        order.append(t)
        for b in sorted(succ[t]):
            indeg[b] -= 1
            if indeg[b] == 0:
                ready.append(b)
    return order if len(order) == len(indeg) else None
