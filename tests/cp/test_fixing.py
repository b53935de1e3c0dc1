"""Reduced-cost fixing and the Lagrangian route cuts (`mpp.cp.fixing`) against the
brute force: no plan within the fixing's bound flies a barred pair, leaves a UAV it
makes fly on the ground or breaks a cut, and CP-SAT under the fixing finds the brute
force's optimum and nothing below it."""

from __future__ import annotations

import math
import random

import pytest
from bruteforce import TimingLP, brute_force, load, split_clusters
from random_missions import brute, small_mission

from mpp.cp.columns import Relaxations
from mpp.cp.fixing import fix, levels, through_bounds
from mpp.cp.floors import SUMMED
from mpp.cp.solve import Result, Solver, Status
from mpp.evaluate import evaluate

SEEDS = [f"fixing:{k}" for k in range(10)]

MARGIN = 0.05
"""The fixing's bound in the property test: 5 % above the optimum."""


def _feasible_mission(seed: str):
    rng = random.Random(seed)
    while True:
        _, instance, decision_sets = small_mission(rng, 400)
        found = brute(instance, decision_sets)
        if found.vectors:
            return instance, decision_sets, found


def _distance_duals(seed: str):
    """A feasible random mission's brute force, its solver, its route relaxation on
    distance and that relaxation's duals."""
    instance, _, found = _feasible_mission(seed)
    solver = Solver(instance)
    relaxations = Relaxations(solver.mission)
    relaxations.bounds(("distance_nm",))
    return found, solver, relaxations, relaxations.columns.duals["distance_nm", None]


def _stub_cp(monkeypatch, solver: Solver, solve) -> None:
    """CP-SAT's part of a ladder's levels replaced by ``solve``: `Solver.has_plan`
    leaves every level undecided, so ``solve`` decides each."""
    monkeypatch.setattr(solver, "solve", solve)
    monkeypatch.setattr(solver, "has_plan", lambda *args, **kwargs: None)


def _plans(instance, decision_sets, name):
    """For each decision set, its plan timed by LP for the least ``name``, if feasible."""
    for decision in decision_sets:
        lp = TimingLP(instance, decision)
        solved = lp.solve(name) if lp.feasible else None
        if solved is None:
            continue
        verdict = evaluate(instance, decision.plan(solved[0]))
        if verdict.feasible:
            yield decision, verdict


@pytest.mark.parametrize("seed", SEEDS)
def test_every_plan_within_the_bound_keeps_the_fixing(seed):
    """Every decision set of a random mission (NFZs, Allen and vehicle dependencies,
    multi-UAV maps, binding limits) whose least value is within 5 % of the optimum flies
    no barred pair, flies every UAV the fixing makes fly, gives each UAV whose task sets
    are listed one of them, at no less than its least cost, and each of its UAVs costs
    at least its cut."""
    listed = [0, 0]  # UAVs with sets listed, and checks of a plan's UAV against them
    instance, decision_sets, found = _feasible_mission(seed)
    solver = Solver(instance)
    mission = solver.mission
    relaxations = Relaxations(mission)
    task, uav = instance.task_index, instance.uav_index
    for name in SUMMED:
        relaxations.bounds((name,))
        duals = relaxations.columns.duals[name, None]
        most = found.optima[name] * (1 + MARGIN)
        fixing = fix(mission, duals, through_bounds(relaxations.columns, duals), most,
                     relaxations.columns)
        listed[0] += len(fixing.sets)
        for decision, verdict in _plans(instance, decision_sets, name):
            if verdict.objectives[name] > most:
                continue
            flown = {(task[t], uav[u]) for t, crew in decision.crews.items() for u in crew}
            assert not flown & fixing.barred, (name, sorted(flown & fixing.barred))
            flying = {uav[u] for u in decision.sequences}
            assert fixing.flying <= flying, name
            for u, sets in fixing.sets.items():
                own = frozenset(t for t, w in flown if w == u)
                least = dict(sets)
                assert own in least, (name, u, sorted(own))
                if own:
                    value = getattr(verdict.timelines[instance.uavs[u].id], name)
                    assert value >= least[own] - 1e-6 * max(1.0, value), (name, u)
                listed[1] += 1
            for uid, line in verdict.timelines.items():
                u = uav[uid]
                cut = duals.least[u] + sum(duals.tasks[task[v.task]] for v in line.visits)
                assert getattr(line, name) >= cut - 1e-6 * max(1.0, abs(cut)), (name, uid)
    assert listed[0] > 0 and listed[1] > 0

