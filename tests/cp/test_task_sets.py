"""The task sets of `mpp.cp.task_sets` (`Labelling.sets`, an elementary labelling)
against the brute force over every order of every subset, and by hand."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.cp.labelling import Labelling, flown_back
from mpp.cp.model import DEPOT
from mpp.cp.route_rules import Budget, RouteRules


def _random_rules(m: int, rng: np.random.Generator) -> RouteRules:
    """m tasks with random windows, leg times, a binding span and budgets, a
    different-UAV and a same-UAV pair where there are tasks enough (no least
    differences between starts: there the labelling's timing is exact)."""
    size = m + 1
    least = {(i, j): int(rng.integers(5, 30)) for i in range(size) for j in range(size)
             if i != j and rng.random() > 0.1}
    early = tuple(int(e) for e in rng.integers(0, 60, m))
    late = tuple(e + int(w) for e, w in zip(early, rng.integers(0, 80, m), strict=True))
    budgets = tuple(Budget({leg: int(rng.integers(1, 10)) for leg in least},
                           tuple(int(c) for c in rng.integers(0, 5, m)),
                           int(rng.integers(10, 40))) for _ in range(2))
    exclusive = ((0, 1),) if m >= 2 and rng.random() < 0.5 else ()
    together = ((m - 2, m - 1),) if m >= 4 and rng.random() < 0.5 else ()
    return RouteRules(0, tuple(range(m)), early, late, {}, least, int(rng.integers(40, 160)),
                      budgets, together, exclusive, frozenset(), 400)


def _brute(rules: RouteRules, legs, tasks, threshold: float, back_by: int | None):
    """Each set flown by some order that keeps every rule and the budgets within the
    threshold, with its least reduced cost over those orders."""
    m = len(rules.tasks)
    least: dict[frozenset[int], float] = {}
    for k in range(1, m + 1):
        for order in itertools.permutations(range(m), k):
            nodes = [DEPOT, *(p + 1 for p in order), DEPOT]
            steps = list(itertools.pairwise(nodes))
            if any(step not in rules.least for step in steps):
                continue
            if flown_back(rules, list(order), back_by) is None:
                continue
            if any(sum(b.legs[step] + (b.tasks[step[1] - 1] if step[1] else 0)
                       for step in steps) > b.most for b in rules.budgets):
                continue
            rc = sum(legs[step] + (tasks[step[1] - 1] if step[1] else 0.0) for step in steps)
            if rc <= threshold + 1e-9:
                flown = frozenset(order)
                least[flown] = min(rc, least.get(flown, math.inf))
    return least


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 5), st.integers(0, 2**32 - 1), st.floats(-20.0, 20.0),
       st.sampled_from([None, 60, 120]))
def test_the_sets_are_those_some_order_flies_within_the_threshold(m, seed, threshold, back_by):
    """Random windows, leg times, span, budgets, vehicle pairs and costs (tasks worth
    -20 to 5, legs 1 to 10) over 1-5 tasks: the labelling lists exactly the sets that
    some order keeping every rule flies at a reduced cost within the threshold, each at
    the least such."""
    rng = np.random.default_rng(seed)
    rules = _random_rules(m, rng)
    legs = {leg: float(rng.uniform(1, 10)) for leg in rules.least}
    tasks = [float(c) for c in rng.uniform(-20, 5, m)]
    found = Labelling(rules, ng_size=m).sets(legs, tasks, threshold, back_by)
    expected = _brute(rules, legs, tasks, threshold, back_by)
    assert found is not None
    listed = {frozenset(p for p in range(m) if flown >> p & 1): rc for flown, rc in found.items()}
    assert listed.keys() == expected.keys()
    for flown, rc in expected.items():
        assert listed[flown] == pytest.approx(rc), sorted(flown)


def _two_tasks(early: tuple[int, int], late: tuple[int, int]) -> RouteRules:
    """Two tasks, every leg 10 units, budgets that never bind."""
    least = {(i, j): 10 for i in range(3) for j in range(3) if i != j}
    roomy = Budget(dict.fromkeys(least, 1), (1, 1), 10**6)
    return RouteRules(0, (0, 1), early, late, {}, least, 10**6, (roomy,) * 3, (), (),
                      frozenset(), 10**6)


def test_a_set_is_priced_over_the_orders_its_windows_allow_by_hand():
    """Legs cost 1 except 0 -> 1 (nodes 1 -> 2), which costs 9; tasks are worth -5 each.
    With open windows {0, 1} costs 1 - 5 + 1 - 5 + 1 = -7 flown 1 then 0. If task 0
    must start by 15 and task 1 at 40 or later, only 0 then 1 fits: -5 + 9 - 5 + 1 + 1
    = 1 (over a threshold of 0), and each task alone costs 1 - 5 + 1 = -3."""
    legs = {leg: 1.0 for leg in _two_tasks((0, 0), (0, 0)).least}
    legs[1, 2] = 9.0
    free = Labelling(_two_tasks((0, 0), (1000, 1000)), ng_size=2)
    assert free.sets(legs, [-5.0, -5.0], 0.0) == pytest.approx({0b01: -3.0, 0b10: -3.0,
                                                                0b11: -7.0})
    timed = Labelling(_two_tasks((0, 40), (15, 1000)), ng_size=2)
    assert timed.sets(legs, [-5.0, -5.0], 0.0) == pytest.approx({0b01: -3.0, 0b10: -3.0})
    assert timed.sets(legs, [-5.0, -5.0], 1.0) == pytest.approx({0b01: -3.0, 0b10: -3.0,
                                                                 0b11: 1.0})
    assert timed.sets(legs, [-5.0, -5.0], -4.0) == {}
    assert timed.sets(legs, [-5.0, -5.0], 1.0, max_labels=1) is None
