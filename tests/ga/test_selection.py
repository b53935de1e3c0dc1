"""Selection: NSGA-II survival and the rank-weighted roulette wheel, on hand-made fitnesses."""

from __future__ import annotations

import random
from collections import Counter
from dataclasses import dataclass

import pytest

from mpp.ga._creator import fitness_class
from mpp.ga.selection import SORTS, sel_nsga2, sel_roulette_ranked


@dataclass(eq=False)
class Ind:
    """An individual as DEAP selection sees it: a name and a minimising fitness."""

    name: str
    fitness: object


def population() -> list[Ind]:
    """Front 1: a, b, c (b in the middle); front 2: d, e, f (e in the middle, f nearer
    to d than to nothing); front 3: g (dominated by e)."""
    values = {"a": (1, 9), "b": (5, 5), "c": (9, 1),
              "d": (3, 10), "e": (6, 7), "f": (10, 3), "g": (7, 8)}
    out = []
    for name, v in values.items():
        fit = fitness_class(2)()
        fit.values = v
        out.append(Ind(name, fit))
    return out


@pytest.mark.parametrize("nd", SORTS)
@pytest.mark.parametrize(("k", "expected"), [
    (3, {"a", "b", "c"}),                  # exactly the first front
    (5, {"a", "b", "c", "d", "f"}),        # plus front 2's extremes (infinite crowding)
    (6, {"a", "b", "c", "d", "e", "f"}),   # two whole fronts
    (7, {"a", "b", "c", "d", "e", "f", "g"}),
])
def test_nsga2_takes_fronts_in_order_and_the_last_by_crowding(nd, k, expected):
    """Whole fronts first; of the front that does not fit, the least crowded; every
    non-dominated sort selects the same individuals."""
    chosen = sel_nsga2(population(), k, nd=nd)
    assert len(chosen) == k and {ind.name for ind in chosen} == expected


def test_nsga2_lists_earlier_fronts_first():
    """The moocore path returns the first front before the second."""
    names = [ind.name for ind in sel_nsga2(population(), 6)]
    assert set(names[:3]) == {"a", "b", "c"} and set(names[3:]) == {"d", "e", "f"}


def test_nsga2_rejects_an_unknown_sort():
    """An unknown non-dominated sort is a ValueError naming it."""
    with pytest.raises(ValueError, match="'fast'"):
        sel_nsga2(population(), 3, nd="fast")


def test_roulette_weights_follow_the_rank():
    """The i-th best of n is drawn with probability (n - i) / (n (n + 1) / 2): 0.4, 0.3,
    0.2 and 0.1 for four individuals."""
    ranked = ["best", "second", "third", "worst"]
    draws = 20000
    counts = Counter(sel_roulette_ranked(ranked, draws, random.Random(3)))
    for name, share in zip(ranked, (0.4, 0.3, 0.2, 0.1), strict=True):
        assert abs(counts[name] / draws - share) < 0.01
