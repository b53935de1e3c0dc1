"""Exact hypervolume and MODEL.md's hypervolume gap, against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from mpp.indicators import hypervolume, hypervolume_gap

BOTH = pytest.mark.parametrize("use_moocore", [True, False], ids=["moocore", "own"])


@BOTH
def test_hypervolume_2d_staircase(use_moocore: bool) -> None:
    """Three staircase points under (4, 4) dominate 3 + 2 + 1 = 6."""
    pts = [(1, 3), (2, 2), (3, 1), (3, 3)]
    assert hypervolume(pts, (4, 4), use_moocore=use_moocore) == pytest.approx(6.0)


@BOTH
def test_hypervolume_3d_two_boxes(use_moocore: bool) -> None:
    """Boxes 2x2x1 and 1x1x2 overlapping in a unit cube: 4 + 2 - 1 = 5."""
    pts = [(0, 0, 1), (1, 1, 0), (1.5, 1.5, 1.5), (0, 0, 2.5)]
    assert hypervolume(pts, (2, 2, 2), use_moocore=use_moocore) == pytest.approx(5.0)


@BOTH
def test_points_beyond_the_reference_count_nothing(use_moocore: bool) -> None:
    """A point outside the reference box in one coordinate adds no volume."""
    assert hypervolume([(5, 0, 0)], (2, 2, 2), use_moocore=use_moocore) == 0.0
    assert hypervolume([(1, 1, 1), (0, 3, 0)], (2, 2, 2),
                       use_moocore=use_moocore) == pytest.approx(1.0)


def test_own_hypervolume_agrees_with_moocore_in_4d() -> None:
    """The slicing algorithm and moocore agree on random 4-objective sets."""
    rng = np.random.default_rng(0)
    for _ in range(5):
        pts = rng.random((25, 4))
        ref = np.full(4, 1.1)
        assert hypervolume(pts, ref, use_moocore=False) == pytest.approx(
            hypervolume(pts, ref, use_moocore=True), rel=1e-12)


def test_gap_by_hand_in_2d() -> None:
    """Exact front (0,1),(1,0) has HV 0.21 at reference 1.1; (1,1) covers 0.01 of it and
    (0,1) covers 0.11."""
    exact = [(0, 1), (1, 0)]
    assert hypervolume_gap([(1, 1)], exact) == pytest.approx(0.20 / 0.21)
    assert hypervolume_gap([(0, 1)], exact) == pytest.approx(0.10 / 0.21)
    assert hypervolume_gap(exact, exact) == pytest.approx(0.0, abs=1e-15)


def test_gap_normalises_by_ideal_and_nadir() -> None:
    """Scaling and shifting each objective leaves the gap unchanged."""
    exact, approx = [(0, 1), (1, 0)], [(0.5, 1)]
    scaled = lambda pts: [(10 * a + 3, 1000 * b - 7) for a, b in pts]  # noqa: E731
    assert hypervolume_gap(scaled(approx), scaled(exact)) == pytest.approx(
        hypervolume_gap(approx, exact))


def test_gap_with_a_zero_range_objective() -> None:
    """A constant objective of the exact front is scaled by 1: (0, 5.5) normalises to
    (0, 0.5), dominating 1.1 x 0.6 of the exact front's 1.1 x 1.1."""
    exact = [(0, 5), (1, 5)]
    assert hypervolume_gap([(0, 5.5)], exact) == pytest.approx((1.21 - 0.66) / 1.21)


def test_gap_in_3d_and_empty_approximations() -> None:
    """In 3-D, (1, 1, 1) covers only the 0.1**3 corner of the exact front's volume; an
    empty or out-of-box approximation has gap 1."""
    exact = [(0, 0, 1), (1, 1, 0)]
    # normalised as is: boxes 1.1*1.1*0.1 and 0.1*0.1*1.1 minus overlap 0.1**3
    hv = 1.1 * 1.1 * 0.1 + 0.1 * 0.1 * 1.1 - 0.1 ** 3
    assert hypervolume_gap([(1, 1, 1)], exact) == pytest.approx((hv - 0.1 ** 3) / hv)
    assert hypervolume_gap([], exact) == 1.0
    assert hypervolume_gap([(2, 0, 0)], exact) == 1.0


def test_rating_is_the_papers_sum_of_normalised_means():
    """Rating sums (v - min) / (max - min) per column; a column without range adds 0."""
    from mpp.indicators import ratings

    table = [[4, 10.0, 1.0], [3, 20.0, 1.0], [3, 15.0, 1.0]]
    # column 1: (4-3)/1, 0, 0; column 2: 0, 1, 0.5; column 3: no range
    assert list(ratings(table)) == [1.0, 1.0, 0.5]
