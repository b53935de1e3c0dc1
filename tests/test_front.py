"""`mpp.front`: dominance and the non-dominated filter on hand-made points."""

from __future__ import annotations

import pytest

from mpp.front import Front, covers, dominates, nondominated
from mpp.model import FrozenMap, Plan

NOISE = 1e-10
"""A relative difference below `mpp.front.FLOAT_NOISE` (1e-9): rounding, not a trade-off."""


@pytest.mark.parametrize(("a", "b", "expected"), [
    ((1, 2), (2, 3), True),          # better in both
    ((1, 3), (2, 3), True),          # better in one, tied in the other
    ((2, 3), (2, 3), False),         # equal: no dominance either way
    ((1, 4), (2, 3), False),         # a trade-off
    ((2, 3), (1, 3), False),         # worse in one
    ((1, 2, 3), (1, 2, 4), True),    # three objectives, better in the last only
    ((1, 2, 3), (1, 3, 2), False),   # three objectives, a trade-off
    ((0.0, -1.0), (0.0, 0.0), True),  # negative values
    ((100.0, 5.0 - 5.0 * NOISE), (100.0, 5.0), False),  # better by noise only
    ((100.0 * (1 + NOISE), 4.0), (100.0, 5.0), True),   # worse by noise, better for real
])
def test_dominates(a, b, expected):
    """``a`` dominates ``b`` iff no worse everywhere and better somewhere, differences
    under 1e-9 relative counting as none."""
    assert dominates(a, b) is expected


def test_covers_is_weak_dominance_up_to_float_noise():
    """An equal point, or one above by float noise only, is covered but not dominated;
    a point better in one objective and worse in the other is not covered."""
    assert covers((1.0, 2.0), (1.0, 2.0)) and not dominates((1.0, 2.0), (1.0, 2.0))
    assert covers((1.0, 2.0 + 1e-12), (1.0, 2.0))
    assert not covers((1.0, 2.0 + 1e-6), (1.0, 2.0))
    assert not covers((1.0, 3.0), (2.0, 2.0))


def test_nondominated_keeps_the_front_sorted_by_vector():
    """Dominated points go; the kept indices come sorted by their vectors."""
    points = [(3, 1), (2, 2), (2.5, 2.5), (1, 3), (4, 4), (1, 5)]
    assert nondominated(points) == [3, 1, 0]


def test_nondominated_keeps_one_of_duplicates_and_of_float_noise():
    """Equal vectors, or vectors equal up to 1e-9 relative, are one point."""
    points = [(2.0, 2.0), (1.0, 3.0), (2.0, 2.0), (1.0 * (1 + NOISE), 3.0 * (1 - NOISE))]
    kept = nondominated(points)
    assert len(kept) == 2
    assert sorted(round(points[i][0], 6) for i in kept) == [1.0, 2.0]


def test_nondominated_ties_in_one_objective():
    """Of points tied in the first objective only the best in the second survives, and
    a point tied with a front point in one objective and better in the other replaces it."""
    points = [(1, 5), (1, 4), (2, 4), (2, 3), (3, 3)]
    assert [points[i] for i in nondominated(points)] == [(1, 4), (2, 3)]


def test_nondominated_three_objectives():
    """In three objectives a point can be on the front without being best in any
    objective; dominated points go, noise-equal points are one."""
    points = [(1, 2, 3), (3, 2, 1), (2, 2, 2), (2, 3, 2), (1, 2, 3 * (1 + NOISE)),
              (3, 3, 3), (2, 1, 4)]
    assert sorted(points[i] for i in nondominated(points)) == [
        (1, 2, 3), (2, 1, 4), (2, 2, 2), (3, 2, 1)]


def test_nondominated_of_nothing_and_of_one():
    """No points give no front; one point is its own front."""
    assert nondominated([]) == []
    assert nondominated([(5.0, 5.0)]) == [0]


def test_front_from_plans_drops_dominated_and_repeated_plans():
    """`Front.from_plans` keeps each kept vector's plan, in the filter's order."""
    plans = [Plan(FrozenMap({}), FrozenMap({})) for _ in range(4)]
    evaluated = [({"a": 2.0, "b": 1.0}, plans[0]), ({"a": 3.0, "b": 3.0}, plans[1]),
                 ({"a": 1.0, "b": 2.0}, plans[2]), ({"a": 2.0, "b": 1.0}, plans[3])]
    front = Front.from_plans("x", ("a", "b"), "test", True, evaluated)
    assert front.points == ((1.0, 2.0), (2.0, 1.0))
    assert front.plans[0] is plans[2] and front.plans[1] in (plans[0], plans[3])
    assert len(front) == 2 and front.objectives == ("a", "b")
