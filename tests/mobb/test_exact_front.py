"""The exact front equals a brute-force front built on evaluate, on tiny instances."""

import pytest
from bruteforce import TimingLP, decisions, load

from mpp.evaluate import evaluate
from mpp.front import nondominated
from mpp.mobb import exact_front

CASES = [
    ("fixed_windows", ("distance_nm", "makespan_h")),
    ("unfixed_durations", ("fuel_kg", "makespan_h")),
    ("multi_map", ("distance_nm", "makespan_h")),
    ("nfz", ("cost", "makespan_h")),
    ("gcs_binding", ("distance_nm", "uavs")),
    ("allen_b", ("flight_time_h", "makespan_h")),
    ("mixed_loiter", ("distance_nm", "makespan_h", "fuel_kg")),
]
REL = 1e-3  # MODEL.md: an exact front is exact up to 1e-3 relative


def brute_front(instance, objectives):
    """Non-dominated vectors over every decision set, each timed optimally per objective."""
    vectors = []
    for decision in decisions(instance):
        lp = TimingLP(instance, decision)
        for name in objectives:
            solved = lp.solve(name)
            if solved is None:
                continue
            verdict = evaluate(instance, decision.plan(solved[0]))
            if verdict.feasible:
                vectors.append(tuple(verdict.objectives[n] for n in objectives))
    return [vectors[i] for i in nondominated(vectors)]


def no_worse(a, b):
    """``a`` is at most ``b`` in every objective, within the tolerance."""
    return all(x <= y + REL * max(1.0, abs(y)) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize(("name", "objectives"), CASES)
def test_exact_front_matches_brute_force(name, objectives):
    """Each brute-force point is matched by the exact front and no exact point is beaten."""
    instance = load(name)
    front = exact_front(instance, objectives, time_limit=120)
    assert front.exact
    brute = brute_front(instance, objectives)
    assert brute
    for b in brute:
        assert any(no_worse(e, b) for e in front.points), f"missed brute-force point {b}"
    for e in front.points:
        assert not any(no_worse(b, e) and any(
            x < y - REL * max(1.0, abs(y)) for x, y in zip(b, e, strict=True))
            for b in brute), f"exact point {e} is dominated by brute force"
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible
        assert point == tuple(verdict.objectives[n] for n in objectives)
