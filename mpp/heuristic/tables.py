"""The instance as plain Python tables for the heuristic's hot loops.

Everything here is read from the validated `Instance` and its shared `Geometry` once;
lists of floats and ints index faster than numpy arrays one scalar at a time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mpp.model import Instance
from mpp.schedule import allen_differences


@dataclass(frozen=True, eq=False)
class Tables:
    """Per task, UAV and point: what insertion and timing need, by index."""

    instance: Instance
    length: list[list[float]]
    """``length[p][q]``: path length in NM between Geometry points p and q."""
    entry: list[int]
    exit: list[int]
    base: list[int]
    tau: list[float]
    required: list[int]
    fixed_start: list[float | None]
    capable: list[tuple[int, ...]]
    """``capable[t]``: UAVs with a sensor for task t whose direct round trip to it is
    within range and autonomy (a heuristic's filter: escorts could shorten a route)."""
    sensor: dict[tuple[int, int], str]
    """The sensor UAV u uses on task t: the slowest accepted one (least task distance)."""
    task_nm: dict[tuple[int, int], float]
    profiles: list[tuple[tuple[str, float, float], ...]]
    """``profiles[u]``: ``(name, speed_kt, fuel_rate_kg_h)``, slowest first."""
    loiter: list[tuple[float, float]]
    limits: list[tuple[float, float, float]]
    """``limits[u]``: autonomy h, range NM, fuel kg."""
    cost_per_h: list[float]
    gcs_mask: list[int]
    """``gcs_mask[u]``: GCSs (bit g) allowing u's type and covering its base."""
    task_mask: list[int]
    """``task_mask[t]``: GCSs covering every checked point of task t."""
    leg_mask: list[list[int]]
    """``leg_mask[p][q]``: GCSs covering every vertex of the path p -> q."""
    capacity: list[int]
    static_edges: tuple[tuple[int, int, float], ...]
    """Allen relations as ``(i, j, c)``: ``s_j - s_i >= c``."""
    same_uav: list[tuple[int, ...]]
    diff_uav: list[tuple[int, ...]]

    @classmethod
    def build(cls, instance: Instance) -> Tables:
        geo = instance.geometry
        n = len(instance.tasks)
        capable: list[tuple[int, ...]] = []
        sensor, task_nm = {}, {}
        length = geo.length_nm
        for t, task in enumerate(instance.tasks):
            ok = []
            for u, uav in enumerate(instance.uavs):
                sensors = instance.capable_sensors(task, uav)
                if not sensors:
                    continue
                base, entry, exit_ = geo.base_point[u], geo.entry_point[t], geo.exit_point[t]
                there_and_back = length[base, entry] + length[exit_, base]
                if not (there_and_back <= uav.range_nm and task.duration_h + there_and_back
                        / max(p.speed_kt for p in uav.profiles.values()) <= uav.autonomy_h):
                    continue
                best = min(sensors, key=lambda s, uav=uav: instance.task_speed_kt(uav, s))
                sensor[t, u] = best
                task_nm[t, u] = instance.task_speed_kt(uav, best) * task.duration_h
                ok.append(u)
            capable.append(tuple(ok))
        bits = [1 << g for g in range(len(instance.gcss))]
        covered = geo.leg_covered
        leg_mask = [[sum(b for g, b in enumerate(bits) if covered[g, p, q])
                     for q in range(len(geo.points))] for p in range(len(geo.points))]
        gcs_mask = [sum(b for g, b in enumerate(bits)
                        if uav.type in instance.gcss[g].types
                        and geo.point_covered[g, geo.base_point[u]])
                    for u, uav in enumerate(instance.uavs)]
        task_mask = [sum(b for g, b in enumerate(bits) if geo.task_covered[g, t])
                     for t in range(n)]
        index = instance.task_index
        static, same, diff = [], [[] for _ in range(n)], [[] for _ in range(n)]
        for dep in instance.dependencies:
            a, b = index[dep.a], index[dep.b]
            if dep.type == "same_uav":
                same[a].append(b)
                same[b].append(a)
            elif dep.type == "diff_uav":
                diff[a].append(b)
                diff[b].append(a)
            else:
                static += allen_differences(dep.type, a, b, instance.tasks[a].duration_h,
                                            instance.tasks[b].duration_h)
        return cls(
            instance=instance, length=[[float(x) for x in row] for row in length],
            entry=[int(p) for p in geo.entry_point], exit=[int(p) for p in geo.exit_point],
            base=[int(p) for p in geo.base_point],
            tau=[t.duration_h for t in instance.tasks],
            required=[t.uavs_required for t in instance.tasks],
            fixed_start=[t.window[0] if t.fixed else None for t in instance.tasks],
            capable=capable, sensor=sensor, task_nm=task_nm,
            profiles=[tuple(sorted(((name, p.speed_kt, p.fuel_rate_kg_h)
                                    for name, p in uav.profiles.items()),
                                   key=lambda x: (x[1], x[0])))
                      for uav in instance.uavs],
            loiter=[(u.loiter.speed_kt, u.loiter.fuel_rate_kg_h) for u in instance.uavs],
            limits=[(u.autonomy_h, u.range_nm, u.fuel_kg) for u in instance.uavs],
            cost_per_h=[u.cost_per_h for u in instance.uavs],
            gcs_mask=gcs_mask, task_mask=task_mask, leg_mask=leg_mask,
            capacity=[g.max_uavs for g in instance.gcss],
            static_edges=tuple(static),
            same_uav=[tuple(x) for x in same], diff_uav=[tuple(x) for x in diff],
        )

    @property
    def tasks(self) -> int:
        return len(self.tau)

    @property
    def uavs(self) -> int:
        return len(self.base)

    def scale_nm(self) -> float:
        """A typical leg length: the mean finite distance from bases to task entries."""
        legs = [self.length[b][e] for b in set(self.base) for e in self.entry]
        finite = [x for x in legs if math.isfinite(x)]
        return max(1.0, sum(finite) / max(1, len(finite)))
