"""From chromosome to `Plan`: the UAV sequences and the schedule of start times.

**Sequences.** UAV u performs the tasks whose part-1 gene contains it, in the order of
part 2, except where the instance forces an order between two of them: fixed windows
(the earlier window first) and ``before``/``meets``/``overlaps`` relations (``a`` first,
since one UAV cannot fly two tasks at once). Those pairs are taken in the forced order and
the rest keep part 2's order (a topological sort that breaks ties by position in part 2;
when part 2 already agrees with the forced pairs the sequence is exactly part 2's order).

**Schedule.** The start times are the variables of a simple temporal network of
difference constraints ``s_j - s_i >= w``: per UAV ``s_1 >= d_1`` (first departure at or
after 0) and ``s_{i+1} >= s_i + tau_i + d_{i+1}`` (no negative loiter); ``s_t >= 0``;
fixed tasks ``s_t = window start``; the Allen relations as difference constraints; one
start per task, so every UAV of a multi-UAV task shares it. With no solution (a positive
cycle) the chromosome is unschedulable and `Decoded.scheduled` is False; the plan is then
timed by the sequences alone so that `evaluate` can name what breaks.

With a solution the decoder takes the *earliest* one (longest paths, Bellman-Ford) and
then *right-shifts*: every task that is not some UAV's last task is pushed as late as the
constraints allow while every UAV's last task keeps its earliest start (the latest
solution under those bounds, which exists because the solutions of difference
constraints form a lattice). What this guarantees, for the chosen sequences, profiles and
sensors:

- every UAV's return time and the makespan are the smallest of any feasible schedule
  (each last task starts at its earliest possible time);
- among the schedules with those smallest return times, every UAV's first task starts as
  late as possible, all at once; since a UAV's flight time, loiter, distance, fuel and
  cost grow with ``s_last - s_first`` only, each of them, and so each of the six
  objectives, is then the smallest possible for every UAV simultaneously.

It does not guarantee optimality over *all* schedules: delaying one UAV's last task can,
through a shared multi-UAV task or an Allen relation, let other UAVs depart later; such
trade-offs (a larger makespan for less loiter) are left out. The limits of rule 7
(autonomy, range, fuel) are not constraints of the network: `evaluate` judges them.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.model import Assignment, FrozenMap, Plan, TaskPlan, UavPlan
from mpp.schedule import allen_differences
from mpp.stn import ORIGIN, Network

_EPS = 1e-9
"""Slack under which a relaxation does not count as an improvement (float noise)."""

Edge = tuple[int, int, float]
"""A difference constraint ``(i, j, w)``: ``s_j >= s_i + w`` (i or j may be `ORIGIN`)."""


@dataclass(frozen=True, slots=True)
class Decoded:
    """A decoded chromosome: its plan and whether the temporal network had a solution."""

    plan: Plan
    scheduled: bool
    sequences: tuple[tuple[int, ...], ...]
    """Per UAV (by index), the task indices it performs, in order."""


class Decoder:
    """Decodes the chromosomes of one `GeneSpace` into plans.

    Parameters
    ----------
    space
        The gene space of the instance.
    right_shift
        Push non-final tasks late to remove loiter (see the module docstring); with False
        the earliest schedule is kept.
    """

    def __init__(self, space: GeneSpace, *, right_shift: bool = True) -> None:
        inst = space.instance
        geo = inst.geometry
        self.space = space
        self.right_shift = right_shift
        n = len(inst.tasks)
        self._n = n
        self._tau = [t.duration_h for t in inst.tasks]
        self._entry = [int(p) for p in geo.entry_point]
        self._exit = [int(p) for p in geo.exit_point]
        self._base = [int(p) for p in geo.base_point]
        self._length = geo.length_nm
        self._speed = [{name: p.speed_kt for name, p in u.profiles.items()} for u in inst.uavs]
        self._task_ids = [t.id for t in inst.tasks]
        self._uav_ids = [u.id for u in inst.uavs]
        self._gcs_ids = [g.id for g in inst.gcss]
        static: list[Edge] = []
        for t, task in enumerate(inst.tasks):
            if task.window is not None:
                static.append((ORIGIN, t, task.window[0]))
                static.append((t, ORIGIN, -task.window[0]))
        precede: set[tuple[int, int]] = set()
        fixed = [t for t, task in enumerate(inst.tasks) if task.window is not None]
        for a in fixed:
            for b in fixed:
                if inst.tasks[a].window[0] < inst.tasks[b].window[0]:
                    precede.add((a, b))
        for dep in inst.dependencies:
            a, b = inst.task_index[dep.a], inst.task_index[dep.b]
            static.extend(allen_differences(dep.type, a, b, self._tau[a], self._tau[b]))
            if dep.type in ("before", "meets", "overlaps"):
                precede.add((a, b))
        self._static = static
        self._precede = precede

    # ------------------------------------------------------------------ sequences
    def sequences(self, ch: Chromosome) -> tuple[tuple[int, ...], ...]:
        """Per UAV, its tasks in the order it flies them (see the module docstring)."""
        pos = [0] * self._n
        for i, t in enumerate(ch.order):
            pos[t] = i
        tasks: list[list[int]] = [[] for _ in self._uav_ids]
        for t in sorted(range(self._n), key=pos.__getitem__):
            for u in ch.uavs[t]:
                tasks[u].append(t)
        return tuple(self._forced_order(seq, pos) for seq in tasks)

    def _forced_order(self, seq: list[int], pos: list[int]) -> tuple[int, ...]:
        """``seq`` (sorted by position) with the forced pairs put in their order."""
        if len(seq) < 2 or not self._precede:
            return tuple(seq)
        members = set(seq)
        succ: dict[int, list[int]] = {t: [] for t in seq}
        indeg = dict.fromkeys(seq, 0)
        for a, b in self._precede:
            if a in members and b in members:
                succ[a].append(b)
                indeg[b] += 1
        if not any(indeg.values()):
            return tuple(seq)
        heap = [(pos[t], t) for t in seq if indeg[t] == 0]
        heapq.heapify(heap)
        out: list[int] = []
        while heap:
            _, t = heapq.heappop(heap)
            out.append(t)
            for b in succ[t]:
                indeg[b] -= 1
                if indeg[b] == 0:
                    heapq.heappush(heap, (pos[b], b))
        return tuple(out) if len(out) == len(seq) else tuple(seq)

    # ------------------------------------------------------------------- schedule
    def _leg_h(self, u: int, here: int, t: int, profile: str) -> float:
        """Duration of UAV u's leg from point ``here`` to task t's entry."""
        return float(self._length[here, self._entry[t]]) / self._speed[u][profile]

    def schedule(self, ch: Chromosome,
                 sequences: tuple[tuple[int, ...], ...]) -> tuple[list[float], bool]:
        """Start times per task and whether the temporal network had a solution."""
        n = self._n
        net = Network(n, list(self._static))
        last: set[int] = set()
        for u, seq in enumerate(sequences):
            if not seq:
                continue
            here = self._base[u]
            prev = ORIGIN
            for t in seq:
                k = ch.uavs[t].index(u)
                d = self._leg_h(u, here, t, ch.profiles[t][k])
                net.at_least(t, prev, d if prev == ORIGIN else self._tau[prev] + d)
                prev, here = t, self._exit[t]
            last.add(seq[-1])
        early = net.earliest()
        if early is None:
            return _fallback(net.edges, n), False
        if not self.right_shift:
            return early, True
        upper = [early[t] if t in last else math.inf for t in range(n)]
        late = net.latest(upper)
        return [late[t] if math.isfinite(late[t]) else early[t] for t in range(n)], True

    # --------------------------------------------------------------------- decode
    def __call__(self, ch: Chromosome) -> Decoded:
        """Decode ``ch`` into a plan with its schedule."""
        seqs = self.sequences(ch)
        starts, ok = self.schedule(ch, seqs)
        inst = self.space.instance
        tasks = {}
        for t, tid in enumerate(self._task_ids):
            window = inst.tasks[t].window
            start = window[0] if ok and window is not None else max(starts[t], 0.0)
            tasks[tid] = TaskPlan(start, FrozenMap({
                self._uav_ids[u]: Assignment(s, p)
                for u, p, s in zip(ch.uavs[t], ch.profiles[t], ch.sensors[t], strict=True)
            }))
        uavs = {
            self._uav_ids[u]: UavPlan(self._gcs_ids[ch.gcs[u]],
                                      tuple(self._task_ids[t] for t in seq), ch.returns[u])
            for u, seq in enumerate(seqs) if seq
        }
        return Decoded(Plan(FrozenMap(tasks), FrozenMap(uavs)), ok, seqs)


def _fallback(edges: list[Edge], n: int) -> list[float]:
    """Times for an unschedulable chromosome: n rounds of relaxation from 0, then stop."""
    dist = [0.0] * (n + 1)  # index n is the origin
    for _ in range(n + 1):
        for i, j, w in edges:
            i, j = (n if i == ORIGIN else i), (n if j == ORIGIN else j)
            if j != n and dist[i] + w > dist[j]:
                dist[j] = dist[i] + w
    return dist[:n]
