"""The GA loop: feasible fronts, determinism, parameters, hooks and statistics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mpp.evaluate import evaluate
from mpp.ga import ChromosomeFitness, GAParams, ProcessMap, Statistics, nsga2
from mpp.ga.algorithm import CHUNK
from mpp.ga.encoding import GeneSpace
from mpp.ga.fitness import PENALTY

SMALL = {"population": 40, "mu": 10, "lambda_": 40, "generations": 15}
OBJ = ("fuel_kg", "makespan_h")


def _dominates(a, b) -> bool:
    return all(x <= y for x, y in zip(a, b, strict=True)) and a != b


@pytest.fixture(scope="module")
def tiny_run(tiny):
    return nsga2(tiny[0], OBJ, seed=3, **SMALL)


def test_small_run_finds_a_feasible_non_dominated_front(tiny, tiny_run) -> None:
    """On the tiny instance the front is non-empty, feasible, judged by evaluate and
    mutually non-dominated."""
    front = tiny_run.front
    assert len(front) > 0 and len(front.plans) == len(front.points)
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(tiny[0], plan)
        assert verdict.feasible
        assert point == tuple(verdict.objectives[n] for n in OBJ)
    assert not any(_dominates(a, b) for a in front.points for b in front.points)
    assert len(set(front.points)) == len(front.points)


def test_same_seed_same_front(tiny, tiny_run) -> None:
    """Two runs with one seed return the same front and the same evaluation counts."""
    again = nsga2(tiny[0], OBJ, seed=3, **SMALL)
    assert again.front.points == tiny_run.front.points
    assert again.front.plans == tiny_run.front.plans
    assert again.statistics.column("evaluations") == tiny_run.statistics.column("evaluations")


def test_process_map_gives_the_serial_result(tiny, tiny_run) -> None:
    """Evaluating through worker processes changes nothing in the result."""
    with ProcessMap(2) as pmap:
        parallel = nsga2(tiny[0], OBJ, seed=3, map_fn=pmap, **SMALL)
    assert parallel.front.points == tiny_run.front.points


def test_local_search_runs_are_deterministic_serial_or_parallel(tiny) -> None:
    """With the local search (it hands out neighbours on tiny from generation 1) and the
    repair budget on, a seed still gives one result, through the builtin map or worker
    processes."""
    params = GAParams.fast(population=40, initial_population=60, mu=8, lambda_=40,
                           generations=6, local_moves=20, repair_budget=3)

    def run(**extra):
        return nsga2(tiny[0], OBJ, seed=5, params=params, repair=_no_repair, **extra)

    first, second = run(), run()
    with ProcessMap(2) as pmap:
        parallel = run(map_fn=pmap)
    for other in (second, parallel):
        assert other.front.points == first.front.points
        assert other.statistics.column("evaluations") == first.statistics.column("evaluations")


def _no_repair(instance, plan):
    return None


def test_a_constrained_instance_becomes_feasible(allen) -> None:
    """On the instance with every Allen relation, where random plans are infeasible, the
    GA still reaches feasible plans."""
    result = nsga2(allen[0], OBJ, seed=1, population=100, mu=20, lambda_=100,
                   generations=60)
    assert result.statistics.rows[0].feasible_share < 0.5
    assert len(result.front) > 0
    assert all(evaluate(allen[0], p).feasible for p in result.front.plans)


def test_statistics_rows_and_csv_round_trip(tiny, tiny_run, tmp_path) -> None:
    """One statistics row per generation (plus generation 0) that survives CSV."""
    stats = tiny_run.statistics
    assert stats.column("generation") == list(range(tiny_run.generations + 1))
    assert sum(stats.column("evaluations")) == tiny_run.evaluations
    assert all(0.0 <= s <= 1.0 for s in stats.column("feasible_share"))
    assert all(math.isnan(g) for g in stats.column("hv_gap"))
    back = Statistics.from_csv(stats.to_csv())
    assert back.column("evaluations") == stats.column("evaluations")
    assert back.column("front_size") == stats.column("front_size")
    stats.to_csv(tmp_path / "stats.csv")  # through a temporary file, renamed
    assert Statistics.from_csv(tmp_path / "stats.csv").column("evaluations") == \
        stats.column("evaluations")
    assert [p.name for p in tmp_path.iterdir()] == ["stats.csv"]


def test_hv_gap_is_zero_against_the_runs_own_front(tiny, tiny_run) -> None:
    """Given its own final front as the exact one, the last generation's gap is 0."""
    exact = np.array(tiny_run.front.points)
    again = nsga2(tiny[0], OBJ, seed=3, exact=exact, **SMALL)
    assert abs(again.hv_gap) < 1e-12
    assert all(g >= -1e-12 for g in again.statistics.column("hv_gap"))


