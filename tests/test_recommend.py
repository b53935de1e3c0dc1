"""The recommended plan is the knee of the normalised front (Das 1999), on hand-made
fronts whose knee is computed by hand in each docstring."""

from __future__ import annotations

import math

import pytest

import mpp
from mpp.errors import MppError
from mpp.front import Front
from mpp.recommend import recommendation


def test_convex_front_knee():
    """(0,10) (2,4) (5,2) (10,0): ideal (0,0), nadir (10,10); normalised sums 1, 0.6,
    0.7, 1 below the line x + y = 1 through the extremes, so the distances are 0,
    0.4/sqrt2, 0.3/sqrt2, 0: the knee is (2,4)."""
    chosen = recommendation([(0, 10), (2, 4), (5, 2), (10, 0)])
    assert chosen.index == 1 and chosen.knee
    assert chosen.distance == pytest.approx(0.4 / math.sqrt(2))
    assert "knee" in chosen.reason


def test_concave_front_has_no_knee_and_takes_the_compromise():
    """(0,10) (6,7) (10,0): the middle point lies beyond the line through the extremes
    (normalised sum 1.3), so there is no knee; nearest the ideal: distances 1,
    sqrt(0.36 + 0.49) = 0.922, 1, so the middle point is the compromise."""
    chosen = recommendation([(0, 10), (6, 7), (10, 0)])
    assert chosen.index == 1 and not chosen.knee
    assert chosen.distance == pytest.approx(math.sqrt(0.36 + 0.49))


def test_strongly_concave_front_falls_back_to_the_first_extreme():
    """(0,10) (8,9) (10,0): middle at distance sqrt(0.64 + 0.81) > 1 from the ideal,
    the extremes at 1 each: they tie and the first (best on the first objective) wins."""
    chosen = recommendation([(0, 10), (8, 9), (10, 0)])
    assert chosen.index == 0 and not chosen.knee and "tie" in chosen.reason


def test_one_point_and_two_points():
    """One point is its own recommendation; two points are both extremes (tie: the
    first)."""
    assert mpp.recommend([(3.0, 4.0)]) == 0
    assert mpp.recommend([(1, 5), (3, 2)]) == 0


def test_three_objectives_use_the_plane_through_the_extremes():
    """Extremes A (0,1,1), B (1,0,1), C (1,1,0) (normalised by ideal 0 and nadir 10)
    span the plane 0.5 (x + y + z) = 1; D (0.3,0.3,0.3) lies 0.55/|w| = 0.635 from it,
    E (0.6,0.6,0.1) 0.35/|w| = 0.404. The knee is D. (The plane x + y + z = 1 would
    rank D only 0.058 away, so the extremes' plane matters.)"""
    points = [(0, 10, 10), (10, 0, 10), (10, 10, 0), (3, 3, 3), (6, 6, 1)]
    chosen = recommendation(points)
    assert chosen.index == 3 and chosen.knee
    assert chosen.distance == pytest.approx(0.55 / math.sqrt(3 * 0.25))


def test_a_front_object_and_an_empty_front():
    """A `Front` is read by its points; an empty one has no plan to recommend."""
    front = Front("x", ("distance_nm", "makespan_h"), "exact", True,
                  ((0.0, 10.0), (2.0, 4.0), (10.0, 0.0)), (None, None, None))
    assert mpp.recommend(front) == 1
    with pytest.raises(MppError, match="empty"):
        mpp.recommend([])
