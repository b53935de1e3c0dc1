"""The paper's crossover and mutation operators, each drawing from an explicit ``rng``.

Crossover (`cx_chromosome`): a 2-point crossover of parts 1, 4 and 5 with shared cut
points (a task's UAVs, profiles and sensors travel together, so multi-UAV sizes and sensor
validity survive), PMX on the order (part 2), and another 2-point crossover, with its own
cut points, of parts 3 and 6. Mutation (`mut_chromosome`): a uniform mutation of the same
task genes in parts 1, 4 and 5 (redrawn from the gene space), an insert mutation of the
order, and a uniform mutation of parts 3 and 6. Not in the paper: `mut_swap_uavs`, which
exchanges the roles of two UAVs (a move the one-gene mutations can only make through
several worse intermediate plans). Operators modify their arguments in place and return
them, as DEAP's do; none touches the global `random`.
"""

from __future__ import annotations

import random
from collections.abc import MutableSequence

from mpp.ga.encoding import Chromosome, GeneSpace


def _two_cut_points(size: int, rng: random.Random) -> tuple[int, int]:
    """Two distinct cut points ``0 < a < b <= size`` (DEAP's cxTwoPoint convention)."""
    a = rng.randint(1, size)
    b = rng.randint(1, size - 1)
    if b >= a:
        b += 1
    else:
        a, b = b, a
    return a, b


def _swap_slices(a: int, b: int, *pairs: tuple[MutableSequence, MutableSequence]) -> None:
    """Swap ``x[a:b]`` and ``y[a:b]`` for every pair ``(x, y)``."""
    for x, y in pairs:
        x[a:b], y[a:b] = y[a:b], x[a:b]


def cx_two_point_tasks(ind1: Chromosome, ind2: Chromosome,
                       rng: random.Random) -> tuple[Chromosome, Chromosome]:
    """2-point crossover of parts 1, 4 and 5 with the same cut points for all three."""
    size = len(ind1.uavs)
    if size >= 2:
        a, b = _two_cut_points(size, rng)
        _swap_slices(a, b, (ind1.uavs, ind2.uavs), (ind1.profiles, ind2.profiles),
                     (ind1.sensors, ind2.sensors))
    return ind1, ind2


def cx_two_point_uavs(ind1: Chromosome, ind2: Chromosome,
                      rng: random.Random) -> tuple[Chromosome, Chromosome]:
    """2-point crossover of parts 3 (GCS) and 6 (return profile), shared cut points."""
    size = len(ind1.gcs)
    if size >= 2:
        a, b = _two_cut_points(size, rng)
        _swap_slices(a, b, (ind1.gcs, ind2.gcs), (ind1.returns, ind2.returns))
    return ind1, ind2


def cx_pmx_order(ind1: Chromosome, ind2: Chromosome,
                 rng: random.Random) -> tuple[Chromosome, Chromosome]:
    """Partially matched crossover (PMX) of the order permutations."""
    ind1.order, ind2.order = pmx(ind1.order, ind2.order, rng)
    return ind1, ind2


def pmx(p1: list[int], p2: list[int], rng: random.Random) -> tuple[list[int], list[int]]:
    """PMX of two permutations of ``range(n)``: new children, the parents untouched.

    Each child takes the other parent's segment between two cut points and keeps its own
    values elsewhere, replacing a duplicate through the segment's mapping.
    """
    size = len(p1)
    if size < 2:
        return list(p1), list(p2)
    a, b = _two_cut_points(size, rng)

    def child(keep: list[int], give: list[int]) -> list[int]:
        out = list(keep)
        out[a:b] = give[a:b]
        mapping = {give[i]: keep[i] for i in range(a, b)}
        for i in (*range(a), *range(b, size)):
            v = keep[i]
            while v in mapping:
                v = mapping[v]
            out[i] = v
        return out

    return child(p1, p2), child(p2, p1)


def cx_chromosome(ind1: Chromosome, ind2: Chromosome,
                  rng: random.Random) -> tuple[Chromosome, Chromosome]:
    """The paper's crossover: the three operators above, one after the other."""
    cx_two_point_tasks(ind1, ind2, rng)
    cx_pmx_order(ind1, ind2, rng)
    cx_two_point_uavs(ind1, ind2, rng)
    return ind1, ind2


