"""Plans from the route relaxation's columns (`mpp.cp.covers`): feasible, within their
bounds, never better than the brute force, and the best plan where the routes are
the plans."""

from __future__ import annotations

import random
import time

import pytest
from bruteforce import split_clusters
from random_missions import brute, small_mission

import mpp.cp.covers as covers
from mpp.cp.columns import Relaxations
from mpp.cp.covers import route_plan
from mpp.cp.solve import Result, Solver, Status
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict
from mpp.model import OBJECTIVES

OBJECTIVES_2 = ("distance_nm", "makespan_h")
D, M = OBJECTIVES.index("distance_nm"), OBJECTIVES.index("makespan_h")


def _plan(solver: Solver, relaxations: Relaxations, makespan: float | None = None):
    mm = solver.mission
    bounds = {} if makespan is None else {
        "makespan_h": mm.to_units("makespan_h", makespan) + mm.resolution_units("makespan_h")}
    return route_plan(solver, relaxations.columns, OBJECTIVES_2, bounds, time.monotonic() + 60)


def test_the_routes_choice_is_the_shortest_plan_and_under_a_cap_the_fastest():
    """`bruteforce.split_clusters`: the route relaxation is exact there, so its best
    choice flies both tasks with one UAV (the shortest plan), and under the fastest
    plan's makespan with two (the fastest plan)."""
    instance = split_clusters()
    vectors = brute(instance).vectors
    shortest, fastest = min(vectors, key=lambda v: v[D]), min(vectors, key=lambda v: v[M])
    solver = Solver(instance)
    relaxations = Relaxations(solver.mission)
    relaxations.bounds(["distance_nm"])
    result = _plan(solver, relaxations)
    assert result.objectives["distance_nm"] == pytest.approx(shortest[D], rel=1e-6)
    relaxations.bound_by_makespan("distance_nm", fastest[M])
    capped = _plan(solver, relaxations, fastest[M])
    assert capped.objectives["makespan_h"] == pytest.approx(fastest[M], rel=1e-6)
    assert capped.objectives["distance_nm"] == pytest.approx(fastest[D], rel=1e-6)


@pytest.mark.parametrize("seed", [f"covers:{k}" for k in range(10)])
def test_route_plans_are_feasible_within_their_cap_and_no_better_than_brute_force(seed):
    """Random missions (Allen and vehicle dependencies across UAVs, which the routes
    leave out: the cores cut such choices): each plan passes the evaluator, keeps its
    makespan cap, and is no shorter than the brute force's shortest plan under it."""
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    vectors = brute(instance, decision_sets).vectors
    if not vectors:
        return
    solver = Solver(instance)
    relaxations = Relaxations(solver.mission)
    relaxations.bounds(["distance_nm"])
    for cap in (None, sorted(v[M] for v in vectors)[len(vectors) // 2]):
        if cap is not None:
            relaxations.bound_by_makespan("distance_nm", cap)
        result = _plan(solver, relaxations, cap)
        if result is None:
            continue
        verdict = evaluate(instance, result.plan)
        assert verdict.feasible
        values = verdict.objectives
        if cap is not None:
            assert values["makespan_h"] <= cap + 2 * solver.mission.resolution("makespan_h")
        least = min(v[D] for v in vectors
                    if cap is None or v[M] <= values["makespan_h"] * (1 + 1e-9))
        assert values["distance_nm"] >= least * (1 - 1e-6)


def test_a_choice_without_a_core_is_cut_alone(monkeypatch):
    """Where no infeasible core is found in time, the choice itself is cut: the loop
    goes on to other choices, never the same one twice (a mission whose cheapest
    choices cannot be flown)."""
    monkeypatch.setattr(covers, "_core", lambda *args: [])
    _, instance, _ = small_mission(random.Random("covers:89"), 800)
    solver = Solver(instance)
    relaxations = Relaxations(solver.mission)
    relaxations.bounds(["distance_nm"])
    choices = []
    choose = relaxations.columns.cover

    def spy(*args, **kwargs):
        choice = choose(*args, **kwargs)
        choices.append(None if choice is None else frozenset(choice.items()))
        return choice

    monkeypatch.setattr(relaxations.columns, "cover", spy)
    _plan(solver, relaxations)
    tried = [c for c in choices if c is not None]
    assert len(tried) >= 2
    assert len(set(tried)) == len(tried)


def _triplets():
    """Three interchangeable URAVs (same type, base and fuel) and three tasks in one
    window, so each flies one."""
    where = [(-3.0, 40.3), (-2.8, 40.2), (-3.2, 40.1)]
    return instance_from_dict({
        "format": "mpp-instance/1", "name": "triplets",
        "uavs": [{"id": f"u{k}", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500}
                 for k in range(3)],
        "gcss": [{"id": "g", "position": [-3.0, 40.0], "max_uavs": 3, "types": ["URAV"],
                  "coverage_nm": 300}],
        "nfzs": [],
        "tasks": [{"id": f"t{k}", "kind": "TP", "window": [1.0, 1.5],
                   "geometry": {"type": "Point", "coordinates": [lon, lat]}}
                  for k, (lon, lat) in enumerate(where)],
        "dependencies": []})


def test_a_cut_holds_for_the_choice_it_came_from_where_the_uavs_are_relabelled(monkeypatch):
    """Interchangeable UAVs are relabelled to the model's order before a choice is
    flown; the cut must be written back in the choice's own numbering, or the same
    choice comes back. Every flight is made infeasible and no core is found: no choice
    is tried twice (before the cut was mapped back, 30 tries flew 2 choices)."""
    instance = _triplets()
    solver = Solver(instance)
    assert solver.mission.symmetry_breaking
    relaxations = Relaxations(solver.mission)
    relaxations.bounds(["distance_nm"])
    monkeypatch.setattr(covers, "_core", lambda *args: [])
    monkeypatch.setattr(solver, "solve", lambda *args, **kwargs: Result(
        Status.INFEASIBLE, ("distance_nm",), None, None, None, None, None, 0.0))
    choices = []
    choose = relaxations.columns.cover

    def spy(*args, **kwargs):
        choice = choose(*args, **kwargs)
        if choice is not None:
            choices.append(frozenset(choice.items()))
        return choice

    monkeypatch.setattr(relaxations.columns, "cover", spy)
    assert _plan(solver, relaxations) is None
    assert len(choices) >= 2
    assert len(set(choices)) == len(choices)