@pytest.mark.parametrize("seed", SEEDS[:5])
def test_the_fixed_model_finds_the_optimum_and_nothing_below(seed):
    """Under the fixing at the optimum, task sets included, CP-SAT proves the brute
    force's optimum (its plan passes `evaluate` in `Solver.solve`); under one just below
    it there is no plan at all (the fixing is valid for that bound too)."""
    instance, _, found = _feasible_mission(seed)
    solver = Solver(instance)
    mission = solver.mission
    relaxations = Relaxations(mission)
    for name in SUMMED:
        relaxations.bounds((name,))
        duals = relaxations.columns.duals[name, None]
        through = through_bounds(relaxations.columns, duals)
        optimum = found.optima[name]
        columns = relaxations.columns  # with each UAV's task sets
        result = solver.solve((name,), restriction=fix(mission, duals, through, optimum,
                                                        columns))
        assert result.status == Status.OPTIMAL, name
        assert result.value == pytest.approx(optimum, rel=1e-6, abs=1e-9), name
        below = optimum * (1 - 1e-3) - mission.resolution(name)
        result = solver.solve((name,), restriction=fix(mission, duals, through, below,
                                                        columns))
        assert result.status == Status.INFEASIBLE, name


def test_far_tasks_are_barred_and_the_optimum_stays():
    """split_clusters: two URAVs, two TPs 60 NM apart; one URAV flying both is the
    shortest plan. At its distance the second URAV may fly neither task (the
    interchangeable pair gets the same bars, so both are barred or neither), and the
    fixed model still proves the brute force's optimum."""
    instance = split_clusters()
    solver = Solver(instance)
    mission = solver.mission
    relaxations = Relaxations(mission)
    relaxations.bounds(("distance_nm",))
    duals = relaxations.columns.duals["distance_nm", None]
    optimum = brute_force(instance).optima["distance_nm"].value
    fixing = fix(mission, duals, through_bounds(relaxations.columns, duals), optimum)
    by_task = {}
    for t, u in fixing.barred:
        by_task.setdefault(t, set()).add(u)
    assert all(len(uavs) == 2 for uavs in by_task.values())
    result = solver.solve(("distance_nm",), restriction=fixing)
    assert result.status == Status.OPTIMAL
    assert result.value == pytest.approx(optimum, rel=1e-6)


@pytest.mark.parametrize("name", ["hand"])
def test_a_bound_below_the_relaxation_bars_every_pair(name):
    """A bound below the Lagrangian bound leaves no route cheap enough: every pair of a
    UAV with routes is barred, and the model has no plan."""
    instance = load(name)
    solver = Solver(instance)
    mission = solver.mission
    relaxations = Relaxations(mission)
    relaxations.bounds(("distance_nm",))
    duals = relaxations.columns.duals["distance_nm", None]
    fixing = fix(mission, duals, through_bounds(relaxations.columns, duals), duals.bound - 1.0)
    assert fixing.barred == frozenset(mission.x)
    assert solver.solve(("distance_nm",), restriction=fixing).status == Status.INFEASIBLE


def test_a_pair_no_route_flies_is_barred_at_every_level():
    """A pair whose routes' bound is infinite (the UAV has no route through the task) is
    barred whatever the threshold; a finite bound only above its UAV's threshold (t25_s2
    had five such pairs left open at every level)."""
    from mpp.cp.fixing import barred

    through = {(0, 0): math.inf, (1, 0): 5.0, (2, 1): 5.0, (3, 1): math.inf}
    assert barred(through, {0: 10.0, 1: 1.0}) == {(0, 0), (2, 1), (3, 1)}
    assert barred(through, {0: math.inf, 1: math.inf}) == {(0, 0), (3, 1)}


