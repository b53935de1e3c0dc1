"""The CP-SAT model on the nine paper instances: every plan passes evaluate, values agree."""

from pathlib import Path

import pytest

import mpp.cp.solve
from mpp.cp.complete import Completer
from mpp.cp.explain import infeasible_core
from mpp.cp.solve import Solver, Status, optimize
from mpp.errors import InfeasibleError
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict, instance_to_dict, load_instance, load_plan
from mpp.model import OBJECTIVES

ROOT = Path(__file__).resolve().parents[2]
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")


def instance(name):
    return load_instance(ROOT / "instances" / f"{name}.json")


@pytest.fixture(scope="module", params=IDS)
def solved(request):
    """Each instance with one solver reused for its six objectives."""
    inst = instance(request.param)
    return inst, Solver(inst)


@pytest.mark.parametrize("objective", OBJECTIVES)
def test_optimum_passes_evaluate_and_matches_cp_value(solved, objective):
    """Optimal plans are feasible and CP-SAT's value equals evaluate's within resolution."""
    inst, solver = solved
    result = solver.solve([objective], time_limit=60)
    assert result.status == Status.OPTIMAL
    verdict = evaluate(inst, result.plan)
    assert verdict.feasible, verdict.violations
    mm = solver.mission
    cp_value = result.cp_values[objective] * mm.unit[objective]
    true_value = verdict.objectives[objective]
    assert true_value <= cp_value + 1e-6  # conservative rounding: CP never under-reports
    assert cp_value - true_value <= mm.resolution(objective) + 1e-9


def test_optimum_is_no_worse_than_the_reference_plan():
    """The proven optimum of each objective is at most the hand-made reference plan's
    (up to the model's resolution)."""
    for name in ("4e", "5"):
        inst = instance(name)
        reference = evaluate(inst, load_plan(ROOT / "instances/plans" / f"{name}.json", inst))
        solver = Solver(inst)
        for objective in OBJECTIVES:
            result = solver.solve([objective], time_limit=60)
            assert result.status == Status.OPTIMAL
            slack = solver.mission.resolution(objective) + 1e-6
            assert result.value <= reference.objectives[objective] + slack


def test_lexicographic_and_bounds():
    """A bound is respected, and the second objective is optimal among first-optimal plans."""
    inst = instance("4d")
    best_distance = optimize(inst, "distance_nm").value
    lex = optimize(inst, ["distance_nm", "makespan_h"])
    assert lex.value <= best_distance + 1e-3
    # bounds are conservative: they hold in real numbers, so allow the model's resolution
    limit = best_distance + Solver(inst).mission.resolution("distance_nm")
    bounded = optimize(inst, "makespan_h", {"distance_nm": limit})
    assert bounded.objectives["distance_nm"] <= limit
    assert bounded.objectives["makespan_h"] <= lex.objectives["makespan_h"] + 1e-3
    tight = optimize(inst, "makespan_h", {"distance_nm": best_distance - 1.0})
    assert tight.status == Status.INFEASIBLE and tight.plan is None


def test_completion_keeps_fixed_decisions():
    """Completing the reference plan with its assignments and orders keeps them."""
    inst = instance("5")
    reference = load_plan(ROOT / "instances/plans/5.json", inst)
    completed = Completer(inst, "fuel_kg").complete(reference)
    assert evaluate(inst, completed).feasible
    for uid, up in reference.uavs.items():
        assert completed.uavs[uid].sequence == up.sequence
    assert evaluate(inst, completed).objectives["fuel_kg"] <= evaluate(
        inst, reference).objectives["fuel_kg"] + 1e-6


def test_infeasible_task_is_named_by_the_precheck():
    """A task no UAV has a sensor for is reported with its id and the reason."""
    data = instance_to_dict(instance("4a"))
    for uav in data["uavs"]:
        uav["sensors"] = ["EOIR"]  # accepted by TP only
    first = next(t["id"] for t in data["tasks"] if t["kind"] != "TP")
    with pytest.raises(InfeasibleError, match=f"task {first} needs 1 .*no sensor for"):
        optimize(instance_from_dict(data), "distance_nm")


def test_infeasible_core_names_the_capacity():
    """With GCS capacity 1 where two UAVs must fly, the core names that GCS's capacity."""
    data = instance_to_dict(instance("3"))  # A1 needs both UAVs, one GCS
    data["gcss"][0]["max_uavs"] = 1
    inst = instance_from_dict(data)
    core = infeasible_core(inst)
    assert core and any("GCS G1" in group for group in core)
    with pytest.raises(InfeasibleError, match="GCS G1"):
        optimize(inst, "makespan_h")


def test_on_solution_reports_each_improvement_of_the_first_objective():
    """The hook hears improving values in order, the last being the optimum's CP value;
    the later lexicographic stage (makespan) reports nothing."""
    heard = []
    result = optimize(instance("4e"), ["distance_nm", "makespan_h"], time_limit=60,
                      on_solution=lambda seconds, value: heard.append((seconds, value)))
    assert result.status == Status.OPTIMAL and heard
    seconds, values = zip(*heard, strict=True)
    assert list(seconds) == sorted(seconds) and seconds[-1] <= result.seconds
    assert all(a >= b for a, b in zip(values, values[1:], strict=False))
    assert values[-1] == pytest.approx(result.cp_values["distance_nm"]
                                       * Solver(instance("4e")).mission.unit["distance_nm"])


@pytest.mark.parametrize("name", ["3", "4a", "4c", "4e"])
def test_the_repeated_first_objective_is_the_same_as_its_own_stage(name, monkeypatch):
    """(f1, f2, f1) with a tie solves its last two stages as one call, minimising
    (slack + 1) f2 + f1; the answer must be the lexicographic one found by separate
    solves: f1's optimum v1, then f2 and then f1 under f1 <= v1 + slack. The wide tie
    (5 %) lets plans trade f1 for f2 inside it, so a wrong weight changes the answer.
    Every stage is proven to the unit here, not to the model's resolution: otherwise the
    two ways could each stop at a different plan within it."""
    monkeypatch.setattr(mpp.cp.solve, "gap_limit", lambda mission, objective: 0)
    inst = instance(name)
    solver = Solver(inst)
    for f1, f2 in (("distance_nm", "makespan_h"), ("fuel_kg", "makespan_h"),
                   ("makespan_h", "flight_time_h")):
        folded = solver.solve([f1, f2, f1], tie=0.05, time_limit=60)
        v1 = solver.solve([f1], time_limit=60).cp_values[f1]
        staged = solver.solve([f2, f1], {f1: v1 + int(0.05 * v1)}, time_limit=60)
        assert folded.status == staged.status == Status.OPTIMAL
        assert folded.proven_stages == 3
        assert (folded.cp_values[f2], folded.cp_values[f1]) == (
            staged.cp_values[f2], staged.cp_values[f1]), (f1, f2)
