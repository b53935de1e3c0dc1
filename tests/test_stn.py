"""Simple temporal networks: earliest and latest solutions, by hand and against an LP."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ortools.linear_solver import pywraplp

from mpp.stn import ORIGIN, Network


def chain() -> Network:
    """x0 >= 1, x1 - x0 >= 2, x2 - x0 >= 0.5, x1 - x2 <= 1."""
    net = Network(3)
    net.at_least(0, ORIGIN, 1.0)
    net.at_least(1, 0, 2.0)
    net.at_least(2, 0, 0.5)
    net.at_most(1, 2, 1.0)
    return net


def test_earliest_by_hand():
    """x0 = 1, x1 = 1 + 2 = 3, x2 = max(1 + 0.5, 3 - 1) = 2."""
    assert chain().earliest() == [1.0, 3.0, 2.0]


def test_earliest_with_no_constraint_is_zero():
    """Unconstrained points start at 0 (every point is >= 0)."""
    assert Network(2).earliest() == [0.0, 0.0]


def test_equal_pins_a_difference():
    """x1 == x0 + 2 with x0 >= 1.5 gives x1 = 3.5; adding x1 <= 3 contradicts it."""
    net = Network(2)
    net.at_least(0, ORIGIN, 1.5)
    net.equal(1, 0, 2.0)
    assert net.earliest() == [1.5, 3.5]
    net.at_most(1, ORIGIN, 3.0)
    assert net.earliest() is None


def test_contradictions_have_no_solution():
    """x1 - x0 >= 2 and x1 - x0 <= 1 contradict; so does x0 <= -1 with x0 >= 0."""
    net = Network(2)
    net.at_least(1, 0, 2.0)
    net.at_most(1, 0, 1.0)
    assert net.earliest() is None
    below = Network(1)
    below.at_most(0, ORIGIN, -1.0)
    assert below.earliest() is None


def test_latest_by_hand():
    """With x2 <= 5: x1 <= x2 + 1 = 6, x0 <= min(x1 - 2, x2 - 0.5) = 4."""
    assert chain().latest([math.inf, math.inf, 5.0]) == [4.0, 6.0, 5.0]


EDGES = st.lists(st.tuples(st.integers(-1, 3), st.integers(-1, 3), st.integers(-3, 3),
                           st.booleans()), max_size=8)
"""Constraints ``x[j] - x[i] >= c`` (True) or ``<= c`` (False) over 4 points and ORIGIN."""


def lp_bound(edges, size: int, point: int, sense: int, upper=None) -> float | None:
    """min (sense 1) or max (sense -1) of x[point] under ``edges`` and x >= 0 (and
    x <= upper), by GLOP; None if infeasible."""
    lp = pywraplp.Solver.CreateSolver("GLOP")
    x = [lp.NumVar(0.0, upper[k] if upper else lp.infinity(), f"x{k}") for k in range(size)]

    def var(k):
        return 0.0 if k == ORIGIN else x[k]

    for i, j, c, at_least in edges:
        if at_least:
            lp.Add(var(j) - var(i) >= c)
        else:
            lp.Add(var(j) - var(i) <= c)
    lp.Minimize(sense * x[point])
    if lp.Solve() != pywraplp.Solver.OPTIMAL:
        return None
    return x[point].solution_value()


@settings(max_examples=60, deadline=None)
@given(EDGES)
def test_earliest_and_latest_match_an_lp(edges):
    """earliest is None iff the LP is infeasible, else each point's LP minimum; latest
    under x3 <= its earliest value (and 1e4 for the others) is each point's LP maximum."""
    edges = [e for e in edges if e[0] != e[1]]
    net = Network(4)
    for i, j, c, at_least in edges:
        (net.at_least if at_least else net.at_most)(j, i, float(c))
    early = net.earliest()
    lows = [lp_bound(edges, 4, k, 1) for k in range(4)]
    if early is None:
        assert lows == [None] * 4
        return
    assert early == [pytest.approx(v, abs=1e-7) for v in lows]
    upper = [1e4, 1e4, 1e4, early[3]]
    late = net.latest(upper)
    assert late == [pytest.approx(lp_bound(edges, 4, k, -1, upper), abs=1e-7) for k in range(4)]