def mut_uniform_tasks(ind: Chromosome, space: GeneSpace, rng: random.Random,
                      indpb: float) -> tuple[Chromosome]:
    """Uniform mutation of parts 1, 4 and 5: each task's genes with probability ``indpb``.

    A mutated task has one of its UAV slots redrawn among the capable UAVs not already in
    the task (possibly the same UAV), with a new profile and a new valid sensor for it, so
    the task keeps its size, distinct UAVs and valid sensors.
    """
    for t in range(space.n_tasks):
        if rng.random() >= indpb:
            continue
        uavs = list(ind.uavs[t])
        k = rng.randrange(len(uavs))
        others = set(uavs[:k] + uavs[k + 1:])
        u = rng.choice([c for c in space.capable[t] if c not in others])
        set_slot(ind, t, k, u, rng.choice(space.profiles[u]), rng.choice(space.sensors[t][u]))
    return (ind,)


def mut_insert_order(ind: Chromosome, rng: random.Random) -> tuple[Chromosome]:
    """Insert mutation: pick two positions and move the second value next to the first."""
    n = len(ind.order)
    if n >= 2:
        i, j = rng.sample(range(n), 2)
        value = ind.order.pop(j)
        ind.order.insert(i + 1 if i < j else i, value)
    return (ind,)


def mut_uniform_uavs(ind: Chromosome, space: GeneSpace, rng: random.Random,
                     indpb: float) -> tuple[Chromosome]:
    """Uniform mutation of parts 3 and 6: each UAV's GCS and return profile redrawn
    with probability ``indpb``."""
    for u in range(space.n_uavs):
        if rng.random() < indpb:
            ind.gcs[u] = rng.choice(space.gcss[u])
        if rng.random() < indpb:
            ind.returns[u] = rng.choice(space.profiles[u])
    return (ind,)


def mut_chromosome(ind: Chromosome, space: GeneSpace, rng: random.Random,
                   indpb: float | None = None) -> tuple[Chromosome]:
    """The paper's mutation: the three operators above; ``indpb`` defaults to one
    gene per part on average (``1 / n_tasks`` for the task parts, ``1 / n_uavs`` for the
    UAV parts); the order gets one insert move."""
    mut_uniform_tasks(ind, space, rng, indpb if indpb is not None else 1 / space.n_tasks)
    mut_insert_order(ind, rng)
    mut_uniform_uavs(ind, space, rng, indpb if indpb is not None else 1 / space.n_uavs)
    return (ind,)


def mut_swap_uavs(ind: Chromosome, space: GeneSpace, rng: random.Random) -> tuple[Chromosome]:
    """Swap the roles of two random UAVs (`swap_uav_roles`), profiles and sensors that
    the other UAV lacks drawn with ``rng``."""
    if space.n_uavs < 2:
        return (ind,)
    u, v = rng.sample(range(space.n_uavs), 2)
    return (swap_uav_roles(ind, space, u, v, rng),)


def swap_uav_roles(ind: Chromosome, space: GeneSpace, u: int, v: int,
                   rng: random.Random | None = None) -> Chromosome:
    """Swap the roles of UAVs u and v: every task that one of them performs (and the
    other does not, and can) goes to the other, with the same profile and sensor where
    still valid (else random valid ones, or the first valid ones without ``rng``); their
    return profiles are swapped when both have them. Tasks the other UAV cannot perform
    stay where they are."""
    for t in range(space.n_tasks):
        uavs = list(ind.uavs[t])
        if (u in uavs) == (v in uavs):
            continue
        old, new = (u, v) if u in uavs else (v, u)
        if new not in space.capable[t]:
            continue
        k = uavs.index(old)
        profile, sensor = ind.profiles[t][k], ind.sensors[t][k]
        if profile not in space.profiles[new]:
            profile = rng.choice(space.profiles[new]) if rng else space.profiles[new][0]
        if sensor not in space.sensors[t][new]:
            sensor = rng.choice(space.sensors[t][new]) if rng else space.sensors[t][new][0]
        set_slot(ind, t, k, new, profile, sensor)
    ru, rv = ind.returns[u], ind.returns[v]
    if ru in space.profiles[v] and rv in space.profiles[u]:
        ind.returns[u], ind.returns[v] = rv, ru
    return ind


def set_slot(ind: Chromosome, t: int, k: int, u: int, profile: str, sensor: str) -> None:
    """Make slot ``k`` of task ``t`` ``(u, profile, sensor)`` and sort the task's slots by
    UAV again (in place)."""
    uavs, profiles, sensors = list(ind.uavs[t]), list(ind.profiles[t]), list(ind.sensors[t])
    uavs[k], profiles[k], sensors[k] = u, profile, sensor
    slots = sorted(range(len(uavs)), key=uavs.__getitem__)
    ind.uavs[t] = tuple(uavs[i] for i in slots)
    ind.profiles[t] = tuple(profiles[i] for i in slots)
    ind.sensors[t] = tuple(sensors[i] for i in slots)
