"""`mpp solve`: the main job writes a complete output folder, or nothing."""

import json
from pathlib import Path

import pytest
from foundation_support import tiny_dict

import mpp.mobb
import mpp.plotting
from mpp.cli import main
from mpp.errors import NoPlanError
from mpp.io import load_front, load_instance
from mpp.solve import solve, write_solution

ROOT = Path(__file__).resolve().parents[1]


def test_solve_writes_front_plans_pictures_and_exports(tmp_path, capsys):
    """The output folder holds the front, one plan per point, pictures and exports."""
    out = tmp_path / "one"
    assert main(["solve", str(ROOT / "instances/1.json"), "-o", str(out)]) == 0
    instance = load_instance(ROOT / "instances/1.json")
    front = load_front(out / "front.json", instance)
    assert front.exact and len(front) >= 1
    n = len(front)
    assert len(list((out / "plans").glob("*.json"))) == n
    assert len(list((out / "pictures").glob("plan-*.png"))) == n
    assert (out / "pictures" / "front.png").stat().st_size > 0
    assert len(list((out / "exports").glob("*.geojson"))) == n
    flying = sum(1 for plan in front.plans for up in plan.uavs.values() if up.sequence)
    assert len(list((out / "exports").glob("*.plan"))) == flying
    assert "point(s)" in capsys.readouterr().out


def test_existing_folder_is_kept_without_force(tmp_path):
    """An existing output folder is not replaced without --force."""
    out = tmp_path / "keep"
    out.mkdir()
    (out / "mine.txt").write_text("mine")
    assert main(["solve", str(ROOT / "instances/1.json"), "-o", str(out)]) == 2
    assert (out / "mine.txt").read_text() == "mine"


def test_auto_falls_back_to_the_heuristic_when_the_exact_front_is_not_proven():
    """When the exact front stops unproven (here after one sub-solve, a budget that does
    not depend on the machine's speed, unlike a time limit too short to prove 4d), auto
    returns the heuristic-completed, inexact front, which keeps the exact point or
    beats it."""
    instance = load_instance(ROOT / "instances/1.json")
    exact = mpp.mobb.exact_front(instance, ("distance_nm", "makespan_h"), max_subsolves=1)
    assert not exact.exact and len(exact) == 1
    front = solve(instance, method="auto", time_limit=1.0, seed=1, max_subsolves=1)
    assert not front.exact and front.method == "exact+lns"
    assert front.stats["exact_points"] == 1 and front.stats["exact_subsolves"] == 1
    assert any(all(p <= e + 1e-9 * max(1.0, e) for p, e in zip(point, exact.points[0],
                                                                strict=True))
               for point in front.points)


def test_a_mission_without_a_plan_is_no_success(tmp_path, capsys):
    """Cyclic ``before`` relations load, but no plan exists: the heuristic finds none
    and says so (`NoPlanError`; on the CLI one line, exit 1, no output folder), never
    an empty front reported as success."""
    data = tiny_dict()
    for task in data["tasks"]:
        del task["window"]
        task["duration_h"] = 0.5
    data["dependencies"] = [{"type": "before", "a": "t1", "b": "t2"},
                            {"type": "before", "a": "t2", "b": "t1"}]
    path = tmp_path / "cyclic.json"
    path.write_text(json.dumps(data))
    with pytest.raises(NoPlanError):
        solve(load_instance(path), method="hybrid", time_limit=0.5)
    out = tmp_path / "none"
    assert main(["solve", str(path), "--method", "hybrid", "--time-limit", "0.5",
                 "-o", str(out)]) == 1
    assert "no plan" in capsys.readouterr().out and not out.exists()


def test_a_failure_while_writing_leaves_no_folder(tmp_path, monkeypatch):
    """If a picture fails half-way, neither the folder nor its staging copy remains."""
    instance = load_instance(ROOT / "instances/1.json")
    front = solve(instance, method="exact")

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(mpp.plotting, "plot_plan", broken)
    with pytest.raises(RuntimeError):
        write_solution(instance, front, tmp_path / "out")
    assert list(tmp_path.iterdir()) == []
