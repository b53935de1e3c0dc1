"""The constraints a generated mission gets from its timed reference routes.

Each one holds for the reference by construction and binds near it: fixed windows are
the reference intervals, dependencies are relations the reference intervals or UAV sets
satisfy, GCS capacity is the reference load (sometimes one more), coverage is the
reference's farthest point plus 3-10 %, fuel and autonomy the reference's need times
1.3-1.6.
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

import numpy as np

from mpp.evaluate import allen_holds
from mpp.generator.routes import TYPES, DraftTask, DraftUav
from mpp.geo import geodesic_nm_many
from mpp.model import ALLEN_RELATIONS, Point

RELATION_WEIGHTS = {"before": 20, "meets": 10, "overlaps": 10, "starts": 8, "during": 10,
                    "finishes": 8, "equals": 6, "same_uav": 14, "diff_uav": 14}
"""How often each dependency type is drawn, among those the reference offers."""


def interval(task: DraftTask, start: float) -> tuple[float, float]:
    """A task's reference interval, its end on the time grid as written in a window."""
    return start, round(start + task.duration_h, 3)


def draw_dependencies(tasks: list[DraftTask], starts: Sequence[float], count: int,
                      rng: random.Random) -> list[tuple[str, int, int]]:
    """``count`` relations ``(type, a, b)`` on distinct task pairs that the reference meets."""
    spans = [interval(t, s) for t, s in zip(tasks, starts, strict=True)]
    holds: dict[str, list[tuple[int, int]]] = {r: [] for r in RELATION_WEIGHTS}
    n = len(tasks)
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            for rel in ALLEN_RELATIONS:
                if allen_holds(rel, spans[a], spans[b]):
                    holds[rel].append((a, b))
            if a < b:
                ua, ub = set(tasks[a].sensors), set(tasks[b].sensors)
                if ua == ub:
                    holds["same_uav"].append((a, b))
                elif not ua & ub:
                    holds["diff_uav"].append((a, b))
    for pairs in holds.values():
        rng.shuffle(pairs)
    used: set[frozenset[int]] = set()
    out: list[tuple[str, int, int]] = []
    while len(out) < count:
        for pairs in holds.values():
            while pairs and frozenset(pairs[-1]) in used:
                pairs.pop()
        offered = [r for r in RELATION_WEIGHTS if holds[r]]
        if not offered:
            break
        rel = rng.choices(offered, weights=[RELATION_WEIGHTS[r] for r in offered])[0]
        a, b = holds[rel].pop()
        used.add(frozenset((a, b)))
        out.append((rel, a, b))
    return out


def coverage_need(gcs: Point, uavs: Sequence[DraftUav], us: Sequence[int],
                  tasks: list[DraftTask], paths: dict[int, list[tuple[Point, ...]]]) -> float:
    """The farthest point (base, path vertex, task point) of UAVs ``us`` from ``gcs``."""
    pts: list[Point] = []
    for u in us:
        pts.append(uavs[u].base_lonlat)
        for path in paths[u]:
            pts.extend(path)
        for t in uavs[u].route:
            pts.extend((*tasks[t].coordinates, tasks[t].entry, tasks[t].exit))
    if not pts:
        return 0.0
    arr = np.asarray(pts, dtype=float)
    return float(geodesic_nm_many(np.repeat([gcs], len(arr), 0), arr).max())


def gcs_entries(positions: Sequence[Point], uavs: Sequence[DraftUav],
                tasks: list[DraftTask], paths: dict[int, list[tuple[Point, ...]]],
                radius_nm: float, rng: random.Random) -> list[dict]:
    """Each GCS: room for its reference UAVs, their types, coverage just beyond their need."""
    out = []
    for g, pos in enumerate(positions):
        us = [u for u, x in enumerate(uavs) if x.route and x.gcs == g]
        types = {uavs[u].type for u in us}
        if not us or rng.random() < 0.4:
            types.add(rng.choice(TYPES))
        need = coverage_need(pos, uavs, us, tasks, paths)
        coverage = (math.ceil(need * rng.uniform(1.03, 1.10)) if us
                    else round(radius_nm * rng.uniform(0.3, 0.6)))
        out.append({"position": list(pos), "max_uavs": max(1, len(us) + int(rng.random() < 0.3)),
                    "types": [t for t in TYPES if t in types], "coverage_nm": coverage})
    return out


def margin(need: float, limit: float, rng: random.Random, decimals: int = 0) -> float:
    """``need`` times 1.3-1.6, rounded up, at most ``limit``."""
    scale = 10 ** decimals
    return min(limit, math.ceil(need * rng.uniform(1.3, 1.6) * scale) / scale)

