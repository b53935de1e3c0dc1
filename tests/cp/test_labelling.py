"""The ng-route labelling (`mpp.cp.labelling`) by hand, against CP-SAT's pricing on
random missions (never above its optimum, exact where the two search the same routes),
and inside the column generation (still a bound below every plan)."""

from __future__ import annotations

import dataclasses
import random
from itertools import pairwise, permutations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from random_missions import brute, small_mission

import mpp.cp.labelling as labelling
from mpp.cp.columns import COST_SCALE, FULL_EFFORT, ColumnGeneration
from mpp.cp.floors import SUMMED
from mpp.cp.labelling import Labelling, flown_back
from mpp.cp.model import MissionModel
from mpp.cp.relaxation import RoutingLP
from mpp.cp.route_rules import Budget, RouteRules
from mpp.model import OBJECTIVES

SEEDS = [f"labelling:{k}" for k in range(10)]


def _rules(early: tuple[int, ...], late: tuple[int, ...], span: int = 10**6) -> RouteRules:
    """A UAV whose every leg takes 10 units and whose budgets never bind."""
    size = len(early) + 1
    least = {(i, j): 10 for i in range(size) for j in range(size) if i != j}
    roomy = Budget(dict.fromkeys(least, 1), (1,) * len(early), 10**6)
    return RouteRules(0, tuple(range(len(early))), early, late, {}, least, span,
                      (roomy,) * 3, (), (), frozenset(), 10**6)


def _price(rules: RouteRules, task_costs: list[float]):
    return Labelling(rules).price(dict.fromkeys(rules.least, 1.0), task_costs)


def test_flown_back_follows_the_windows_and_the_span_by_hand():
    """Task 0 starts in [50, 60], task 1 in [0, 40], legs of 10: 0 then 1 misses 1's
    window; 1 then 0 returns at 60 after a departure at 30 at the latest."""
    rules = _rules((50, 0), (60, 40), span=45)
    assert flown_back(rules, [0, 1]) is None
    assert flown_back(rules, [1, 0]) == 60
    assert flown_back(rules, [1, 0], back_by=59) is None
    assert flown_back(_rules((50, 0), (60, 40), span=25), [1, 0]) is None  # 60 - 30 > 25


def test_the_least_span_decides_which_routes_are_priced_by_hand():
    """The same two tasks at -5 each, legs at 1: the pair 1, 0 (-7) fits a span of 45
    but not of 25, where a task alone (-3) is the best."""
    wide = _price(_rules((50, 0), (60, 40), span=45), [-5.0, -5.0])
    assert wide.least == pytest.approx(-7.0)
    assert wide.routes[0][:2] == ((1, 0), pytest.approx(-7.0))
    narrow = _price(_rules((50, 0), (60, 40), span=25), [-5.0, -5.0])
    assert narrow.least == pytest.approx(-3.0)
    assert {route for route, _, _ in narrow.routes} == {(0,), (1,)}
    unbounded = _price(_rules((0, 0), (1000, 1000), span=25), [-5.0, -5.0])
    assert unbounded.least == pytest.approx(-3.0)  # no window forces a wait: 30 > 25


def test_neighbourhoods_grow_until_the_least_route_is_elementary(monkeypatch):
    """Tasks 0 and 1 at -5, task 2 at +100, legs at 1, neighbourhoods of one task: the
    ng-route 0, 1, 0 (-11) is allowed until task 1 learns to remember task 0; then the
    least is the elementary pair (-7)."""
    monkeypatch.setattr(labelling, "NG_SIZE", 1)
    rules = _rules((0, 0, 0), (1000, 1000, 1000))
    monkeypatch.setattr(labelling, "MAX_GROWTH", 1)
    assert _price(rules, [-5.0, -5.0, 100.0]).least == pytest.approx(-11.0)
    monkeypatch.setattr(labelling, "MAX_GROWTH", 10)
    priced = _price(rules, [-5.0, -5.0, 100.0])
    assert priced.least == pytest.approx(-7.0)
    path, reduced, back = priced.routes[0]
    assert sorted(path) == [0, 1] and reduced == pytest.approx(-7.0) and back == 30


def test_a_label_that_remembers_more_does_not_dominate_one_that_forgot_by_hand():
    """Tasks 0 and 1 at -11 and -10, task 2 at -1, legs of 10 units at 1 but 1 -> 0 at 50,
    task 1 open until 15 only; task 2 remembers task 0 but not task 1. At task 2 the
    label 0, 2 (-10, remembering {0, 2}) is better in every number than 1, 2 (-9,
    remembering {2}), but only the latter may go on to task 0: the route 1, 2, 0 (-18)
    is the least, which a label with the larger memory must not prune."""
    rules = _rules((0, 0, 0), (1000, 15, 1000))
    legs = dict.fromkeys(rules.least, 1.0)
    legs[2, 1] = 50.0  # nodes are tasks + 1
    priced = Labelling(rules)
    priced.near[1:] = [0b001, 0b010, 0b101]
    result = priced.price(legs, [-11.0, -10.0, -1.0])
    assert result.least == pytest.approx(-18.0)
    assert result.routes[0][0] == (1, 2, 0)


