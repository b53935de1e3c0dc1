"""The search region (local upper bounds) and the lower bound set, against definitions."""

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mpp.mobb.region import (
    INF,
    LowerBoundSet,
    beaten,
    cap_to_lift,
    certified_gap,
    first_excess,
    inside,
    point_bound,
    split,
)

points3 = st.lists(st.tuples(*[st.integers(0, 6)] * 3), min_size=1, max_size=8)
points2 = st.lists(st.tuples(*[st.integers(0, 9)] * 2), min_size=1, max_size=8)


def _bounds(points):
    bounds = [(INF,) * len(points[0])]
    for p in points:
        bounds = split(bounds, p)
    return bounds


@given(st.one_of(points2, points3))
def test_local_upper_bounds_describe_the_undominated_region(points):
    """z lies below some local upper bound exactly when no point is <= z (the search
    region of Klamroth, Lacour and Vanderpooten), on a grid around the points."""
    bounds = _bounds(points)
    for z in itertools.product(range(-1, 11), repeat=len(points[0])):
        undominated = not any(all(a <= b for a, b in zip(p, z, strict=True)) for p in points)
        assert undominated == any(inside(z, u) for u in bounds), (z, bounds)


@given(st.one_of(points2, points3))
def test_local_upper_bounds_are_not_redundant(points):
    """No bound's box lies inside another's."""
    bounds = _bounds(points)
    for u, v in itertools.permutations(bounds, 2):
        assert not all(a <= b for a, b in zip(u, v, strict=True)), (u, v)


def test_split_of_one_point_in_three_dimensions():
    """By hand: the point (1, 2, 3) leaves the three half-spaces below it."""
    assert sorted(split([(INF,) * 3], (1, 2, 3))) == [
        (1, INF, INF), (INF, 2, INF), (INF, INF, 3)]


plans = st.lists(st.tuples(*[st.integers(1, 30)] * 3), min_size=1, max_size=12)
regions = st.lists(st.tuples(st.integers(1, 31), st.integers(1, 31),
                             st.booleans(), st.booleans()), max_size=6)


@given(plans, regions, st.data())
def test_lower_bound_set_covers_every_plan_and_bounds_the_gap(plans, regions, data):
    """Statements true of a set of plans ("with f2 <= a and f3 <= b, f1 >= the least
    f1 there", possibly weakened) leave every plan above a corner, and the certified
    gap of any subset of the plans is at least the epsilon it needs."""
    lower = LowerBoundSet(tuple(min(p[i] for p in plans) for i in range(3)))
    for a, b, weaken, infinite in regions:
        inside_plans = [p[0] for p in plans if p[1] <= a and p[2] <= b]
        least = min(inside_plans, default=float("inf") if infinite else 100)
        lower.cut((None, a, b), least - 1 if weaken and least < 100 else least)
    for p in plans:
        assert any(all(x >= c for x, c in zip(p, corner, strict=True))
                   for corner in lower.corners), (p, lower.corners)
    front = data.draw(st.lists(st.sampled_from(plans), min_size=1, max_size=4))
    gap = certified_gap(front, lower.corners)
    assert gap is not None
    needed = max(min(max((a - b) / b for a, b in zip(f, p, strict=True)) for f in front)
                 for p in plans)
    assert gap >= needed - 1e-12


def test_gap_by_hand():
    """Corners (10, 4) and (12, 2); the front {(11, 4), (12, 3)}: the first corner
    needs 10 % (11 against 10), the second 50 % (3 against 2) or more."""
    assert certified_gap([(11, 4), (12, 3)], [(10, 4), (12, 2)]) == 0.5
    assert certified_gap([(11, 4)], [(0, 4)]) is None


def test_point_bound_by_hand():
    """Corners (10, 4) and (12, 2): below the point (13, 3) only (12, 2) lies in the
    second objective, so a plan no worse than it in makespan has f1 >= 12."""
    assert point_bound((13, 3), [(10, 4), (12, 2)]) == 12
    assert point_bound((13, 5), [(10, 4), (12, 2)]) == 10
    assert point_bound((9, 5), [(10, 4)]) == 9  # the point itself is a plan


