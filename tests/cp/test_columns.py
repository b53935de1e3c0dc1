"""The route relaxation (`mpp.cp.columns`) against hand optima and the brute force: never
above an optimum or a plan, never below the routing relaxation, exact where one UAV
flies every task, and valid however early it stops."""

from __future__ import annotations

import itertools
import math
import random
from pathlib import Path

import pytest
from bruteforce import INSTANCES, brute_force, brute_force_named, load, split_clusters
from random_missions import brute, small_mission
from test_relaxation import _two_clusters

import mpp.cp.columns as columns
import mpp.cp.labelling as labelling
import mpp.cp.relaxation as relaxation
from mpp.cp.columns import ColumnGeneration, Relaxations, plan_routes, relaxation_bounds
from mpp.cp.floors import SUMMED
from mpp.cp.model import MissionModel
from mpp.cp.relaxation import RoutingLP, routing_bounds
from mpp.cp.solve import optimize
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict, load_instance
from mpp.model import OBJECTIVES

SEEDS = [f"columns:{k}" for k in range(12)]
LADDER = Path(__file__).resolve().parents[2] / "instances" / "ladder"


def _below(bound: float, value: float) -> bool:
    return bound <= value + 1e-9 * max(1.0, abs(value))


@pytest.mark.parametrize("name", sorted(INSTANCES))
def test_bounds_lie_between_the_flows_and_the_brute_force_optima(name):
    """On every named tiny mission (windows, loiter, a two-UAV map, NFZs, GCS rules)."""
    mission = MissionModel(load(name))
    bounds = relaxation_bounds(mission, SUMMED)
    flows = routing_bounds(mission, SUMMED)
    optima = brute_force_named(name).optima
    for objective in SUMMED:
        assert _below(bounds[objective], optima[objective].value), objective
        assert _below(flows[objective], bounds[objective]), objective


@pytest.mark.parametrize("seed", SEEDS)
def test_bounds_are_at_most_every_plan_of_random_missions(seed):
    """On random missions (NFZs, Allen and vehicle dependencies, multi-UAV maps, binding
    limits), started from the optimal plans' routes, no plan the brute force evaluates
    is below a route bound."""
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    found = brute(instance, decision_sets)
    mission = MissionModel(instance)
    plans = [optimize(instance, [name]).plan for name in ("distance_nm", "makespan_h")
             if found.vectors]  # infeasible missions have no plan to start from
    bounds = relaxation_bounds(mission, SUMMED, plans=[p for p in plans if p is not None])
    for vector in found.vectors:
        for objective, value in zip(OBJECTIVES, vector, strict=True):
            if objective in bounds:
                assert _below(bounds[objective], value), (objective, bounds[objective], value)


@pytest.mark.parametrize("seed", SEEDS[:6])
def test_a_generation_cut_short_is_still_a_bound(seed, monkeypatch):
    """One master LP and pricing solves of almost no effort: the Lagrangian bound of
    whatever duals the first master gives is still below every plan."""
    monkeypatch.setattr(columns, "MAX_ITERATIONS", 1)
    monkeypatch.setattr(columns, "QUICK_EFFORT", 1e-4)
    monkeypatch.setattr(columns, "FULL_EFFORT", 1e-4)
    rng = random.Random(seed)
    while True:  # a mission with plans, so that the bound is held to something
        _, instance, decision_sets = small_mission(rng, 800)
        found = brute(instance, decision_sets)
        if found.vectors:
            break
    generation = ColumnGeneration(RoutingLP(MissionModel(instance)))
    for objective in SUMMED:
        bound = generation.bound(objective)
        least = min(vector[OBJECTIVES.index(objective)] for vector in found.vectors)
        assert _below(bound, least), objective


def test_one_uav_makes_the_master_integral(monkeypatch):
    """One URAV and three TPs (`test_relaxation._two_clusters`): the master must put all
    its weight on routes through every task, so the route bound is the tour itself,
    even from the flows' first LP (no subtour cuts, some 120 NM short of the tour)."""
    instance = instance_from_dict(_two_clusters())
    optimum = brute_force(instance, ["distance_nm"]).optima["distance_nm"].value
    monkeypatch.setattr(relaxation, "MAX_ROUNDS", 1)
    mission = MissionModel(instance)
    uncut = routing_bounds(mission, ["distance_nm"])["distance_nm"]
    bound = relaxation_bounds(mission, ["distance_nm"])["distance_nm"]
    assert uncut < optimum - 100
    # the pricing floors each of the tour's 4 legs and 3 tasks to 1 / COST_SCALE
    assert optimum - 7 / columns.COST_SCALE <= bound <= optimum


def test_plan_routes_are_the_plans_sorties_at_their_values():
    """A plan's routes: one per flying UAV, its tasks, and what the evaluator says it
    spends (their sum is the plan's objective)."""
    instance = load("fixed_windows")
    plan = optimize(instance, ["distance_nm"]).plan
    routes = plan_routes(MissionModel(instance), [plan])
    assert {instance.uavs[r.u].id for r in routes} == set(plan.uavs)
    for route in routes:
        uav_id = instance.uavs[route.u].id
        assert route.tasks == {instance.task_index[t] for t in plan.uavs[uav_id].sequence}
    total = sum(r.values["distance_nm"] for r in routes)
    assert total == pytest.approx(evaluate(instance, plan).objectives["distance_nm"], rel=1e-9)