def _with(rules: RouteRules, **changes) -> RouteRules:
    return dataclasses.replace(rules, **changes)


def test_a_different_uav_pair_is_never_flown_together_by_hand():
    """Tasks 0 and 1 at -5, legs at 1: the pair (-7) is the least unless the two must
    fly on different UAVs; then a task alone (-3) is."""
    rules = _rules((0, 0), (1000, 1000))
    assert _price(rules, [-5.0, -5.0]).least == pytest.approx(-7.0)
    priced = _price(_with(rules, exclusive=((0, 1),)), [-5.0, -5.0])
    assert priced.least == pytest.approx(-3.0)
    assert {route for route, _, _ in priced.routes} == {(0,), (1,)}


def test_a_same_uav_pair_is_flown_both_or_neither_by_hand():
    """Task 0 at -5, task 1 at +1, legs at 1: task 0 alone (-3) is the least unless the
    two must fly on the same UAV; then the pair (-1) is."""
    rules = _rules((0, 0), (1000, 1000))
    assert _price(rules, [-5.0, 1.0]).least == pytest.approx(-3.0)
    priced = _price(_with(rules, together=((0, 1),)), [-5.0, 1.0])
    assert priced.least == pytest.approx(-1.0)
    assert {frozenset(route) for route, _, _ in priced.routes} == {frozenset({0, 1})}
    assert _price(_with(rules, together=((0, 1),)), [-5.0, 2.5]).least == 0.0


def test_the_time_networks_order_holds_between_tasks_not_consecutive_by_hand():
    """Three tasks at -5, legs at 1 but those out of task 0 at 100, and task 1 starting
    at least 50 units after task 0: the route 1, 2, 0 (-11) breaks that order, so the
    least is a pair without both 0 and 1 (-7)."""
    rules = _rules((0, 0, 0), (1000, 1000, 1000))
    legs = dict.fromkeys(rules.least, 1.0)
    legs[1, 2] = legs[1, 3] = 100.0  # nodes are tasks + 1
    assert Labelling(rules).price(legs, [-5.0] * 3).least == pytest.approx(-11.0)
    priced = Labelling(_with(rules, apart={(0, 1): 50})).price(legs, [-5.0] * 3)
    assert priced.least == pytest.approx(-7.0)
    flown = {frozenset(route) for route, _, _ in priced.routes}
    assert {frozenset({1, 2}), frozenset({0, 2})} <= flown and frozenset({0, 1, 2}) not in flown


def test_a_task_that_must_follow_another_soon_is_not_reached_too_late_by_hand():
    """Three tasks at -5, legs of 10 units at 1 but those into task 0 and from 0 to 1 at
    100, and task 1 starting at most 15 units after task 0: the route 0, 2, 1 (-11)
    reaches task 1 20 units after task 0, so the least is a pair (-7)."""
    rules = _rules((0, 0, 0), (1000, 1000, 1000))
    legs = dict.fromkeys(rules.least, 1.0)
    legs[2, 1] = legs[3, 1] = legs[1, 2] = 100.0  # nodes are tasks + 1
    assert Labelling(rules).price(legs, [-5.0] * 3).least == pytest.approx(-11.0)
    limited = _with(rules, apart={(1, 0): -15})
    assert flown_back(limited, [0, 2, 1]) is None
    priced = Labelling(limited).price(legs, [-5.0] * 3)
    assert priced.least == pytest.approx(-7.0)
    assert frozenset({0, 1, 2}) not in {frozenset(route) for route, _, _ in priced.routes}


@st.composite
def _ruled_routes(draw):
    """Up to five tasks with random windows, task costs, leg costs, vehicle dependencies
    and least differences."""
    n = draw(st.integers(1, 5))
    early = tuple(draw(st.integers(0, 60)) for _ in range(n))
    late = tuple(e + draw(st.integers(0, 60)) for e in early)
    pairs = [(a, b) for a in range(n) for b in range(n) if a < b]
    chosen = draw(st.lists(st.sampled_from(pairs), unique=True, max_size=3)) if pairs else []
    kinds = [draw(st.sampled_from(["together", "exclusive", "apart"])) for _ in chosen]
    apart = {}
    for (a, b), kind in zip(chosen, kinds, strict=True):
        if kind == "apart":
            apart[(a, b) if draw(st.booleans()) else (b, a)] = draw(st.integers(-20, 40))
    rules = _with(_rules(early, late, span=draw(st.integers(20, 120))), apart=apart,
                  together=tuple(p for p, k in zip(chosen, kinds, strict=True) if k == "together"),
                  exclusive=tuple(p for p, k in zip(chosen, kinds, strict=True)
                                  if k == "exclusive"))
    legs = {leg: draw(st.integers(0, 8)) / 2 for leg in rules.least}
    tasks = [draw(st.integers(-12, 2)) / 2 for _ in range(n)]
    return rules, legs, tasks