@pytest.mark.parametrize("seed", SEEDS[:3])
def test_optimize_proves_by_the_levels_what_cp_sat_left_open(seed):
    """`optimize`'s way on when CP-SAT left an objective unproven without a plan
    (`_prove_by_fixing` from the hint alone, here the brute force's fastest plan): the
    relaxation and the fixing levels prove the brute force's optimum of each summed
    objective."""
    from mpp.cp.solve import Result, _prove_by_fixing

    instance, _, found = _feasible_mission(seed)
    solver = Solver(instance)
    hint = found.plans["makespan_h"]
    for name in SUMMED:
        unknown = Result(Status.UNKNOWN, (name,), None, None, None, None, None, 0.0)
        result = _prove_by_fixing(solver, unknown, hint, 60.0, None)
        assert result.status == Status.OPTIMAL, name
        assert result.value == pytest.approx(found.optima[name], rel=1e-6, abs=1e-9), name
        assert result.bound <= result.value
        assert evaluate(instance, result.plan).feasible


def test_a_level_cut_short_before_any_bound_still_reports_the_relaxations(monkeypatch):
    """A level whose CP-SAT solve ends with neither plan nor bound (as at a deadline)
    proves what the duals do, L, and is the last: its bound is L, not minus infinity."""
    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.UNKNOWN, (name,), None, None, None, None, None, 0.0))
    reached = list(levels(solver, relaxations.columns, duals, found.optima[name] * 2))
    assert len(reached) == 1 and reached[0].bound == duals.bound
    assert duals.bound <= found.optima[name]


@pytest.mark.parametrize("seed", SEEDS[:4])
def test_the_pairs_bounds_give_up_only_where_the_first_level_would_be_skipped(
        seed, monkeypatch):
    """`levels` stops bounding pairs once the first level cannot bar ``min_barred`` of
    them. Where it must settle more than every pair (`MIN_SETTLED` above 1), it solves a
    first level exactly where the pairs' bounds, all of them, bar at least that share
    there, at every share; where it settles every pair (here each UAV's task sets are
    listed), always, and where a bound already known puts it more than `SETTLED_REACH`
    above L only while it settles every pair; and a bound it gives up on is
    one the pairs' bounds need not give (`through_bounds` stops starting solves, and
    every bound it gave is the full run's)."""
    import mpp.cp.fixing
    from mpp.cp.fixing import FIXING_STEP, SETTLED_REACH, Ladder, fix, settled

    found, solver, relaxations, duals = _distance_duals(seed)
    name = "distance_nm"
    best = found.optima[name] * 2
    through = through_bounds(relaxations.columns, duals)
    level = duals.bound + FIXING_STEP * abs(duals.bound)
    first = fix(solver.mission, duals, {}, level, relaxations.columns)
    assert first.sets.keys() == duals.least.keys()  # so the ladder bounds no pair
    share = len(first.barred) / len(solver.mission.x)
    monkeypatch.setattr(mpp.cp.fixing, "MIN_SETTLED", 1.1)
    for min_barred in (share / 2, share, min(1.0, share + 0.01), 1.0):
        solved = list(levels(solver, relaxations.columns, duals, best,
                             min_barred=min_barred))
        assert bool(solved) == (len(first.barred) >= min_barred * len(solver.mission.x)), (
            min_barred)
    monkeypatch.setattr(mpp.cp.fixing, "MIN_SETTLED", 1.0)
    fixing = fix(solver.mission, duals, through, level, relaxations.columns)
    assert settled(solver.mission, fixing) == len(solver.mission.x)
    assert list(levels(solver, relaxations.columns, duals, best, min_barred=1.0))
    near = Ladder(solver, relaxations.columns, duals, best, min_barred=1.0,
                  known=duals.bound + 1e-3 * abs(duals.bound))
    assert list(near.climb())  # a first level near L: settling is enough
    far_above = duals.bound + (SETTLED_REACH - FIXING_STEP + 1e-3) * abs(duals.bound)
    far = Ladder(solver, relaxations.columns, duals, best, min_barred=1.0, known=far_above)
    assert list(far.climb())  # far above L settling every pair is enough, few pairs open
    open_pairs = mpp.cp.fixing.FAR_OPEN_PAIRS
    monkeypatch.setattr(mpp.cp.fixing, "FAR_OPEN_PAIRS", 0)
    crowded = Ladder(solver, relaxations.columns, duals, best, min_barred=1.0, known=far_above)
    assert list(crowded.climb()) == [] and crowded.skipped is not None  # too many open
    monkeypatch.setattr(mpp.cp.fixing, "FAR_OPEN_PAIRS", open_pairs)
    listing = mpp.cp.fixing.task_sets
    unlisted = min(u for _, u in solver.mission.x if u in duals.least)
    monkeypatch.setattr(mpp.cp.fixing, "task_sets", lambda columns, name, u, *args: (
        None if u == unlisted else listing(columns, name, u, *args)))
    monkeypatch.setattr(mpp.cp.fixing, "through_bounds", lambda *args, **kwargs: {})
    part = Ladder(solver, relaxations.columns, duals, best, min_barred=1.0, known=far_above)
    assert list(part.climb()) == [] and part.over  # one UAV's pairs unsettled: it is not
    barred_part, settled_part = part.skipped
    assert barred_part <= settled_part < len(solver.mission.x) and near.skipped is None
    some = through_bounds(relaxations.columns, duals, give_up=lambda done: len(done) > 0)
    assert 0 < len(some) < len(through)
    assert all(some[pair] == through[pair] for pair in some)


