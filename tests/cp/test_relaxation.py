"""The routing relaxation (`mpp.cp.relaxation`) against hand optima and the brute force:
never above an optimum, never below the floors, and its subtour cuts do bind."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from bruteforce import INSTANCES, brute_force, brute_force_named, instance_dict, load
from ortools.linear_solver import pywraplp
from random_missions import brute, small_mission

import mpp.cp.relaxation as relaxation
from mpp.cp.floors import SUMMED, floors
from mpp.cp.model import MissionModel
from mpp.cp.relaxation import routing_bounds
from mpp.io import instance_from_dict
from mpp.model import OBJECTIVES

SEEDS = [f"relaxation:{k}" for k in range(12)]


def _below(bound: float, value: float) -> bool:
    return bound <= value + 1e-9 * max(1.0, abs(value))


def test_the_hand_instance_is_out_task_and_back():
    """One URAV, one fixed TP 29.9783 NM north (`tests/cp/test_bruteforce.py`): one tour,
    so the LP is the tour itself, out and back, where the floors stop at the way out:
    2 L + 90 NM, 1 + 2 L / 120 h, 0.25 * 2 L + 15 kg, 5 * (1 + 2 L / 120)."""
    length = 29.9783
    hand = {"flight_time_h": 1 + 2 * length / 120, "cost": 5 * (1 + 2 * length / 120),
            "fuel_kg": 0.25 * 2 * length + 15, "distance_nm": 2 * length + 90}
    bounds = routing_bounds(MissionModel(load("hand")), OBJECTIVES)
    assert set(bounds) == set(SUMMED)
    for name, value in hand.items():
        assert bounds[name] == pytest.approx(value, rel=2e-6), name


@pytest.mark.parametrize("name", sorted(INSTANCES))
def test_bounds_lie_between_the_floors_and_the_brute_force_optima(name):
    """On every named tiny mission (windows, loiter, a two-UAV map, NFZs, GCS rules)."""
    mission = MissionModel(load(name))
    bounds = routing_bounds(mission, SUMMED)
    low = floors(mission)
    optima = brute_force_named(name).optima
    for objective in SUMMED:
        assert _below(bounds[objective], optima[objective].value), objective
        assert _below(low[objective], bounds[objective] * (1 + 1e-6)), objective


@pytest.mark.parametrize("seed", SEEDS)
def test_bounds_are_at_most_every_plan_of_random_missions(seed):
    """On random missions (NFZs, dependencies, multi-UAV maps, binding limits), no plan the
    brute force evaluates is below a routing bound."""
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    bounds = routing_bounds(MissionModel(instance), SUMMED)
    found = brute(instance, decision_sets)
    for vector in found.vectors:
        for objective, value in zip(OBJECTIVES, vector, strict=True):
            if objective in bounds:
                assert _below(bounds[objective], value), (objective, bounds[objective], value)


def _two_clusters() -> dict:
    """The hand mission's URAV with three TPs on its meridian instead of one: n1 0.02
    degree north of the base, f1 and f2 a degree north (60 NM) and 0.02 degree apart."""
    data = instance_dict("hand")
    data["name"] = "two_clusters"
    data["tasks"] = [{"id": tid, "kind": "TP", "duration_h": 0.1,
                      "geometry": {"type": "Point", "coordinates": [-3.0, lat]}}
                     for tid, lat in (("n1", 40.02), ("f1", 41.0), ("f2", 41.02))]
    return data


def test_subtour_cuts_lift_the_bound_to_the_tour(monkeypatch):
    """Without cuts the flows may serve the far pair by a 2-cycle between f1 and f2 and
    the near task by a 2.4 NM round trip, about 120 NM short of any tour; the cuts
    (the far pair must be entered from the base's side) lift the LP to the optimum."""
    instance = instance_from_dict(_two_clusters())
    optimum = brute_force(instance, ["distance_nm"]).optima["distance_nm"].value
    cut = routing_bounds(MissionModel(instance), ["distance_nm"])["distance_nm"]
    monkeypatch.setattr(relaxation, "MAX_ROUNDS", 1)  # the first LP only: no cuts
    uncut = routing_bounds(MissionModel(instance), ["distance_nm"])["distance_nm"]
    assert uncut < optimum - 100
    assert cut == pytest.approx(optimum, rel=1e-5)


def test_an_infeasible_first_lp_is_proven_infeasible():
    """A 4-task mission with no plan (a twins crosscheck's,
    `tests/data/crosscheck/infeasible_lp_tw27b_268.json`): its first LP is proven
    infeasible, where GLOP's dual simplex left it unsolved at the time limit (the
    certificate waited minutes there), and the bound is 0."""
    data = json.loads((Path(__file__).resolve().parents[1] / "data" / "crosscheck"
                       / "infeasible_lp_tw27b_268.json").read_text())
    instance = instance_from_dict(data)
    assert not brute(instance).vectors
    flows = relaxation.RoutingLP(MissionModel(instance))
    statuses = []
    solve = flows.lp.Solve

    def spy() -> int:
        statuses.append(solve())
        return statuses[-1]

    flows.lp.Solve = spy
    assert flows.bound("distance_nm", time_limit=5.0) == 0.0
    assert statuses == [pywraplp.Solver.INFEASIBLE]
