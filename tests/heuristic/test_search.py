"""The hybrid heuristic against the brute force and the judge, on tiny random missions
and the paper's instances."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from random_missions import brute, small_mission

from mpp.evaluate import evaluate
from mpp.heuristic import construct, lns_front
from mpp.heuristic.routes import Routes
from mpp.heuristic.tables import Tables
from mpp.io import load_front, load_instance

ROOT = Path(__file__).resolve().parents[2]
PAIR = ("distance_nm", "makespan_h")
PAPER = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")


def _weakly_dominated(point, vectors) -> bool:
    """Some vector is no worse than ``point`` everywhere (float noise allowed)."""
    return any(all(b <= p + 1e-9 * max(1.0, abs(p)) for b, p in zip(v, point, strict=True))
               for v in vectors)


def test_random_missions_get_plans_that_never_beat_the_brute_force():
    """On 30 tiny random missions (at most 1000 decision sets) with a feasible plan:
    every heuristic plan passes `evaluate` with the objectives it reports, none is better
    than the brute force's front (it would be a judge or timing bug), and nearly every
    mission gets a plan."""
    rng = random.Random(11)
    feasible = found = 0
    while feasible < 30:
        _, instance, decision_sets = small_mission(rng, limit=1000)
        reference = brute(instance, decision_sets)
        if not reference.vectors:
            continue
        feasible += 1
        front, _ = lns_front(instance, PAIR, iterations=150, seed=1)
        found += bool(len(front))
        vectors = reference.front(PAIR)
        for point, plan in zip(front.points, front.plans, strict=True):
            verdict = evaluate(instance, plan)
            assert verdict.feasible, verdict.violations
            assert point == tuple(verdict.objectives[o] for o in PAIR)
            assert _weakly_dominated(point, vectors), (point, vectors)
    assert found >= 28, f"plans for only {found} of 30 feasible missions"


@pytest.mark.parametrize("name", PAPER)
def test_paper_instances_reach_the_distance_optimum(name):
    """Within 400 steps the search finds each paper instance's least distance (the exact
    front's first point) to 1e-6."""
    instance = load_instance(ROOT / "instances" / f"{name}.json")
    exact = load_front(ROOT / "instances/fronts" / f"{name}__distance_nm__makespan_h.json",
                       instance)
    front, _ = lns_front(instance, PAIR, iterations=400, seed=1)
    best = min(p[0] for p in front.points)
    assert best == pytest.approx(min(p[0] for p in exact.points), rel=1e-6)


def test_same_seed_same_front_and_another_seed_explores_differently():
    instance = load_instance(ROOT / "instances/4e.json")
    a, _ = lns_front(instance, PAIR, iterations=120, seed=3)
    b, _ = lns_front(instance, PAIR, iterations=120, seed=3)
    assert a.points == b.points
    trajectories = {lns_front(instance, PAIR, iterations=60, seed=s)[0].stats["accepted"]
                    for s in range(4)}
    assert len(trajectories) > 1


def test_initial_plans_join_the_front():
    """An exact front given as ``initial`` is never lost: the result weakly dominates it."""
    instance = load_instance(ROOT / "instances/4d.json")
    exact = load_front(ROOT / "instances/fronts/4d__distance_nm__makespan_h.json", instance)
    front, _ = lns_front(instance, PAIR, iterations=5, seed=1, initial=exact.plans)
    for point in exact.points:
        assert _weakly_dominated(point, front.points)


@pytest.mark.parametrize("name", PAPER)
def test_the_search_guide_equals_the_judge(name):
    """`Routes.objectives` (the search's own figures) equals `evaluate`, for every
    objective, on the routes of a plan the search found."""
    instance = load_instance(ROOT / "instances" / f"{name}.json")
    front, _ = lns_front(instance, PAIR, iterations=20, seed=2)
    plan = front.plans[-1]
    routes = Routes.from_plan(Tables.build(instance), plan)
    assert routes.plan() == plan
    verdict = evaluate(instance, plan)
    for objective, value in routes.objectives().items():
        assert value == pytest.approx(verdict.objectives[objective], rel=1e-12, abs=1e-9)


def test_construction_places_every_task_of_the_instances_it_can():
    """Regret insertion alone gives a feasible plan on eight of the nine paper instances
    (instance 5's capacity-bound GCSs need the search)."""
    plans = {n: construct(load_instance(ROOT / "instances" / f"{n}.json")) for n in PAPER}
    for name, plan in plans.items():
        if plan is not None:
            assert evaluate(load_instance(ROOT / "instances" / f"{name}.json"), plan).feasible
    assert sum(p is not None for p in plans.values()) >= 8