def test_the_ladder_bounds_the_pairs_of_the_uavs_whose_sets_are_not_listed(monkeypatch):
    """A UAV's task sets bar its tasks in none of them, so a ladder bounds the pairs
    (`through_bounds`) only of the UAVs whose sets a level does not list: none where
    every UAV is listed, and only u's (and its twins') where u's are not (a stub). Both
    ladders prove the optimum, and every pair barred by the sets is one that no plan
    within the level flies (`test_every_plan_within_the_bound_keeps_the_fixing`)."""
    import mpp.cp.fixing
    from mpp.cp.fixing import Ladder, _twins

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    best = found.optima["distance_nm"]
    listed = Ladder(solver, relaxations.columns, duals, best)
    assert list(listed.climb())[-1].result.status == Status.OPTIMAL
    assert listed.through == {} and listed.bounded == set()
    u = min(duals.least)
    real = mpp.cp.fixing.task_sets
    monkeypatch.setattr(mpp.cp.fixing, "task_sets", lambda columns, name, w, *rest: (
        None if w == u else real(columns, name, w, *rest)))
    unlisted = Ladder(solver, relaxations.columns, duals, best)
    assert list(unlisted.climb())[-1].result.status == Status.OPTIMAL
    assert unlisted.bounded == {u} and unlisted.through
    assert {w for _, w in unlisted.through} <= set(_twins(solver.mission).get(u, (u,)))


@pytest.mark.parametrize("seconds, solved", [(0.0, None), (250.0, 1), (3600.0, 1)])
def test_no_level_starts_with_less_time_left_than_the_last_took(seconds, solved, monkeypatch):
    """Each level proven empty (here by a stub, in ``seconds``) is followed by the next,
    up to the best plan, unless the time left is less than the next is expected to take,
    `LEVEL_GROWTH` times as long as the last (250 s of 600: the next would take about
    750 s), so the ladder stops there."""
    import time

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    best = duals.bound * 1.1
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.INFEASIBLE, (name,), None, None, None, None, None, seconds))
    reached = list(levels(solver, relaxations.columns, duals, best,
                          deadline=time.monotonic() + 600.0))
    assert all(level.result.status == Status.INFEASIBLE for level in reached)
    if solved is None:  # 0.25 %, 0.375 %, ... up to the best plan's 10 %
        assert len(reached) > 1 and reached[-1].most == best
    else:
        assert len(reached) == solved


