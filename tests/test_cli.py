"""The command line: exit codes, the JSON verdict, one-line errors without tracebacks."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from bruteforce import instance_dict
from foundation_support import DATA, tiny_dict, tiny_plan

from mpp.cli import main
from mpp.io import write_json

INSTANCES = Path(__file__).resolve().parents[1] / "instances"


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


# ------------------------------------------------------------- optimize -o, --bound; front --repair

@pytest.fixture
def trade(tmp_path) -> str:
    """The trade-off instance of tests/bruteforce.py (distance against makespan, by the
    start of u) written to a file."""
    path = tmp_path / "trade.json"
    write_json(path, instance_dict("trade_off"))
    return str(path)


def optimize_to(instance: str, out: Path, *args: str) -> dict:
    """Run ``mpp optimize ... -o out`` (exit 0) and return the written plan's objectives."""
    assert main(["optimize", instance, *args, "-o", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["format"] == "mpp-plan/1" and data["instance"] == "trade_off"
    return data["objectives"]


def test_optimize_writes_the_plan_and_keeps_an_existing_file(trade, tmp_path, capsys):
    """-o writes the optimal plan (it evaluates feasible with the printed objectives);
    an existing file is kept without --force (exit 2) and replaced with it."""
    out = tmp_path / "best.json"
    best = optimize_to(trade, out, "--objective", "makespan_h", "--objective", "distance_nm")
    assert f"plan written to {out}" in capsys.readouterr().out
    assert main(["evaluate", trade, str(out), "--json"]) == 0
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["objectives"] == pytest.approx(best)
    before = out.read_text()
    assert main(["optimize", trade, "--objective", "distance_nm", "-o", str(out)]) == 2
    one_line_error(capsys.readouterr().err)
    assert out.read_text() == before
    shortest = optimize_to(trade, out, "--objective", "distance_nm", "--force")
    assert shortest["distance_nm"] < best["distance_nm"] - 2.9  # 3 NM less loiter


def test_optimize_bound_moves_along_the_trade_off(trade, tmp_path, capsys):
    """Bounding the distance 1.5 NM below its value at the least makespan forces the
    MALE to loiter 1.5 NM / 100 kt = 0.015 h less, so the makespan grows by 0.015 h (on
    the CP-SAT 1e-5 h grid); an impossible bound exits 1; a malformed one exits 2."""
    fastest = optimize_to(trade, tmp_path / "a.json",
                          "--objective", "makespan_h", "--objective", "distance_nm")
    bound = fastest["distance_nm"] - 1.5
    bounded = optimize_to(trade, tmp_path / "b.json", "--objective", "makespan_h",
                          "--bound", f"distance_nm={bound}")
    assert bounded["distance_nm"] <= bound + 1e-6
    assert bounded["makespan_h"] == pytest.approx(fastest["makespan_h"] + 0.015, abs=1e-4)
    capsys.readouterr()
    assert main(["optimize", trade, "--objective", "makespan_h",
                 "--bound", "distance_nm=1"]) == 1
    assert "no plan satisfies the bounds" in capsys.readouterr().out
    assert main(["optimize", trade, "--objective", "makespan_h", "--bound", "range=5"]) == 2
    one_line_error(capsys.readouterr().err)


def test_front_repair_runs_the_ga_with_the_cp_oracle(tmp_path, monkeypatch, capsys):
    """--repair builds the completion oracle for the first objective and the GA calls
    it; the front file records it and holds feasible plans."""
    import mpp.cp.complete
    from mpp.evaluate import evaluate
    from mpp.io import load_front, load_instance

    real, calls, made_for = mpp.cp.complete.repair_oracle, [], []

    def counting(instance, objective="distance_nm", *args, **kwargs):
        made_for.append(objective)
        oracle = real(instance, objective, *args, **kwargs)

        def repair(inst, plan):
            calls.append(plan)
            return oracle(inst, plan)
        return repair

    monkeypatch.setattr(mpp.cp.complete, "repair_oracle", counting)
    path = str(INSTANCES / "3.json")
    out = tmp_path / "front.json"
    assert main(["front", path, "--objectives", "fuel_kg,makespan_h", "--method", "ga",
                 "--repair", "--seed", "1", "--population", "12", "--generations", "2",
                 "-o", str(out)]) == 0
    assert made_for == ["fuel_kg"] and calls
    instance = load_instance(path)
    front = load_front(out, instance)
    assert front.stats["repair"] is True and len(front) > 0
    assert all(evaluate(instance, p).feasible for p in front.plans)


@pytest.mark.parametrize("command", [["front", "--method", "exact"],
                                     ["optimize", "--objective", "distance_nm"]])
def test_bad_output_files_are_refused_before_any_work(files, tmp_path, capsys, command):
    """front and optimize -o: a folder, a path under a file, an existing file without
    --force: exit 2, one line, before solving."""
    (tmp_path / "dir").mkdir()
    for out, force, message in ((tmp_path / "dir", ["--force"], "is a folder, not a file"),
                                (Path(files[0]) / "x.json", [], "is not a folder"),
                                (Path(files[0]), [], "exists already")):
        argv = [command[0], files[0], *command[1:], "-o", str(out), *force]
        assert main(argv) == 2
        err = capsys.readouterr().err
        one_line_error(err)
        assert message in err
    assert (tmp_path / "dir").is_dir() and not any((tmp_path / "dir").iterdir())


def test_the_certificate_steps_print_once_as_progress_lines(files, capsys):
    """After a command (twice: the handler is not added again), what the exact front
    logs on ``mpp.mobb`` prints as one indented stderr line per record."""
    import logging

    assert main(["validate", files[0]]) == 0
    assert main(["validate", files[0]]) == 0
    capsys.readouterr()
    logging.getLogger("mpp.mobb").info("relaxation: distance_nm >= %.6g", 1.5)
    assert capsys.readouterr().err == "  relaxation: distance_nm >= 1.5\n"
