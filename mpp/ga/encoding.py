"""The paper's six-part chromosome, the space of its valid genes, and random individuals.

A `Chromosome` holds, by position in the instance (task ``t``, UAV ``u``):

1. ``uavs[t]``: the UAVs (indices, ascending, distinct) that perform task t; one per
   ``uavs_required``, so a multi-UAV task holds a vector;
2. ``order``: a permutation of the task indices, the absolute order of the tasks;
3. ``gcs[u]``: the GCS (index) that controls UAV u if it flies;
4. ``profiles[t]``: the flight profile of the leg to t, one per UAV of ``uavs[t]``;
5. ``sensors[t]``: the sensor each UAV of ``uavs[t]`` uses on t, always a valid one;
6. ``returns[u]``: the flight profile of UAV u's return leg.

`GeneSpace` lists the values each gene may take (capable UAVs per task, valid sensors per
task and UAV, profiles per UAV, GCSs per UAV type) and draws random valid chromosomes; the
operators of `mpp.ga.operators` keep every chromosome inside it.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass, field

from deap import base

from mpp.errors import InfeasibleError
from mpp.model import Instance, Plan

Gene = tuple[int, ...]
"""The UAVs of one task (part 1)."""


@dataclass(slots=True, eq=False)
class Chromosome:
    """One individual: the six parts of the paper's encoding and a DEAP fitness."""

    uavs: list[Gene]
    order: list[int]
    gcs: list[int]
    profiles: list[tuple[str, ...]]
    sensors: list[tuple[str, ...]]
    returns: list[str]
    fitness: base.Fitness | None = field(default=None, repr=False)

    def key(self) -> tuple:
        """A hashable summary of the genes (not the fitness), equal for equal genes."""
        return (tuple(self.uavs), tuple(self.order), tuple(self.gcs), tuple(self.profiles),
                tuple(self.sensors), tuple(self.returns))

    def copy(self) -> Chromosome:
        """An independent copy, fitness included."""
        fit = None
        if self.fitness is not None:
            fit = type(self.fitness)()
            if self.fitness.valid:
                fit.values = self.fitness.values
        return Chromosome(list(self.uavs), list(self.order), list(self.gcs),
                          list(self.profiles), list(self.sensors), list(self.returns), fit)