@pytest.mark.parametrize("best, seconds, climbed", [
    # the top 0.125 % above the second level: skipped for the top, expected in 65.4 s
    (0.005, 10.0, [0.0025, 0.005]),
    # the top expected in 654 s: the second level, then the top, expected in 218 s
    (0.005, 100.0, [0.0025, 0.00375, 0.005]),
    (0.005, 250.0, [0.0025]),  # the second level is expected in 750 s
    # the top 0.356 % above the fourth level (1.42 times as far): that level is
    # solved, though the top would fit
    (0.012, 10.0, [0.0025, 0.00375, 0.005625, 0.0084375, 0.012]),
])
def test_a_level_just_below_the_top_is_skipped_where_the_top_is_expected_to_fit(
        best, seconds, climbed, monkeypatch):
    """With the best plan ``best`` above L and every level proven empty (a stub) in
    ``seconds``, 600 s left: after the first level (0.25 %) the next lies 0.375 % above
    L. Where the top lies within `FIXING_STEP` above that level, the level is skipped
    for the top if the top is expected to fit (twice as far as the first level: in
    3 ** (log 2 / log 1.5) = 6.54 times its time), and solved if not; the top after it,
    4/3 as far, is expected in 2.18 times its time. A level farther below the top is
    solved even where the top would fit: it bounds the plans if the top is cut short."""
    import time

    from mpp.cp.fixing import Ladder, expected_seconds

    assert expected_seconds(1.0, 0.0025, 0.005) == pytest.approx(6.5410, abs=1e-4)
    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.INFEASIBLE, (name,), None, None, None, None, None, seconds))
    ladder = Ladder(solver, relaxations.columns, duals, duals.bound * (1 + best))
    steps = [level.most / duals.bound - 1
             for level in ladder.climb(time.monotonic() + 600.0)]
    assert steps == pytest.approx(climbed)


def test_a_closer_level_is_started_with_less_time_left(monkeypatch):
    """The top 1.2 times as far above L as the first level (proven empty in 250 s, 600 s
    left) is expected in 250 * 3 ** (log 1.2 / log 1.5) = 410 s, so it is started; a
    level 1.5 times as far would not be (750 s)."""
    import time

    from mpp.cp.fixing import Ladder

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.INFEASIBLE, (name,), None, None, None, None, None, 250.0))
    ladder = Ladder(solver, relaxations.columns, duals, duals.bound * 1.003)
    steps = [level.most / duals.bound - 1
             for level in ladder.climb(time.monotonic() + 600.0)]
    assert steps == pytest.approx([0.0025, 0.003]) and ladder.over


def test_a_ladder_cut_short_goes_on_halfway_to_the_last_level_proven(monkeypatch):
    """Here CP-SAT (a stub) proves every level up to 1.6 % above L empty and is cut short
    above it. The first climb goes 0.25 % above L and on, each level `LEVEL_RATIO` times
    as far, up to the first level above 1.6 %, and stops there. The next climb halves the
    way between that level and the last proven (1.58 %, proven) and ends the ladder: the
    next step would be less than `FIXING_STEP`. A third climb solves nothing."""
    from mpp.cp.fixing import FIXING_STEP, LEVEL_RATIO, Ladder

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    empty_up_to = duals.bound * 1.016

    def solve(*args, restriction, **kwargs):
        status = Status.INFEASIBLE if restriction.most <= empty_up_to else Status.UNKNOWN
        return Result(status, (name,), None, None, None, None, None, 1.0)

    _stub_cp(monkeypatch, solver, solve)
    ladder = Ladder(solver, relaxations.columns, duals, duals.bound * 1.1)

    def steps(levels):
        return [level.most / duals.bound - 1 for level in levels]

    climbed = list(ladder.climb())
    expected = [FIXING_STEP * LEVEL_RATIO ** k for k in range(6)]
    assert steps(climbed) == pytest.approx(expected)
    assert [level.result.status for level in climbed] == [Status.INFEASIBLE] * 5 + [
        Status.UNKNOWN]
    assert not ladder.over
    resumed = list(ladder.climb())
    assert steps(resumed) == pytest.approx([(expected[4] + expected[5]) / 2])
    assert resumed[0].bound == pytest.approx(duals.bound * (1 + (expected[4] + expected[5]) / 2))
    assert ladder.over and list(ladder.climb()) == []


