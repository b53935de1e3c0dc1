"""The tree over coupled starts (`mpp.cp.start_tree`): never above a plan, and above the
route relaxation where two UAVs must fly a task together."""

from __future__ import annotations

import math
import random

import pytest
from bruteforce import _inst, _poly, _pt, brute_force
from random_missions import brute, small_mission

from mpp.cp.columns import ColumnGeneration, Relaxations, carried
from mpp.cp.model import MissionModel
from mpp.cp.relaxation import RoutingLP
from mpp.cp.start_tree import StartTree, coupled_tasks
from mpp.io import instance_from_dict
from mpp.model import OBJECTIVES

SEEDS = [f"startree:{k}" for k in range(10)]


def _below(bound: float, value: float) -> bool:
    return bound <= value + 1e-9 * max(1.0, abs(value))


def _sync(late_h: float) -> dict:
    """Two UAVs fly the MAP zone m1 together; one TP is fixed early, the other at
    ``late_h``: whoever flies them waits for the other at m1, or loiters between them."""
    return _inst(
        "sync_loiter", "A two-UAV MAP zone between an early and a late fixed TP.",
        [{"id": "male", "type": "MALE", "base": [-3.0, 40.0], "fuel_kg": 2500},
         {"id": "hale", "type": "HALE", "base": [-3.3, 40.2], "fuel_kg": 6000}],
        [{"id": "m1", "kind": "MAP", "uavs_required": 2, "duration_h": 1.0,
          "geometry": _poly((-3.1, 40.4), (-2.9, 40.4), (-2.9, 40.6), (-3.1, 40.6))},
         {"id": "a1", "kind": "TP", "geometry": _pt(-2.7, 40.3), "window": [0.5, 1.0]},
         {"id": "b1", "kind": "TP", "geometry": _pt(-3.4, 40.4),
          "window": [late_h, late_h + 0.5]}])


def _tree(mission: MissionModel, name: str) -> tuple[float, StartTree]:
    relaxations = Relaxations(mission)
    root = relaxations.bounds((name,))[name]
    return root, StartTree(mission, relaxations.columns, name, root)


@pytest.mark.parametrize("late_h", [3.0, 6.0, 9.0])
@pytest.mark.parametrize("name", ["distance_nm", "fuel_kg"])
def test_the_tree_lifts_the_relaxation_below_the_brute_force_optimum(late_h, name):
    """The relaxation lets each UAV fly m1 when it suits it; the pieces' windows make
    the routes wait, but no more than the best plan does."""
    instance = instance_from_dict(_sync(late_h))
    optimum = brute_force(instance, (name,)).optima[name].value
    root, tree = _tree(MissionModel(instance), name)
    lifted = tree.lift(math.inf, None)
    assert root < lifted - 1.0
    assert _below(lifted, optimum), (lifted, optimum)


def test_a_known_plan_closes_the_pieces_it_bounds():
    """With the optimum known, the tree returns at most it, and the halves that cannot
    beat it are closed rather than split."""
    instance = instance_from_dict(_sync(6.0))
    optimum = brute_force(instance, ("distance_nm",)).optima["distance_nm"].value
    _, open_tree = _tree(MissionModel(instance), "distance_nm")
    _, closing = _tree(MissionModel(instance), "distance_nm")
    assert closing.lift(optimum, None) <= optimum
    open_tree.lift(math.inf, None)
    assert closing.pieces <= open_tree.pieces


def _coupled_mission(rng: random.Random) -> tuple:
    """The next random mission with a coupled task: its `Instance` and decision sets."""
    while True:
        _, instance, decision_sets = small_mission(rng, 800)
        if coupled_tasks(instance):
            return instance, decision_sets


@pytest.mark.parametrize("seed", SEEDS)
def test_the_tree_is_at_most_every_plan_of_random_missions(seed):
    """On random missions with Allen relations or multi-UAV tasks, no plan the brute
    force evaluates lies below the tree's bound after 30 halves."""
    instance, decision_sets = _coupled_mission(random.Random(seed))
    found = brute(instance, decision_sets)
    mission = MissionModel(instance)
    for name in ("distance_nm", "fuel_kg"):
        _, tree = _tree(mission, name)
        lifted = tree.lift(math.inf, None, most_pieces=30)
        column = OBJECTIVES.index(name)
        assert all(_below(lifted, vector[column]) for vector in found.vectors)


def test_routes_carried_into_their_own_mission_keep_their_costs():
    """Re-checked and re-costed in the mission that priced them, the pricing's routes
    all fly, at the cost it gave them."""
    mission = MissionModel(instance_from_dict(_sync(6.0)))
    relaxations = Relaxations(mission)
    relaxations.bounds(("distance_nm",))
    priced = [r for r in relaxations.columns.routes if r.tasks]
    kept = carried(relaxations.columns, priced, "distance_nm")
    assert len(kept) == len(priced) > 0
    for before, after in zip(priced, kept, strict=True):
        assert after.values["distance_nm"] == pytest.approx(before.values["distance_nm"])
        assert after.back <= before.back


def test_routes_carried_into_a_narrow_window_cover_every_task_at_the_cold_bound():
    """Where m1 must start within its first half hour, a UAV that flies it cannot fly
    a1 (0.5-1 h) too, so none of the parent's routes through a1, all through m1, flies:
    their routes without a task and the sorties cover every task by as many UAVs as it
    needs, and the generation started from them reaches a cold one's bound."""
    instance = instance_from_dict(_sync(6.0))
    parent = Relaxations(MissionModel(instance))
    parent.bounds(("distance_nm",))
    routes = parent.columns.routes
    m1 = instance.task_index["m1"]
    q = parent.columns.relaxation.mission.time_unit_h
    late = {m1: (0, round(0.5 / q))}
    narrow = MissionModel(instance, q, symmetry_breaking=False, start_within=late)
    warm = ColumnGeneration(RoutingLP(narrow), [])
    kept = carried(warm, routes, "distance_nm")
    flying = {(k.u, k.path) for k in kept}
    through_a1 = [(r.u, r.path) for r in routes if instance.task_index["a1"] in r.tasks]
    assert through_a1 and not flying.intersection(through_a1)
    for t, task in enumerate(instance.tasks):
        assert len({r.u for r in kept if t in r.tasks}) >= task.uavs_required, task.id
    warm.routes = kept
    cold = ColumnGeneration(RoutingLP(MissionModel(instance, q, symmetry_breaking=False,
                                                   start_within=late)), [])
    # both stop where no column enters by more than `_enters`' 1e-6 of its cost
    assert warm.bound("distance_nm") == pytest.approx(cold.bound("distance_nm"), rel=1e-5)