@pytest.mark.parametrize("seed", SEEDS[:8])
def test_bounds_under_a_makespan_cap_are_at_most_every_plan_under_it(seed):
    """Capped at each makespan the brute force reaches (the edge of the cap included),
    no plan of at most that makespan is below the route bound of distance."""
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    found = brute(instance, decision_sets)
    relaxations = Relaxations(MissionModel(instance))
    relaxations.bounds(["distance_nm"])
    d, m = OBJECTIVES.index("distance_nm"), OBJECTIVES.index("makespan_h")
    for cap in sorted({vector[m] for vector in found.vectors}):
        bound = relaxations.bound_by_makespan("distance_nm", cap)
        least = min(vector[d] for vector in found.vectors if vector[m] <= cap)
        assert _below(bound, least), (cap, bound, least)


def test_a_makespan_cap_lifts_the_bound_past_the_faster_plans():
    """One UAV flying both tasks (the shortest plan) takes longer than two splitting them
    (`bruteforce.split_clusters`), so capped at the fastest plan's makespan the bound
    rises above the shortest plan, and stays at most the fastest plan."""
    instance = split_clusters()
    vectors = brute(instance).vectors
    d, m = OBJECTIVES.index("distance_nm"), OBJECTIVES.index("makespan_h")
    shortest, fastest = min(vectors, key=lambda v: v[d]), min(vectors, key=lambda v: v[m])
    assert fastest[m] < shortest[m] - 0.1 and shortest[d] < fastest[d] - 50
    bound = Relaxations(MissionModel(instance)).bound_by_makespan("distance_nm", fastest[m])
    assert shortest[d] + 50 < bound
    assert _below(bound, fastest[d])


@pytest.mark.parametrize("seed", SEEDS[:4])
def test_labellings_that_give_up_leave_bounds_under_every_plan(seed, monkeypatch):
    """Every labelling outgrows its labels at once: CP-SAT prices each UAV instead, over
    every plan and under each makespan cap, and no bound is above a plan it covers."""
    monkeypatch.setattr(labelling, "MAX_LABELS", 0)
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    found = brute(instance, decision_sets)
    relaxations = Relaxations(MissionModel(instance))
    d, m = OBJECTIVES.index("distance_nm"), OBJECTIVES.index("makespan_h")
    over_all = relaxations.bounds(["distance_nm"])["distance_nm"]
    for cap in sorted({vector[m] for vector in found.vectors}):
        bound = relaxations.bound_by_makespan("distance_nm", cap)
        least = min(vector[d] for vector in found.vectors if vector[m] <= cap)
        assert _below(over_all, least) and _below(bound, least), (cap, bound, least)


def test_uncalm_duals_are_priced_by_cp_sat_and_calm_ones_by_the_labellings(monkeypatch):
    """Over every plan the first duals priced are the routing LP's, the stability centre,
    and calm; after them the smoothed duals are calm from the iteration after the first
    positive Lagrangian bound on, and under a makespan cap from the start; only calm
    duals reach a labelling, and a labelling that gave up under a cap is tried again
    only under a tighter one."""
    instance = load_instance(LADDER / "t6_s1.json")
    calls: list[tuple[int | None, bool, float, int]] = []
    labelled: list[int] = []
    priced: list[tuple[float, ...]] = []
    price, label = ColumnGeneration._price, labelling.Labelling.price

    def spy_price(self, name, duals, once, deadline, back_by, charge, calm):
        before = len(labelled)
        answer = price(self, name, duals, once, deadline, back_by, charge, calm)
        calls.append((back_by, calm, answer[0], len(labelled) - before))
        priced.append(tuple(duals))
        return answer

    def spy_label(self, *args, **kwargs):
        labelled.append(self.rules.u)
        return label(self, *args, **kwargs)

    monkeypatch.setattr(ColumnGeneration, "_price", spy_price)
    monkeypatch.setattr(labelling.Labelling, "price", spy_label)
    relaxations = Relaxations(MissionModel(instance))
    relaxations.bounds(["distance_nm"])
    over_all = [c for c in calls if c[0] is None]
    assert priced[0] == relaxations.flows.duals["distance_nm"] and over_all[0][1]
    assert not over_all[1][1]  # a fifth of them the first master's, mostly its penalties
    for before, after in itertools.pairwise(over_all[1:]):
        assert after[1] == (before[1] or before[2] > 0)
    assert all(count == 0 for _, calm, _, count in over_all if not calm)
    assert any(count > 0 for *_, count in over_all)
    calls.clear()
    relaxations.bound_by_makespan("distance_nm", 100.0)
    assert calls and all(calm for _, calm, _, _ in calls)
    generation, u = relaxations.columns, relaxations.columns.flyers[0]
    generation._gave_up[u] = 1000  # as if its labelling gave up when back by 1000 units
    assert generation._labels(u, 999)
    assert not generation._labels(u, 1000) and not generation._labels(u, math.inf)


@pytest.mark.parametrize("name", sorted(INSTANCES))
def test_any_stability_centre_converges_to_the_same_bound(name):
    """Over every plan with no centre (the routing LP unsolved), smoothed towards the
    routing LP's duals or towards ten times the slacks' penalties, the generation ends
    at the same master optimum (within the pricing's rounding), each below the brute
    force's: the centre changes the way there, not the bound."""
    mission = MissionModel(load(name))
    optimum = brute_force_named(name).optima["distance_nm"].value
    solved, high = RoutingLP(mission), RoutingLP(mission)
    solved.bound("distance_nm")
    penalties = ColumnGeneration(high)._penalties("distance_nm")
    high.duals["distance_nm"] = tuple(10 * p for p in penalties)
    found = [ColumnGeneration(flows).bound("distance_nm")
             for flows in (RoutingLP(mission), solved, high)]
    assert all(_below(bound, optimum) for bound in found), (found, optimum)
    assert max(found) - min(found) <= 1e-4 * optimum, found  # the pricing's rounding
