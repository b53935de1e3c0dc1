"""The command line: exit codes, the JSON verdict, one-line errors without tracebacks."""

from __future__ import annotations

import json

import pytest
from foundation_support import DATA, tiny_dict, tiny_plan

from mpp.cli import main
from mpp.io import write_json


@pytest.fixture
def files(tmp_path):
    """The tiny instance and its feasible plan written to files; returns their paths."""
    inst, plan = tmp_path / "tiny.json", tmp_path / "plan.json"
    write_json(inst, tiny_dict())
    write_json(plan, tiny_plan())
    return str(inst), str(plan)


def one_line_error(err: str) -> None:
    """Assert that stderr holds exactly one 'mpp: error:' line and no traceback."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mpp: error: ")
    assert "Traceback" not in err


def test_validate_ok(files, capsys):
    """validate exits 0 and summarises a valid instance."""
    assert main(["validate", files[0]]) == 0
    out = capsys.readouterr().out
    assert "valid instance 'tiny'" in out and "2 tasks (2 fixed), 1 UAVs" in out


@pytest.mark.parametrize("name", ["window_end_before_start", "not_json", "task_unreachable"])
def test_validate_bad_input(name, capsys):
    """validate exits 2 on a broken file with one line naming the problem."""
    assert main(["validate", str(DATA / "broken" / f"{name}.json")]) == 2
    captured = capsys.readouterr()
    one_line_error(captured.err)
    assert captured.out == ""


def test_validate_missing_file(tmp_path, capsys):
    """A file that does not exist is bad input (exit 2), not a crash."""
    assert main(["validate", str(tmp_path / "nope.json")]) == 2
    one_line_error(capsys.readouterr().err)


def test_evaluate_feasible_text(files, capsys):
    """evaluate exits 0 on a feasible plan and prints the objectives."""
    assert main(["evaluate", *files]) == 0
    out = capsys.readouterr().out
    assert "tiny: FEASIBLE" in out and "makespan_h=" in out and "violation" not in out


def test_evaluate_json_keys(files, capsys):
    """--json prints one object: feasible, violations and MODEL.md's six objectives."""
    assert main(["evaluate", *files, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["feasible"] is True and data["violations"] == []
    assert set(data["objectives"]) == {"uavs", "flight_time_h", "fuel_kg", "distance_nm",
                                       "cost", "makespan_h"}
    assert data["objectives"]["uavs"] == 1


def test_evaluate_infeasible(files, tmp_path, capsys):
    """An infeasible plan exits 1; --json lists each violation's rule and elements."""
    plan = tiny_plan()
    plan["tasks"]["t1"]["uavs"]["u1"]["sensor"] = "EOIR"
    write_json(tmp_path / "bad.json", plan)
    assert main(["evaluate", files[0], str(tmp_path / "bad.json"), "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["feasible"] is False
    assert [(v["rule"], v["elements"]) for v in data["violations"]] == [(2, ["t1", "u1"])]
    assert main(["evaluate", files[0], str(tmp_path / "bad.json")]) == 1
    assert "violation rule 2:" in capsys.readouterr().out


def test_evaluate_untimeable_json_has_null_objectives(files, tmp_path, capsys):
    """A plan with an unknown profile is infeasible and its objectives are null."""
    plan = tiny_plan()
    plan["uavs"]["u1"]["return_profile"] = "warp"
    write_json(tmp_path / "bad.json", plan)
    assert main(["evaluate", files[0], str(tmp_path / "bad.json"), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["objectives"] is None


@pytest.mark.parametrize("plan", [
    "{",
    json.dumps({"tasks": {"t9": {"start_h": 1, "uavs": {}}}}),
    json.dumps({"tasks": {"t1\nt2": {"start_h": 1, "uavs": {}}}}),
    json.dumps({"tasks": {}, "uavs": {"u1": {"gcs": "g1", "sequence": "t1"}}}),
])
def test_evaluate_bad_plan(files, tmp_path, capsys, plan):
    """A malformed plan exits 2 with one error line, even if an id holds a newline."""
    path = tmp_path / "bad.json"
    path.write_text(plan)
    assert main(["evaluate", files[0], str(path)]) == 2
    captured = capsys.readouterr()
    one_line_error(captured.err)
    assert captured.out == ""


def test_evaluate_bad_instance(tmp_path, files, capsys):
    """A broken instance exits 2 before the plan is read."""
    broken = str(DATA / "broken" / "duplicate_task_id.json")
    assert main(["evaluate", broken, files[1], "--json"]) == 2
    one_line_error(capsys.readouterr().err)


def test_usage_error_exits_2(capsys):
    """A missing argument is a usage error: exit 2 with one line."""
    with pytest.raises(SystemExit) as info:
        main(["evaluate", "only-one.json"])
    assert info.value.code == 2
    one_line_error(capsys.readouterr().err)