def test_convergence_stops_the_run(tiny) -> None:
    """With an unchanged front for stop_generations generations the run ends early."""
    result = nsga2(tiny[0], OBJ, seed=0, population=30, mu=5, lambda_=30, generations=200,
                   stop_generations=3, mutpb=0.0)
    assert result.converged and result.generations < 200
    assert result.statistics.column("front_size")[-4:] == [len(result.front)] * 4


@pytest.mark.parametrize("bad", [
    {"mu": 0}, {"mu": 50, "population": 40}, {"lambda_": 10, "mu": 10}, {"mutpb": 1.5},
    {"nd": "quick"}, {"stop_generations": 0}, {"indpb": -0.1}, {"local_moves": -1},
    {"repair_budget": -1},
])
def test_invalid_parameters_are_refused(bad) -> None:
    """GAParams rejects out-of-range values at construction."""
    with pytest.raises(ValueError):
        GAParams(**bad)


def test_invalid_objectives_and_keywords_are_refused(tiny) -> None:
    """Unknown or repeated objectives and unknown keywords raise ValueError."""
    for objectives in ((), ("speed",), ("cost", "cost")):
        with pytest.raises(ValueError):
            nsga2(tiny[0], objectives, **SMALL)
    with pytest.raises(ValueError, match="popsize"):
        nsga2(tiny[0], OBJ, popsize=3)


def test_infeasible_plans_rank_below_feasible_ones(allen) -> None:
    """The penalty phase: an infeasible chromosome scores above every real objective,
    graded by its number of violations."""
    inst, plan = allen
    fitness = ChromosomeFitness(inst, OBJ)
    good = fitness(fitness.space.encode(plan))
    ch = fitness.space.encode(plan)
    ch.order.reverse()
    bad = fitness(ch)
    assert good.feasible and not bad.feasible
    assert all(v == PENALTY + bad.violations for v in bad.values)
    assert all(b > g for b, g in zip(bad.values, good.values, strict=True))


def test_repair_hook_makes_an_individual_feasible(allen) -> None:
    """A repair that answers with a feasible plan gives that plan's objectives and, by
    Lamarckian write-back, its genes."""
    inst, plan = allen
    calls = []

    def repair(instance, broken):
        calls.append(broken)
        return plan

    space = GeneSpace.from_instance(inst)
    ch = space.encode(plan)
    ch.order.reverse()
    outcome = ChromosomeFitness(inst, OBJ, repair=repair)(ch)
    assert calls and outcome.feasible and outcome.plan is plan
    assert outcome.values == tuple(evaluate(inst, plan).objectives[n] for n in OBJ)
    assert outcome.genes.key() == space.encode(plan).key()
    none = ChromosomeFitness(inst, OBJ, repair=lambda i, p: None)(ch)
    assert not none.feasible


def test_polish_hook_is_applied_to_each_front_plan(tiny, tiny_run) -> None:
    """polish sees every final plan once; infeasible answers leave the front as it was."""
    seen = []

    def polish(instance, plan):
        seen.append(plan)
        return type(plan)(plan.tasks, type(plan.uavs)({}))  # nobody flies: infeasible

    result = nsga2(tiny[0], OBJ, seed=3, polish=polish, **SMALL)
    assert len(seen) == len(tiny_run.front)
    assert result.front.points == tiny_run.front.points


def test_repair_budget_caps_the_repairs_of_each_generation(allen) -> None:
    """With repair_budget=2 at most two infeasible chromosomes a generation reach the
    repair hook, the ones with the fewest violations among that generation's new ones."""
    inst = allen[0]
    calls: list[int] = []

    def repair(instance, plan):
        calls.append(len(evaluate(instance, plan).violations))
        return None

    per_generation = []
    result = nsga2(inst, OBJ, seed=4, population=30, mu=5, lambda_=30, generations=5,
                   repair=repair, repair_budget=2,
                   progress=lambda row: per_generation.append(len(calls)))
    counts = np.diff([0, *per_generation])
    assert len(counts) == result.generations + 1
    assert max(counts) <= 2 and sum(counts) > 0
    unlimited: list[int] = []
    nsga2(inst, OBJ, seed=4, population=30, mu=5, lambda_=30, generations=0,
          repair=lambda i, p: unlimited.append(len(evaluate(i, p).violations)))
    assert calls[:2] == sorted(unlimited)[:2]


def test_time_limit_cuts_the_evaluation_and_the_repair(allen) -> None:
    """A passed deadline stops the judging after the first chunk of a generation and
    repairs nothing: the run returns generation 0 of that chunk."""
    calls = []
    result = nsga2(allen[0], OBJ, seed=1, population=30, mu=5, lambda_=30,
                   initial_population=3 * CHUNK, time_limit=0.0,
                   repair=lambda i, p: calls.append(p))
    assert result.generations == 0 and result.stopped_by_time
    assert result.evaluations == CHUNK and calls == []