@settings(max_examples=150, deadline=None)
@given(_ruled_routes())
def test_the_labelling_never_passes_the_brute_force_and_equals_it_without_differences(case):
    """Against every ordered subset of tasks that `flown_back` accepts: the least is at
    most the best such route (or 0), equal to it where no least difference is set, and
    every route returned is one of them at its cost."""
    rules, legs, tasks = case
    best, routes = 0.0, {}
    for k in range(1, len(tasks) + 1):
        for path in permutations(range(len(tasks)), k):
            if flown_back(rules, list(path)) is not None:
                nodes = [0, *(p + 1 for p in path), 0]
                routes[path] = sum(legs[i, j] for i, j in pairwise(nodes)) + sum(
                    tasks[p] for p in path)
                best = min(best, routes[path])
    priced = Labelling(rules).price(legs, tasks)
    assert priced.least <= best + 1e-9
    if not rules.apart:
        assert priced.least == pytest.approx(best)
    for path, reduced, _ in priced.routes:
        assert reduced == pytest.approx(routes[path])


def _pricings(seed: str):
    """A random mission's column generation, its flyers and random task duals."""
    rng = random.Random(seed)
    _, instance, _ = small_mission(rng, 800)
    generation = ColumnGeneration(RoutingLP(MissionModel(instance)))
    duals = [rng.uniform(0.0, 3.0) * 100 for _ in instance.tasks]
    return generation, duals


def _labelled(generation: ColumnGeneration, u: int, name: str, duals: list[float],
              back_by: int | None = None):
    relax, rules = generation.relaxation, generation.rules(u)
    legs = {leg: relax.cheapest[u, *leg][name] for leg in rules.least}
    tasks = [relax.task_cost[t, u][name] - duals[t] for t in rules.tasks]
    return Labelling(rules).price(legs, tasks, back_by), legs, tasks


@pytest.mark.parametrize("seed", SEEDS)
def test_the_labelling_is_below_cp_sats_optimum_and_its_routes_keep_every_rule(seed):
    """For every UAV and summed objective, with and without a return cap: the least is
    at most CP-SAT's proven optimum (less its flooring), and each route returned keeps
    every rule, costs what it reports, and is no better than that optimum."""
    generation, duals = _pricings(seed)
    for u in generation.flyers:
        rules = generation.rules(u)
        slack = (len(rules.tasks) + 2) / COST_SCALE
        for name in SUMMED:
            for back_by in (None, rules.horizon // 4):
                priced, legs, tasks = _labelled(generation, u, name, duals, back_by)
                answer = generation.pricing(u).price(name, duals, 0.0, FULL_EFFORT, 60.0, back_by)
                assert answer.optimal
                assert priced.least <= answer.bound + slack, (u, name)
                for path, reduced, back in priced.routes:
                    nodes = [0, *(k + 1 for k in path), 0]
                    value = sum(legs[i, j] for i, j in pairwise(nodes)) + sum(
                        tasks[k] for k in path)
                    assert reduced == pytest.approx(value)
                    assert reduced >= answer.bound - slack
                    assert flown_back(rules, path, back_by) == back


@pytest.mark.parametrize("seed", SEEDS)
def test_without_least_differences_the_labelling_is_cp_sats_optimum(seed, monkeypatch):
    """Where the UAV has no least differences between tasks, and neighbourhoods hold
    every task, both search the same routes: the vehicle dependencies hold exactly."""
    monkeypatch.setattr(labelling, "NG_SIZE", 64)
    generation, duals = _pricings(seed)
    compared = 0
    for u in generation.flyers:
        rules = generation.rules(u)
        if rules.apart:
            continue
        slack = (len(rules.tasks) + 2) / COST_SCALE
        for name in SUMMED:
            priced, _, _ = _labelled(generation, u, name, duals)
            answer = generation.pricing(u).price(name, duals, 0.0, FULL_EFFORT, 60.0)
            assert priced.least == pytest.approx(answer.bound, abs=slack), (u, name)
            compared += 1
    assert compared > 0


@pytest.mark.parametrize("seed", SEEDS[:6])
def test_a_generation_priced_by_labelling_is_still_a_bound(seed):
    """Every UAV labelled from the first master on: the bound stays below every plan
    the brute force evaluates, and the labelling did price."""
    rng = random.Random(seed)
    while True:
        _, instance, decision_sets = small_mission(rng, 800)
        found = brute(instance, decision_sets)
        if found.vectors:
            break
    generation = ColumnGeneration(RoutingLP(MissionModel(instance)))
    generation._labelled = set(generation.flyers)
    for objective in SUMMED:
        bound = generation.bound(objective)
        least = min(vector[OBJECTIVES.index(objective)] for vector in found.vectors)
        assert bound <= least + 1e-9 * max(1.0, least), objective
    assert generation._labelled, "some UAV kept its labelling"