def STEP(f2: float) -> float:
    """A cap 1e-3 below a point's f2."""
    return f2 * (1 - 1e-3)


def test_cap_to_lift_balances_the_two_corners_a_cap_leaves():
    """Front (100, 10), (120, 5) against the corner (90, 4): the gap is 1/3, set by
    (120, 5). The front's end is 1/9 above the corners, so capped just below 10 the
    bound is expected at 120 / (10/9) = 108: corners (108, 4) and (90, 9.99), gaps 1/4
    and 1/9. Capped just below 5 nothing is expected under the cap: 1/3 stays. The first
    cap is chosen, unless it was tried or is not below ``below``; no cap lies above a
    corner at the front's largest makespan."""
    assert cap_to_lift([(100, 10), (120, 5)], [(90, 4)], STEP) == pytest.approx(9.99)
    for left in ({"tried": [9.99]}, {"below": 9.99}):
        assert cap_to_lift([(100, 10), (120, 5)], [(90, 4)], STEP,
                           **left) == pytest.approx(4.995)
    assert cap_to_lift([(100, 10), (120, 5)], [(90, 4)], STEP, below=4.995) is None
    assert cap_to_lift([(100, 10)], [(90, 10)], STEP) is None
    assert cap_to_lift([], [(90, 4)], STEP) is None


def test_first_excess_by_hand():
    """Ideal f1 90, front (100, 10), (120, 5) against the corner (90, 4): the least f1 is
    1/9 over the ideal, the gap 1/3 ((120, 5) at the corner), and the cap below 10 with a
    bound of 108 lowers the gap to 1/4. The front (100, 3) alone: its gap is its 1/9,
    and caps leave it there."""
    front = [(100, 10), (120, 5)]
    assert first_excess(front, 90) == pytest.approx(1 / 9)
    assert certified_gap(front, [(90, 4)]) == pytest.approx(1 / 3)
    lower = LowerBoundSet((90, 4))
    lower.cut((None, 9.99), 108)
    assert certified_gap(front, lower.corners) == pytest.approx(0.25)
    assert certified_gap([(100, 3)], lower.corners) == pytest.approx(1 / 9)
    assert first_excess([(80, 3)], 90) == 0.0


front2 = st.lists(st.tuples(st.integers(10, 40), st.integers(1, 30)), min_size=1, max_size=6)
cuts2 = st.lists(st.tuples(st.integers(1, 31), st.one_of(st.integers(10, 60),
                                                         st.just(float("inf")))), max_size=4)


@given(front2, cuts2, cuts2)
def test_no_makespan_caps_lower_the_gap_below_the_first_excess(front, before, caps):
    """Any lower bound set from the ideal (10, 1) and capped statements "f2 <= b: f1 >=
    LB" (LB any, infinite included), then any more of them: the certified gap is never
    below the least f1's excess over the ideal f1."""
    lower = LowerBoundSet((10, 1))
    for cap, least in before + caps:
        lower.cut((None, cap), least)
        assert certified_gap(front, lower.corners) >= first_excess(front, 10) - 1e-12


def test_beaten_reads_room_for_a_better_plan_off_the_corners():
    """A plan that beats (100, 10) by more than 1e-3 somewhere lies above a corner no
    worse than the point everywhere (up to 1e-6) and more than 1e-3 below it somewhere."""
    assert beaten((100, 10), [(99, 10)], 1e-3)
    assert beaten((100, 10), [(100.00001, 9)], 1e-3)  # rounding slack
    assert not beaten((100, 10), [(99.95, 10)], 1e-3)  # within the margin
    assert not beaten((100, 10), [(99, 10.5)], 1e-3)  # plans above it are slower
    assert not beaten((100, 10), [(100, 9.998)], 1e-3)  # the sweep's corner by its point
    assert not beaten((100, 10), [], 1e-3)
