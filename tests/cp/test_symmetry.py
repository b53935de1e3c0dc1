"""Interchangeable UAVs: the classes, the relabelled hint, the order the model imposes,
and optima and fronts against the brute force on tiny missions with twin UAVs."""

from __future__ import annotations

import random
from dataclasses import replace

import pytest
from random_missions import brute, check_front, check_optima, decision_list, small_mission

from mpp.cp.model import MissionModel
from mpp.cp.symmetry import canonical, interchangeable
from mpp.errors import InstanceError
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict
from mpp.model import OBJECTIVES, FrozenMap, Plan

LIMIT = 1500
"""Decision sets per mission at most: each brute force stays under a second."""


def _twin_mission(seed: str):
    """A random tiny mission plus a copy of one of its UAVs (another id, nothing else):
    its dict, `Instance` and brute force."""
    rng = random.Random(seed)
    for _ in range(200):
        data, _, _ = small_mission(rng, LIMIT)
        original = rng.choice(data["uavs"])
        data["uavs"].append({**original, "id": original["id"] + "_twin"})
        try:
            instance = instance_from_dict(data)
        except InstanceError:
            continue
        decisions = decision_list(instance, LIMIT)
        if decisions is None:
            continue
        reference = brute(instance, decisions)
        if reference.vectors:
            return data, instance, reference
    raise RuntimeError("no feasible twin mission drawn")


def _swap(plan: Plan, a: str, b: str) -> Plan:
    """``plan`` with UAVs ``a`` and ``b`` exchanged."""
    name = {a: b, b: a}
    tasks = {t: replace(tp, uavs=FrozenMap({name.get(u, u): x for u, x in tp.uavs.items()}))
             for t, tp in plan.tasks.items()}
    return Plan(FrozenMap(tasks), FrozenMap({name.get(u, u): up for u, up in plan.uavs.items()}))


def test_classes_are_uavs_equal_but_for_their_id():
    data, instance, _ = _twin_mission("sym:0")
    twin = len(instance.uavs) - 1
    original = next(u for u, uav in enumerate(instance.uavs)
                    if uav.id + "_twin" == instance.uavs[twin].id)
    assert interchangeable(instance) == [(original, twin)]
    data["uavs"][-1]["fuel_kg"] = data["uavs"][-1].get("fuel_kg", 100.0) * 0.9
    assert interchangeable(instance_from_dict(data)) == []


@pytest.mark.parametrize("seed", ["sym:0", "sym:1", "sym:2", "sym:3"])
def test_canonical_relabels_twins_into_the_order_and_keeps_the_objectives(seed):
    _, instance, reference = _twin_mission(seed)
    (a, b), = interchangeable(instance)
    ida, idb = instance.uavs[a].id, instance.uavs[b].id
    index = instance.task_index
    for plan in reference.plans.values():
        for variant in (plan, _swap(plan, ida, idb)):
            fixed = canonical(instance, variant)
            before, after = evaluate(instance, variant), evaluate(instance, fixed)
            assert after.feasible and after.objectives == before.objectives
            firsts = [min((index[t] for t in fixed.uavs[u].sequence), default=len(index))
                      if u in fixed.uavs else len(index) for u in (ida, idb)]
            assert firsts[0] <= firsts[1]


def _solvable(instance, breaking: bool, fixed: dict[tuple[int, int], bool]) -> bool:
    """Whether the model, with or without symmetry breaking, has a plan with the
    assignments ``fixed`` (task, UAV indices) and the fly literals they imply."""
    from ortools.sat.python import cp_model

    mm = MissionModel(instance, symmetry_breaking=breaking)
    model = mm.model.clone()
    for (t, u), value in fixed.items():
        model.add(mm.x[t, u] == int(value))
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    return solver.solve(model) in (cp_model.OPTIMAL, cp_model.FEASIBLE)


def _assignments(instance, plan: Plan) -> dict[tuple[int, int], bool]:
    index = instance.uav_index
    performs = {(instance.task_index[t], index[u]) for t, tp in plan.tasks.items()
                for u in tp.uavs}
    return {key: key in performs for key in MissionModel(instance).x}


@pytest.mark.parametrize("seed", ["sym:2", "sym:0"])
def test_the_model_forbids_only_the_twin_out_of_order(seed):
    """A brute-force optimum relabelled out of the model's order (sym:2: the second twin
    flies alone; sym:0: both fly, the second's first task before the first's) is refused
    with symmetry breaking and allowed without; the canonical labelling is allowed."""
    _, instance, reference = _twin_mission(seed)
    (a, b), = interchangeable(instance)
    ida, idb = instance.uavs[a].id, instance.uavs[b].id
    plan = reference.plans["distance_nm"]
    ordered = canonical(instance, plan)
    disordered = _swap(ordered, ida, idb)
    assert canonical(instance, disordered) == ordered != disordered
    assert _solvable(instance, True, _assignments(instance, ordered))
    assert not _solvable(instance, True, _assignments(instance, disordered))
    assert _solvable(instance, False, _assignments(instance, disordered))


@pytest.mark.parametrize("seed", ["sym:0", "sym:1", "sym:2", "sym:3", "sym:4", "sym:5"])
def test_optima_with_twins_match_brute_force(seed):
    _, instance, reference = _twin_mission(seed)
    problems = check_optima(instance, reference, OBJECTIVES, workers=1)
    assert not problems, problems


@pytest.mark.parametrize("seed", ["sym:1", "sym:4"])
def test_front_with_twins_matches_brute_force(seed):
    _, instance, reference = _twin_mission(seed)
    problems = check_front(instance, reference, ("distance_nm", "makespan_h"),
                           time_limit=60, workers=1)
    assert not problems, problems