def test_a_level_just_below_the_best_plan_is_skipped_for_it(monkeypatch):
    """With the best plan 0.1 % above the fifth level of the geometric climb (L + 1.27 %),
    the climb goes from the fourth level straight to the best plan: a level that close
    below it proves little more than the fourth and costs about as much as the top."""
    from mpp.cp.fixing import FIXING_STEP, LEVEL_RATIO, Ladder

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    geometric = [FIXING_STEP * LEVEL_RATIO ** k for k in range(5)]
    top = geometric[-1] + 0.001
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.INFEASIBLE, (name,), None, None, None, None, None, 1.0))
    ladder = Ladder(solver, relaxations.columns, duals, duals.bound * (1 + top))
    climbed = [level.most / duals.bound - 1 for level in ladder.climb()]
    assert climbed == pytest.approx([*geometric[:4], top])
    assert ladder.over


def test_a_ladder_starts_above_a_bound_already_known(monkeypatch):
    """With a bound 1 % above L known (the start tree's), the first level lies
    `FIXING_STEP` above it and the next `LEVEL_RATIO` times as far above L as that one;
    with a known bound at the best plan, no level is solved; a level cut short states
    the known bound, not L."""
    from mpp.cp.fixing import FIXING_STEP, LEVEL_RATIO, Ladder

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.INFEASIBLE, (name,), None, None, None, None, None, 1.0))
    best = duals.bound * 1.1
    known = duals.bound * 1.01
    climbed = [level.most / duals.bound - 1
               for level in Ladder(solver, relaxations.columns, duals, best, known=known).climb()]
    first = 0.01 + FIXING_STEP
    assert climbed[:2] == pytest.approx([first, LEVEL_RATIO * first])
    ladder = Ladder(solver, relaxations.columns, duals, best, known=best)
    assert ladder.over and list(ladder.climb()) == []
    _stub_cp(monkeypatch, solver, lambda *args, **kwargs: Result(
        Status.UNKNOWN, (name,), None, None, None, None, None, 0.0))
    cut, = Ladder(solver, relaxations.columns, duals, best, known=known).climb()
    assert cut.bound == pytest.approx(known)  # cut short at once, it still states known


def test_a_front_ladder_ends_its_margin_below_the_best_plan(monkeypatch):
    """With ``close``, the last level lies that far below the best plan, unhinted (no
    plan is expected there): proven empty, it ends the ladder with the bound
    best / (1 + close), which a front's certificate counts as the best plan's (within
    the sweep's tie step)."""
    from mpp.cp.fixing import TOP_MARGIN, Ladder
    from mpp.mobb.certificate import _attained

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    best = duals.bound * 1.004
    hints = []

    def solve(*args, hint=None, **kwargs):
        hints.append(hint)
        return Result(Status.INFEASIBLE, (name,), None, None, None, None, None, 1.0)

    _stub_cp(monkeypatch, solver, solve)
    ladder = Ladder(solver, relaxations.columns, duals, best, hint=found.plans[name],
                    close=TOP_MARGIN)
    climbed = list(ladder.climb())
    assert ladder.over and climbed[-1].most == pytest.approx(best / (1 + TOP_MARGIN))
    assert climbed[-1].bound == climbed[-1].most < best and hints[-1] is None
    assert _attained([(best, 1.0)], climbed[-1].bound)


