"""Every stored exact front: its plans pass evaluate with the front's own objectives."""

from pathlib import Path

import pytest

from mpp.evaluate import evaluate
from mpp.front import dominates
from mpp.io import load_front, load_instance

ROOT = Path(__file__).resolve().parents[2]
FRONTS = sorted((ROOT / "instances" / "fronts").glob("*.json"))


@pytest.mark.parametrize("path", FRONTS, ids=[p.stem for p in FRONTS])
def test_stored_front_is_feasible_and_nondominated(path):
    """Each plan is feasible, its point is evaluate's, and no point dominates another."""
    instance_id = path.stem.split("__")[0]
    instance = load_instance(ROOT / "instances" / f"{instance_id}.json")
    front = load_front(path, instance)
    assert front.instance == instance_id and front.exact and len(front) > 0
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible, verdict.violations
        assert point == pytest.approx([verdict.objectives[n] for n in front.objectives],
                                      rel=1e-12)
    for a in front.points:
        assert not any(dominates(b, a) for b in front.points)


def test_all_nine_paper_fronts_are_stored():
    """The paper's objective pair has a stored front for each of the nine instances."""
    ids = {p.stem.split("__")[0] for p in FRONTS if p.stem.endswith("distance_nm__makespan_h")}
    assert ids == {"1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5"}
