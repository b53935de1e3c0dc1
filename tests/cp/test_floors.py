"""The objective floors (`mpp.cp.floors`) against the brute force: never above an optimum."""

from __future__ import annotations

import random

import pytest
from bruteforce import INSTANCES, brute_force_named, load
from random_missions import brute, small_mission

from mpp.cp.floors import floors
from mpp.cp.model import MissionModel
from mpp.model import OBJECTIVES

SEEDS = [f"floors:{k}" for k in range(12)]


def _below(floor: float, optimum: float) -> bool:
    return floor <= optimum + 1e-9 * max(1.0, abs(optimum))


@pytest.mark.parametrize("name", sorted(INSTANCES))
def test_floors_are_at_most_the_brute_force_optima(name):
    """On every named tiny mission, each floor is at most the brute-force optimum, and
    the summed objectives' floors are positive (every task is flown and costs something)."""
    instance = load(name)
    low = floors(MissionModel(instance))
    optima = brute_force_named(name).optima
    assert set(optima) == set(OBJECTIVES)
    for objective in OBJECTIVES:
        assert _below(low[objective], optima[objective].value), objective
    for objective in ("flight_time_h", "distance_nm", "fuel_kg", "cost", "makespan_h"):
        assert low[objective] > 0, objective
    assert low["uavs"] >= 1


@pytest.mark.parametrize("seed", SEEDS)
def test_floors_are_at_most_every_plan_of_random_missions(seed):
    """On random missions (NFZs, dependencies, multi-UAV maps, binding limits), no plan the
    brute force evaluates is below a floor in any objective."""
    _, instance, decision_sets = small_mission(random.Random(seed), 800)
    low = floors(MissionModel(instance))
    found = brute(instance, decision_sets)
    for vector in found.vectors:
        for objective, value in zip(OBJECTIVES, vector, strict=True):
            assert _below(low[objective], value), (objective, low[objective], value)


def test_floors_of_the_hand_instance():
    """One URAV, one fixed TP [1, 2] h, L = 29.9783 NM due north (the leg worked out in
    `tests/cp/test_bruteforce.py`): every floor is the way out and the task, without
    the way home, except the makespan's, which is the hand optimum itself.
    - distance: L + 90 kt * 1 h = 119.9783 NM; flight time: L / 120 + 1 = 1.24982 h;
    - fuel: economy's 0.25 kg/NM * L + 15 kg/h * 1 h = 22.49458 kg; cost: 5 * 1.24982;
    - makespan: 2 + L / 120 = 2.24982 h; uavs: 1."""
    length = 29.9783
    hand = {"uavs": 1.0, "makespan_h": 2 + length / 120, "flight_time_h": 1 + length / 120,
            "cost": 5 * (1 + length / 120), "fuel_kg": 0.25 * length + 15.0,
            "distance_nm": length + 90.0}
    low = floors(MissionModel(load("hand")))
    for name, value in hand.items():
        assert low[name] == pytest.approx(value, rel=2e-6), name
