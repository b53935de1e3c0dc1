"""The model's redundant constraints and leg elimination never cut a feasible plan.

The time network's all-pairs bounds are checked by hand; the generator's reference plans
of the ladder (feasible by construction) must stay solutions of the model once every
decision is fixed to them, so no leg they fly was dropped and no redundant bound
(forced loiter in the flight time) excludes their timing.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from ortools.sat.python import cp_model

from mpp.cp.model import MissionModel, longest_paths
from mpp.cp.solve import Solver
from mpp.evaluate import evaluate
from mpp.io import load_instance, load_plan

LADDER = Path(__file__).resolve().parents[2] / "instances" / "ladder"


def test_longest_paths_chain_and_origin():
    """x1 - x0 >= 3, x2 - x1 >= 4, x2 - x0 <= 10: least x2 - x0 is 7, least x0 - x2 is
    -10, least x0 - x1 is -6 (through x2)."""
    d = longest_paths(3, [(0, 1, 3), (1, 2, 4), (2, 0, -10)])
    assert d is not None
    assert (d[0, 1], d[1, 2], d[0, 2]) == (3, 4, 7)
    assert (d[2, 0], d[1, 0]) == (-10, -6)
    assert d[2, 1] == -7  # x1 - x2 >= -7: x2 <= x0 + 10 and x1 >= x0 + 3


def test_longest_paths_contradiction():
    assert longest_paths(2, [(0, 1, 5), (1, 0, -4)]) is None


def test_unconstrained_pair_is_minus_infinity():
    d = longest_paths(2, [])
    assert d is not None and math.isinf(d[0, 1]) and d[0, 1] < 0


def test_fixed_tasks_have_exact_differences():
    """Two fixed tasks of a ladder mission: the network knows their difference exactly."""
    instance = load_instance(LADDER / "t12_s1.json")
    mm = MissionModel(instance)
    fixed = [t for t, task in enumerate(instance.tasks) if task.fixed]
    assert len(fixed) >= 2 and mm.min_diff is not None
    a, b = fixed[:2]
    assert mm.min_diff[a, b] == mm.fixed_units[b] - mm.fixed_units[a]
    assert mm.min_diff[b, a] == mm.fixed_units[a] - mm.fixed_units[b]


@pytest.mark.parametrize("name", [f"t{n}_s{s}" for n in (12, 18, 25) for s in (1, 2, 3)])
def test_reference_plan_survives_with_every_decision_fixed(name):
    instance = load_instance(LADDER / f"{name}.json")
    plan = load_plan(LADDER / "plans" / f"{name}.json", instance)
    assert evaluate(instance, plan).feasible
    solver = Solver(instance)
    model = solver.mission.model.clone()
    solver._add_hint(model, plan)
    hint = model.proto.solution_hint
    fixed = 0
    for index, value in zip(hint.vars, hint.values, strict=True):
        if list(model.proto.variables[index].domain) == [0, 1]:
            model.add(model.get_bool_var_from_proto_index(index) == value)
            fixed += 1
    assert fixed >= len(solver.mission.arcs)  # every leg literal is fixed: a whole plan
    cp = cp_model.CpSolver()
    cp.parameters.num_workers = 1
    assert cp.solve(model) in (cp_model.OPTIMAL, cp_model.FEASIBLE)


@pytest.mark.parametrize("objective", ["cost", "distance_nm", "fuel_kg", "makespan_h"])
def test_the_search_order_alone_proves_the_optimum(objective):
    """CP-SAT following only the model's search order (one worker, fixed search, so the
    run is deterministic) proves the optima of a 3-task crosscheck mission on which its
    default search once took over 120 s; without the order, fixed search left three of
    these four unproven at the same deterministic limit (docs/benchmarks.md)."""
    data = Path(__file__).resolve().parents[1] / "data" / "crosscheck" / "search_order_1097.json"
    mission = MissionModel(load_instance(data))
    model = mission.model.clone()
    model.minimize(mission.objective[objective])
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.search_branching = cp_model.FIXED_SEARCH
    solver.parameters.linearization_level = 2
    solver.parameters.max_deterministic_time = 5.0
    assert solver.solve(model) == cp_model.OPTIMAL