@dataclass(frozen=True, eq=False)
class GeneSpace:
    """The valid values of every gene of ``instance``'s chromosomes.

    Build it with `GeneSpace.from_instance`, which raises `InfeasibleError` when some task
    has fewer capable UAVs than it requires.
    """

    instance: Instance
    capable: tuple[tuple[int, ...], ...]
    """``capable[t]``: the UAVs with at least one sensor that task t accepts."""
    sensors: tuple[tuple[tuple[str, ...], ...], ...]
    """``sensors[t][u]``: the sensors of UAV u that task t accepts (empty if none)."""
    profiles: tuple[tuple[str, ...], ...]
    """``profiles[u]``: the flight profile names of UAV u."""
    gcss: tuple[tuple[int, ...], ...]
    """``gcss[u]``: the GCSs that accept UAV u's type (all GCSs if none does)."""
    required: tuple[int, ...]
    """``required[t]``: how many UAVs task t needs."""

    @classmethod
    def from_instance(cls, instance: Instance) -> GeneSpace:
        """The gene space of ``instance``."""
        sensors = tuple(tuple(instance.capable_sensors(t, u) for u in instance.uavs)
                        for t in instance.tasks)
        capable = tuple(tuple(u for u, s in enumerate(row) if s) for row in sensors)
        required = tuple(t.uavs_required for t in instance.tasks)
        for t, task in enumerate(instance.tasks):
            if len(capable[t]) < required[t]:
                raise InfeasibleError(
                    f"task {task.id!r} needs {required[t]} UAVs but only {len(capable[t])} "
                    f"carry a sensor that a {task.kind} task accepts")
        profiles = tuple(tuple(u.profiles) for u in instance.uavs)
        all_gcss = tuple(range(len(instance.gcss)))
        gcss = tuple(tuple(g for g, gcs in enumerate(instance.gcss) if u.type in gcs.types)
                     or all_gcss for u in instance.uavs)
        return cls(instance, capable, sensors, profiles, gcss, required)

    @property
    def n_tasks(self) -> int:
        """The number of tasks (length of parts 1, 2, 4 and 5)."""
        return len(self.required)

    @property
    def n_uavs(self) -> int:
        """The number of UAVs (length of parts 3 and 6)."""
        return len(self.profiles)

    def random_task_gene(self, t: int, rng: random.Random) -> tuple[Gene, tuple[str, ...],
                                                                     tuple[str, ...]]:
        """Random valid genes of task t in parts 1, 4 and 5."""
        uavs = tuple(sorted(rng.sample(self.capable[t], self.required[t])))
        return (uavs, tuple(rng.choice(self.profiles[u]) for u in uavs),
                tuple(rng.choice(self.sensors[t][u]) for u in uavs))

    def random(self, rng: random.Random) -> Chromosome:
        """A random valid chromosome, drawn with ``rng`` only."""
        genes = [self.random_task_gene(t, rng) for t in range(self.n_tasks)]
        order = list(range(self.n_tasks))
        rng.shuffle(order)
        gcs = [rng.choice(self.gcss[u]) for u in range(self.n_uavs)]
        returns = [rng.choice(self.profiles[u]) for u in range(self.n_uavs)]
        return Chromosome([g[0] for g in genes], order, gcs, [g[1] for g in genes],
                          [g[2] for g in genes], returns)

    def problems(self, ch: Chromosome) -> list[str]:
        """What makes ``ch`` invalid in this space (empty when it is valid)."""
        out: list[str] = []
        n, m = self.n_tasks, self.n_uavs
        if not (len(ch.uavs) == len(ch.profiles) == len(ch.sensors) == n):
            out.append("parts 1, 4 and 5 must have one gene per task")
            return out
        if sorted(ch.order) != list(range(n)):
            out.append(f"order {ch.order} is not a permutation of the tasks")
        if not (len(ch.gcs) == len(ch.returns) == m):
            out.append("parts 3 and 6 must have one gene per UAV")
            return out
        for t in range(n):
            uavs = ch.uavs[t]
            if len(uavs) != self.required[t] or len(set(uavs)) != len(uavs):
                out.append(f"task {t}: {uavs} is not {self.required[t]} distinct UAVs")
            if list(uavs) != sorted(uavs):
                out.append(f"task {t}: UAVs {uavs} are not ascending")
            if len(ch.profiles[t]) != len(uavs) or len(ch.sensors[t]) != len(uavs):
                out.append(f"task {t}: profiles or sensors do not match its UAVs")
                continue
            for u, p, s in zip(uavs, ch.profiles[t], ch.sensors[t], strict=True):
                if u not in self.capable[t]:
                    out.append(f"task {t}: UAV {u} cannot perform it")
                    continue
                if p not in self.profiles[u]:
                    out.append(f"task {t}: UAV {u} has no profile {p!r}")
                if s not in self.sensors[t][u]:
                    out.append(f"task {t}: sensor {s!r} of UAV {u} is not valid")
        for u in range(m):
            if ch.gcs[u] not in self.gcss[u]:
                out.append(f"UAV {u}: GCS {ch.gcs[u]} does not accept its type")
            if ch.returns[u] not in self.profiles[u]:
                out.append(f"UAV {u}: no return profile {ch.returns[u]!r}")
        return out

    def encode(self, plan: Plan) -> Chromosome:
        """The chromosome of ``plan``: decoding it gives back the plan's choices.

        The order is the tasks sorted by start time (ties keep each UAV's sequence), so it
        agrees with every flying UAV's sequence. UAVs that do not fly get their first valid
        GCS and profile. Raises `ValueError` when the plan's choices lie outside the space
        (a UAV that cannot do its task, an unknown sensor or profile...).
        """
        inst = self.instance
        uavs, profiles, sensors = [], [], []
        for task in inst.tasks:
            tp = plan.tasks[task.id]
            items = sorted((inst.uav_index[uid], a) for uid, a in tp.uavs.items())
            uavs.append(tuple(u for u, _ in items))
            profiles.append(tuple(a.profile for _, a in items))
            sensors.append(tuple(a.sensor for _, a in items))
        order = _consistent_order(inst, plan)
        gcs = list(self.gcss[u][0] for u in range(self.n_uavs))
        returns = [self.profiles[u][0] for u in range(self.n_uavs)]
        for uid, up in plan.uavs.items():
            if up.sequence:
                u = inst.uav_index[uid]
                gcs[u] = inst.gcs_index[up.gcs]
                returns[u] = up.return_profile
        ch = Chromosome(uavs, order, gcs, profiles, sensors, returns)
        problems = self.problems(ch)
        if problems:
            raise ValueError("the plan is outside the gene space: " + "; ".join(problems))
        return ch


def _consistent_order(instance: Instance, plan: Plan) -> list[int]:
    """A task order that agrees with every UAV sequence, earliest start first."""
    index = instance.task_index
    succ: dict[int, set[int]] = {t: set() for t in range(len(instance.tasks))}
    indeg = [0] * len(instance.tasks)
    for up in plan.uavs.values():
        seq: Sequence[str] = up.sequence
        for a, b in zip(seq, seq[1:], strict=False):
            ia, ib = index[a], index[b]
            if ib not in succ[ia]:
                succ[ia].add(ib)
                indeg[ib] += 1
    start = [plan.tasks[t.id].start_h for t in instance.tasks]
    ready = sorted((t for t in range(len(indeg)) if indeg[t] == 0), key=lambda t: (start[t], t))
    order: list[int] = []
    while ready:
        t = ready.pop(0)
        order.append(t)
        for nxt in sorted(succ[t]):
            indeg[nxt] -= 1
            if indeg[nxt] == 0:
                ready.append(nxt)
        ready.sort(key=lambda t: (start[t], t))
    if len(order) != len(indeg):  # sequences contradict each other: fall back to start times
        order = sorted(range(len(indeg)), key=lambda t: (start[t], t))
    return order
