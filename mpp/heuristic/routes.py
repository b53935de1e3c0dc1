"""The heuristic's working solution: one route per UAV, its timing and its GCS choice.

A `Routes` holds, per UAV, the tasks it flies in order with the profile of the leg to
each, and its return profile. Its start times are those of the GA decoder: the earliest
solution of the plan's temporal network, right-shifted so that every UAV's last task
keeps its earliest start and the others start as late as that allows (no avoidable
loiter). ``latest`` holds, per task, the latest start that keeps every fixed window and
Allen relation satisfiable: insertion checks a new leg against it before timing anew.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from mpp.heuristic.tables import Tables
from mpp.model import Assignment, FrozenMap, Plan, TaskPlan, UavPlan
from mpp.stn import ORIGIN, Network


@dataclass
class Routes:
    """A (partial) solution: which UAV flies which tasks, in which order, how."""

    tables: Tables
    seq: list[list[int]]
    """``seq[u]``: task indices in flight order."""
    leg_profile: dict[tuple[int, int], int]
    """``leg_profile[t, u]``: index into ``tables.profiles[u]`` of the leg to task t."""
    return_profile: list[int]
    crew: list[list[int]]
    """``crew[t]``: the UAVs performing task t so far."""
    earliest: list[float] = field(default_factory=list)
    latest: list[float] = field(default_factory=list)
    start: list[float] = field(default_factory=list)
    figures: list[tuple[float, float, float, float, float]] = field(default_factory=list)
    """Per UAV, `uav_figures` under ``start``."""

    @classmethod
    def empty(cls, tables: Tables, profile: int) -> Routes:
        """No task assigned; every leg and return flown with profile ``profile`` (an
        index into each UAV's profiles sorted slowest first, clamped)."""
        m = tables.uavs
        returns = [min(profile, len(tables.profiles[u]) - 1) for u in range(m)]
        routes = cls(tables, [[] for _ in range(m)], {}, returns, [[] for _ in tables.tau])
        if not routes.retime():
            raise ValueError("the fixed windows and Allen relations contradict each other")
        return routes

    @classmethod
    def from_plan(cls, tables: Tables, plan: Plan) -> Routes | None:
        """The routes of ``plan`` (its sequences and profiles; each UAV uses its
        `Tables.sensor`), or None if they cannot be timed."""
        inst = tables.instance
        routes = cls.empty(tables, 0)
        for uid, up in plan.uavs.items():
            u = inst.uav_index[uid]
            names = [p[0] for p in tables.profiles[u]]
            for pos, tid in enumerate(up.sequence):
                routes.insert(inst.task_index[tid], u, pos,
                              names.index(plan.tasks[tid].uavs[uid].profile))
            routes.return_profile[u] = names.index(up.return_profile)
        return routes if routes.retime() else None

    def copy(self) -> Routes:
        return Routes(self.tables, [list(s) for s in self.seq], dict(self.leg_profile),
                      list(self.return_profile), [list(c) for c in self.crew],
                      list(self.earliest), list(self.latest), list(self.start),
                      list(self.figures))

    # ------------------------------------------------------------------ editing
    def insert(self, t: int, u: int, pos: int, profile: int) -> None:
        """Put task t at position ``pos`` of UAV u's route (timing not updated)."""
        self.seq[u].insert(pos, t)
        self.leg_profile[t, u] = profile
        self.crew[t].append(u)

    def withdraw(self, t: int, u: int) -> None:
        """Take task t out of UAV u's route (timing not updated)."""
        self.seq[u].remove(t)
        del self.leg_profile[t, u]
        self.crew[t].remove(u)

    def remove(self, t: int) -> None:
        """Take task t out of every route that holds it (timing not updated)."""
        for u in list(self.crew[t]):
            self.withdraw(t, u)

    def unassigned(self) -> list[int]:
        """Tasks with fewer UAVs than they require."""
        return [t for t, c in enumerate(self.crew) if len(c) < self.tables.required[t]]

    # ------------------------------------------------------------------- timing
    def leg_h(self, u: int, here: int, t: int, profile: int) -> float:
        """Hours UAV u needs from Geometry point ``here`` to task t's entry."""
        tb = self.tables
        return tb.length[here][tb.entry[t]] / tb.profiles[u][profile][1]

    def edges(self) -> list[tuple[int, int, float]]:
        """The temporal network: ``(i, j, c)`` for ``s_j - s_i >= c`` (i may be `ORIGIN`)."""
        tb = self.tables
        out = list(tb.static_edges)
        for t, s in enumerate(tb.fixed_start):
            if s is not None:
                out += [(ORIGIN, t, s), (t, ORIGIN, -s)]
        for u, seq in enumerate(self.seq):
            here, prev = tb.base[u], ORIGIN
            for t in seq:
                d = self.leg_h(u, here, t, self.leg_profile[t, u])
                out.append((prev, t, d if prev == ORIGIN else tb.tau[prev] + d))
                here, prev = tb.exit[t], t
        return out

    def retime(self) -> bool:
        """Recompute ``earliest``, ``latest`` and ``start``; False if no timing exists."""
        n = self.tables.tasks
        net = Network(n, self.edges())
        early = net.earliest()
        if early is None:
            return False
        self.earliest = early
        self.latest = net.latest([math.inf] * n)
        upper = [math.inf] * n
        for seq in self.seq:
            if seq:
                upper[seq[-1]] = early[seq[-1]]
        shifted = net.latest(upper)
        self.start = [s if math.isfinite(s) else e for s, e in zip(shifted, early, strict=True)]
        self.figures = [self.uav_figures(u) for u in range(len(self.seq))]
        return True

    # ---------------------------------------------------------------- measures
    def uav_figures(self, u: int) -> tuple[float, float, float, float, float]:
        """UAV u's departure, return, flight hours, NM and kg under ``start``."""
        tb, seq = self.tables, self.seq[u]
        if not seq:
            return 0.0, 0.0, 0.0, 0.0, 0.0
        v_loiter, r_loiter = tb.loiter[u]
        here, free, nm, kg, depart = tb.base[u], 0.0, 0.0, 0.0, 0.0
        for k, t in enumerate(seq):
            _, speed, rate = tb.profiles[u][self.leg_profile[t, u]]
            length = tb.length[here][tb.entry[t]]
            dur = length / speed
            s = self.start[t]
            wait = 0.0
            if k == 0:
                depart = s - dur
            else:
                wait = max(0.0, s - free - dur)
            nm += length + tb.task_nm[t, u] + v_loiter * wait
            kg += dur * rate + r_loiter * (tb.tau[t] + wait)
            here, free = tb.exit[t], s + tb.tau[t]
        _, speed, rate = tb.profiles[u][self.return_profile[u]]
        length = tb.length[here][tb.base[u]]
        back = free + length / speed
        return depart, back, back - depart, nm + length, kg + length / speed * rate

    def objectives(self) -> dict[str, float]:
        """The six objectives under ``start`` (what `mpp.evaluate` computes, also for a
        partial solution); the search's guide, while `evaluate` judges its plans."""
        flying = [u for u, s in enumerate(self.seq) if s]
        figures = [self.figures[u] for u in flying]
        hours = sum(f[2] for f in figures)
        cost = sum(self.tables.cost_per_h[u] * self.figures[u][2] for u in flying)
        return {"uavs": float(len(figures)), "flight_time_h": hours,
                "fuel_kg": sum(f[4] for f in figures), "distance_nm": sum(f[3] for f in figures),
                "cost": cost, "makespan_h": max((f[1] for f in figures), default=0.0)}

    def within_limits(self, u: int) -> bool:
        """Whether UAV u's flight time, distance and fuel are within its limits."""
        _, _, hours, nm, kg = self.figures[u]
        return all(v <= lim * (1 + 1e-9) for v, lim in zip((hours, nm, kg),
                                                          self.tables.limits[u], strict=True))

    def route_mask(self, u: int) -> int:
        """The GCSs that may control UAV u given its route (all bits if it stays home)."""
        tb, seq = self.tables, self.seq[u]
        mask, here = tb.gcs_mask[u], tb.base[u]
        for t in seq:
            mask &= tb.leg_mask[here][tb.entry[t]] & tb.task_mask[t]
            here = tb.exit[t]
        return mask & tb.leg_mask[here][tb.base[u]] if seq else mask

    def gcs_choice(self) -> list[int] | None:
        """A GCS per flying UAV within coverage, types and capacities, or None."""
        masks = {u: self.route_mask(u) for u, s in enumerate(self.seq) if s}
        return assign_gcss(masks, self.tables.capacity)

    # ------------------------------------------------------------------ output
    def plan(self) -> Plan:
        """The `Plan` of a complete solution (timed by ``start``)."""
        tb, inst = self.tables, self.tables.instance
        gcs = self.gcs_choice()
        if gcs is None:
            raise ValueError("no GCS assignment")
        tasks = {}
        for t, task in enumerate(inst.tasks):
            tasks[task.id] = TaskPlan(float(self.start[t]), FrozenMap({
                inst.uavs[u].id: Assignment(tb.sensor[t, u],
                                            tb.profiles[u][self.leg_profile[t, u]][0])
                for u in sorted(self.crew[t])}))
        uavs = {inst.uavs[u].id: UavPlan(inst.gcss[gcs[u]].id,
                                         tuple(inst.tasks[t].id for t in seq),
                                         tb.profiles[u][self.return_profile[u]][0])
                for u, seq in enumerate(self.seq) if seq}
        return Plan(FrozenMap(tasks), FrozenMap(uavs))


def assign_gcss(masks: dict[int, int], capacity: list[int]) -> list[int] | None:
    """GCS per UAV (``masks[u]``: allowed GCS bits) within ``capacity``: a bipartite
    b-matching by augmenting paths, most constrained UAVs first; None if none exists."""
    owner: list[list[int]] = [[] for _ in capacity]
    choice: dict[int, int] = {}

    def place(u: int, seen: set[int]) -> bool:
        for g in range(len(capacity)):
            if not masks[u] >> g & 1 or g in seen:
                continue
            seen.add(g)
            if len(owner[g]) < capacity[g]:
                owner[g].append(u)
                choice[u] = g
                return True
            for v in owner[g]:
                if place(v, seen):
                    owner[g].remove(v)
                    owner[g].append(u)
                    choice[u] = g
                    return True
        return False

    for u in sorted(masks, key=lambda u: (masks[u].bit_count(), u)):
        if not place(u, set()):
            return None
    out = [-1] * (max(masks, default=-1) + 1)
    for u, g in choice.items():
        out[u] = g
    return out
