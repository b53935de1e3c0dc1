"""Selection: NSGA-II survival (DEAP's, or DEAP's crowding over moocore's ranking) and the
roulette wheel over the mu best."""

from __future__ import annotations

import random
from collections.abc import Sequence
from itertools import accumulate
from operator import attrgetter
from typing import TypeVar

import numpy as np
from deap import tools

T = TypeVar("T")

SORTS = ("standard", "log", "moocore")
"""The non-dominated sorts `sel_nsga2` offers."""


def sel_nsga2(individuals: Sequence[T], k: int, nd: str = "moocore") -> list[T]:
    """NSGA-II selection of ``k`` individuals, best first.

    ``nd`` is DEAP's ``'standard'`` or ``'log'`` non-dominated sort (`tools.selNSGA2`), or
    ``'moocore'``: moocore's Pareto ranking, then DEAP's crowding distance, which selects
    the same individuals as ``'standard'`` (front by front, the last one by crowding).
    """
    if nd in ("standard", "log"):
        return tools.selNSGA2(list(individuals), k, nd=nd)
    if nd != "moocore":
        raise ValueError(f"unknown non-dominated sort {nd!r} (known: {', '.join(SORTS)})")
    import moocore

    values = np.array([ind.fitness.wvalues for ind in individuals], dtype=float)
    ranks = moocore.pareto_rank(-values)  # wvalues are maximised
    fronts: list[list[T]] = []
    chosen = 0
    for r in range(int(ranks.max()) + 1 if len(ranks) else 0):
        front = [ind for ind, rank in zip(individuals, ranks, strict=True) if rank == r]
        fronts.append(front)
        chosen += len(front)
        if chosen >= k:
            break
    for front in fronts:
        tools.emo.assignCrowdingDist(front)
    out = [ind for front in fronts[:-1] for ind in front]
    if fronts:
        last = sorted(fronts[-1], key=attrgetter("fitness.crowding_dist"), reverse=True)
        out.extend(last[: k - len(out)])
    return out


def sel_roulette_ranked(ranked: Sequence[T], k: int, rng: random.Random) -> list[T]:
    """Roulette wheel over ``ranked`` (best first) with linear rank weights.

    The i-th best of n gets weight ``n - i``: the scalar fitness a roulette wheel needs,
    which a multi-objective fitness lacks, is the NSGA-II order.
    """
    n = len(ranked)
    cum = list(accumulate(range(n, 0, -1)))
    return rng.choices(list(ranked), cum_weights=cum, k=k)