def test_optimize_keeps_the_relaxations_bound_when_no_level_is_reached(monkeypatch):
    """`_prove_by_fixing` whose levels yield nothing (the time ran out in the pairs'
    bounds) still reports the route relaxation's bound, which holds for every plan:
    CP-SAT's, here none, is not all it proved."""
    import mpp.cp.fixing
    from mpp.cp.columns import relaxation_bounds
    from mpp.cp.solve import _prove_by_fixing

    instance, _, found = _feasible_mission(SEEDS[1])
    solver = Solver(instance)
    hint = found.plans["makespan_h"]
    name = "distance_nm"
    relaxed = relaxation_bounds(solver.mission, [name], plans=[hint])[name]
    monkeypatch.setattr(mpp.cp.fixing, "levels", lambda *args, **kwargs: iter(()))
    unknown = Result(Status.UNKNOWN, (name,), None, None, None, None, None, 0.0)
    result = _prove_by_fixing(solver, unknown, hint, 60.0, None)
    assert result.bound == pytest.approx(relaxed, rel=1e-6)
    assert 0 < result.bound <= found.optima[name] * (1 + 1e-9)


def test_optimize_flies_the_relaxations_routes_before_the_levels(monkeypatch):
    """`_prove_by_fixing` from a poor hint (the brute force's fastest plan, for distance)
    and no level: the plan that flies the route relaxation's best choice is kept, no
    longer than the hint, and reported feasible, not optimal (it is optimal only among
    the plans that fly its routes' tasks). The mission's fastest plan is 51 % longer
    than its shortest."""
    import mpp.cp.fixing
    from mpp.cp.solve import _prove_by_fixing

    instance, _, found = _feasible_mission(SEEDS[6])
    solver = Solver(instance)
    hint = found.plans["makespan_h"]
    name = "distance_nm"
    hinted = evaluate(instance, hint).objectives[name]
    assert hinted > 1.1 * found.optima[name]
    monkeypatch.setattr(mpp.cp.fixing, "levels", lambda *args, **kwargs: iter(()))
    unknown = Result(Status.UNKNOWN, (name,), None, None, None, None, None, 0.0)
    result = _prove_by_fixing(solver, unknown, hint, 60.0, None)
    assert result.plan is not None and evaluate(instance, result.plan).feasible
    assert found.optima[name] * (1 - 1e-9) <= result.value < hinted
    assert result.status == Status.FEASIBLE and result.bound <= result.value


@pytest.mark.parametrize("seed", SEEDS[:5])
def test_has_plan_matches_the_brute_force(seed):
    """`Solver.has_plan` under a bound on distance: no plan just below the brute force's
    least distance (0.1 % below), a plan at it (plus the model's resolution)."""
    instance, _, found = _feasible_mission(seed)
    solver = Solver(instance)
    mm = solver.mission
    least = found.optima["distance_nm"]
    below = {"distance_nm": mm.to_units("distance_nm", least * (1 - 1e-3))}
    at = {"distance_nm": mm.to_units("distance_nm", least) + mm.resolution_units("distance_nm")}
    assert solver.has_plan(below, workers=1) is False
    assert solver.has_plan(at, workers=1) is True


def test_a_level_proven_empty_by_has_plan_is_not_minimised(monkeypatch):
    """Below the best plan a level asks `Solver.has_plan` first: where it proves the level
    empty the level is infeasible without a minimisation; where it finds a plan, the
    minimisation follows."""
    from mpp.cp.fixing import Ladder

    found, solver, relaxations, duals = _distance_duals(SEEDS[0])
    name = "distance_nm"
    minimised = []

    def solve(*args, **kwargs):
        minimised.append(kwargs["restriction"].most)
        return Result(Status.FEASIBLE, (name,), None, None, None, None, None, 1.0)

    monkeypatch.setattr(solver, "solve", solve)
    monkeypatch.setattr(solver, "has_plan", lambda *args, **kwargs: False)
    best = duals.bound * 1.1
    empty = list(Ladder(solver, relaxations.columns, duals, best, close=1e-4).climb())
    assert empty and all(level.result.status == Status.INFEASIBLE for level in empty)
    assert minimised == []
    monkeypatch.setattr(solver, "has_plan", lambda *args, **kwargs: True)
    first, = Ladder(solver, relaxations.columns, duals, best, close=1e-4).climb()
    assert first.result.status == Status.FEASIBLE and minimised == [first.most]

