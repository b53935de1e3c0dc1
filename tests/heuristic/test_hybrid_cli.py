"""`mpp front --method hybrid` and `mpp solve --method hybrid` from the command line."""

from __future__ import annotations

from pathlib import Path

from mpp.cli import main
from mpp.evaluate import evaluate
from mpp.io import load_front, load_instance

ROOT = Path(__file__).resolve().parents[2]


def test_front_hybrid_writes_a_front_of_feasible_plans(tmp_path, capsys):
    out = tmp_path / "front.json"
    assert main(["front", str(ROOT / "instances/4e.json"), "--method", "hybrid",
                 "--objectives", "fuel_kg,makespan_h", "--time-limit", "2", "-o",
                 str(out)]) == 0
    instance = load_instance(ROOT / "instances/4e.json")
    front = load_front(out, instance)
    assert front.method == "lns" and not front.exact and len(front) >= 1
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible
        assert point == (verdict.objectives["fuel_kg"], verdict.objectives["makespan_h"])
    assert "search:" in capsys.readouterr().err


def test_solve_hybrid_on_a_generated_mission(tmp_path):
    """A generated 12-task mission: the hybrid's folder holds one plan file per point."""
    out = tmp_path / "solved"
    assert main(["solve", str(ROOT / "instances/ladder/t12_s1.json"), "--method",
                 "hybrid", "--time-limit", "2", "-o", str(out)]) == 0
    instance = load_instance(ROOT / "instances/ladder/t12_s1.json")
    front = load_front(out / "front.json", instance)
    assert len(list((out / "plans").glob("*.json"))) == len(front) >= 1
