"""The Held-Karp bounds of `mpp.cp.task_sets` against the brute force over every order
of every subset."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.cp.task_sets import least_tours


def _brute(enter, legs, leave, subset):
    best = np.inf
    for order in itertools.permutations(subset):
        cost = enter[order[0]] + sum(legs[p, q] for p, q in itertools.pairwise(order))
        best = min(best, cost + leave[order[-1]])
    return best


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 5), st.integers(0, 2**32 - 1), st.floats(0.0, 0.4))
def test_each_subsets_least_tour_is_the_best_order(m, seed, missing):
    """Random costs over 0-5 tasks, some legs missing (infinite), two cost rows at once:
    each subset's least tour is the least over every order of its tasks (infinite if no
    order has every leg), and the empty set's is 0."""
    rng = np.random.default_rng(seed)
    rows = 2
    enter, leave = rng.uniform(0, 10, (rows, m)), rng.uniform(0, 10, (rows, m))
    legs = rng.uniform(0, 10, (rows, m, m))
    for array in (enter, leave, legs):
        array[rng.random(array.shape) < missing] = np.inf
    tours = least_tours(enter, legs, leave)
    assert tours.shape == (rows, 1 << m) and (tours[:, 0] == 0).all()
    for r in range(rows):
        for s in range(1, 1 << m):
            subset = [p for p in range(m) if s >> p & 1]
            expected = _brute(enter[r], legs[r], leave[r], subset)
            assert tours[r, s] == expected or np.isclose(tours[r, s], expected), (r, subset)


def test_a_hand_computed_tour():
    """Two tasks: base -> 0 costs 1, base -> 1 costs 5, 0 -> 1 costs 1, 1 -> 0 costs 9,
    back from 0 costs 1 and from 1 costs 1: {0} 2, {1} 6, {0, 1} 1 + 1 + 1 = 3."""
    enter = np.array([[1.0, 5.0]])
    legs = np.array([[[np.inf, 1.0], [9.0, np.inf]]])
    leave = np.array([[1.0, 1.0]])
    assert least_tours(enter, legs, leave).tolist() == [[0.0, 2.0, 6.0, 3.0]]
