"""CP-SAT neighbourhoods (`mpp.cp.neighbourhoods`): a neighbourhood keeps every UAV it
does not free as it was, and the plans aimed at a corner are feasible, nearer it than
the point they start from, new to the front, and never better than the brute force's
front."""

from __future__ import annotations

import random
import time
from pathlib import Path
from types import SimpleNamespace

import pytest
from random_missions import brute, small_mission

from mpp.cp.neighbourhoods import _farthest, close_gap, neighbourhood
from mpp.cp.solve import Solver
from mpp.cp.symmetry import canonical
from mpp.evaluate import evaluate
from mpp.front import excess
from mpp.heuristic import construct, lns_front
from mpp.io import load_instance

ROOT = Path(__file__).resolve().parents[2]
PAIR = ("distance_nm", "makespan_h")


def _routes(instance, plan) -> dict[str, tuple[str, ...]]:
    """Each flying UAV's task sequence, the interchangeable UAVs in the model's order."""
    return {uid: up.sequence for uid, up in canonical(instance, plan).uavs.items()
            if up.sequence}


def test_a_neighbourhood_keeps_the_uavs_it_does_not_free():
    """On a 12-task, 6-UAV mission: three UAVs freed from a search plan; in the plan
    CP-SAT returns, every other UAV flies the same tasks in the same order, and the
    distance is no longer than the hinted plan's."""
    instance = load_instance(ROOT / "instances/ladder/t12_s1.json")
    front, _ = lns_front(instance, PAIR, iterations=60, seed=1)
    start = front.plans[0]
    solver = Solver(instance)
    area = neighbourhood(solver, start, random.Random(4))
    assert len(area.free) >= 3
    result = solver.solve(("distance_nm",), restriction=area, hint=start,
                          complete_hint=True, time_limit=10.0)
    assert result.plan is not None
    before, after = _routes(instance, start), _routes(instance, result.plan)
    kept = [uav.id for u, uav in enumerate(instance.uavs) if u not in area.free]
    assert kept and all(before.get(uid) == after.get(uid) for uid in kept)
    mm = solver.mission
    assert result.objectives["distance_nm"] <= (
        evaluate(instance, start).objectives["distance_nm"] + mm.resolution("distance_nm"))


def test_the_farthest_corner_by_hand():
    """Corner (9, 4): (10, 5) is 25 % above it, (8, 9) 125 %; corner (7, 8): (8, 9) is
    14.3 % above it. So (9, 4) is the farthest, and the gap is 25 %."""
    front = [((10.0, 5.0), "a"), ((8.0, 9.0), "b")]
    gap, corner = _farthest(front, [(7.0, 8.0), (9.0, 4.0)])
    assert corner == (9.0, 4.0) and gap == pytest.approx(0.25)
    assert _farthest(front, []) == (-1.0, None)


def test_nothing_is_solved_when_every_corner_is_met():
    """A point at or below every corner: the certified gap is 0, no solve runs."""
    instance = load_instance(ROOT / "instances/1.json")
    solver = Solver(instance)
    plan = construct(instance)
    values = tuple(evaluate(instance, plan).objectives[n] for n in PAIR)

    def refuse(*args, **kwargs):
        raise AssertionError("a solve ran")

    solver.solve = refuse
    corners = [(values[0], values[1]), (values[0] * 2, values[1])]
    assert close_gap(solver, PAIR, [(values, plan)], corners, time.monotonic() + 60) == []


def test_the_objectives_not_lowered_may_rise_to_the_gap_above_the_corner():
    """Point (100, 4.4) and corner (80, 4): the excesses are 25 % and 10 %, so the gap
    is 25 % and the solve lowers distance; makespan may rise to 4 x 1.25 = 5 h, where a
    plan would still lower the gap. A point on the box's edge, (100, 5): makespan is
    held at 5 h plus the model's resolution, so that its plan stays a feasible hint."""
    instance = load_instance(ROOT / "instances/1.json")
    solver = Solver(instance)
    mm = solver.mission
    plan = construct(instance)
    asked = []

    def record(objective, bounds, *, time_limit, **kwargs):
        asked.append((objective, dict(bounds)))
        time.sleep(time_limit)
        return SimpleNamespace(plan=None)

    solver.solve = record
    for makespan in (4.4, 5.0):
        close_gap(solver, PAIR, [((100.0, makespan), plan)], [(80.0, 4.0)],
                  time.monotonic() + 0.3)
    assert asked == [
        (("distance_nm",), {"makespan_h": mm.to_units("makespan_h", 5.0)}),
        (("distance_nm",), {"makespan_h": mm.to_units(
            "makespan_h", 5.0 + mm.resolution("makespan_h"))})]


@pytest.mark.parametrize("seed", range(6))
def test_aimed_plans_come_nearer_the_corner_and_never_beat_the_brute_force(seed):
    """Tiny random missions, from the plan that regret insertion gives for makespan,
    aimed at the brute force's ideal point for 3 s: every plan found passes `evaluate`,
    is nearer the ideal point than the start (its relative excess over it lower), is
    as good everywhere as no plan found before it, and is no better than the brute
    force's front."""
    rng = random.Random(f"neighbourhoods:{seed}")
    while True:
        _, instance, decision_sets = small_mission(rng, 400)
        reference = brute(instance, decision_sets)
        plan = construct(instance, "makespan_h") if reference.vectors else None
        if plan is not None:
            break
    truth = reference.front(PAIR)
    ideal = tuple(min(p[k] for p in truth) for k in range(2))
    start = tuple(evaluate(instance, plan).objectives[n] for n in PAIR)
    solver = Solver(instance)
    found = close_gap(solver, PAIR, [(start, plan)], [ideal], time.monotonic() + 3.0, seed)
    before = [start]
    for result in found:
        verdict = evaluate(instance, result.plan)
        assert verdict.feasible, verdict.violations
        point = tuple(verdict.objectives[n] for n in PAIR)
        assert excess(point, ideal) < excess(start, ideal)
        assert not any(all(a <= b for a, b in zip(q, point, strict=True)) for q in before)
        assert any(all(t <= p + 1e-6 * max(1.0, p) for t, p in zip(q, point, strict=True))
                   for q in truth), (point, truth)
        before.append(point)
