"""`mpp report` and the report in `mpp solve`'s folder: one file, offline, atomic."""

from __future__ import annotations

import re
from pathlib import Path

from mpp.cli import main
from mpp.io import load_front, load_instance
from mpp.output import read_manifest
from mpp.report.data import report_data

ROOT = Path(__file__).resolve().parents[2]
INSTANCE = str(ROOT / "instances" / "5.json")
FRONT = str(ROOT / "instances" / "fronts" / "5__distance_nm__makespan_h.json")


def test_report_is_one_offline_file(tmp_path, capsys):
    """`mpp report` writes one page with BokehJS inline (no script or style loaded from
    elsewhere; the browser test checks that nothing is fetched) and prints the
    recommended plan."""
    out = tmp_path / "r.html"
    assert main(["report", INSTANCE, FRONT, "-o", str(out)]) == 0
    html = out.read_text(encoding="utf-8")
    assert "<script" in html and not re.search(r"<script[^>]*src=", html)
    markup = re.sub(r"<script[^>]*>.*?</script>", "", html, flags=re.S)
    assert not re.search(r"(src|href)=", markup)
    assert "recommended: plan 0" in capsys.readouterr().out


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    """A malformed front, a front of another instance and an existing file exit 2 with
    one line naming the problem, and leave no file behind."""
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    out = tmp_path / "r.html"
    assert main(["report", INSTANCE, str(bad), "-o", str(out)]) == 2
    assert "'format' is required" in capsys.readouterr().err
    other = str(ROOT / "instances" / "4d.json")
    assert main(["report", other, FRONT, "-o", str(out)]) == 2
    assert "is for instance '5', not '4d'" in capsys.readouterr().err
    assert not out.exists() and list(tmp_path.iterdir()) == [bad]
    out.write_text("mine")
    assert main(["report", INSTANCE, FRONT, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "exists already" in err and len(err.strip().splitlines()) == 1
    assert out.read_text() == "mine"
    assert main(["report", INSTANCE, FRONT, "-o", str(out), "--force"]) == 0


def test_solve_writes_the_report_into_its_manifest(tmp_path, capsys):
    """`mpp solve` lists report.html in its manifest and prints the recommendation."""
    out = tmp_path / "five"
    assert main(["solve", INSTANCE, "-o", str(out), "--method", "exact"]) == 0
    assert "report.html" in read_manifest(out)
    assert "recommended: plan" in capsys.readouterr().out


def test_report_data_has_every_plan_once():
    """Per plan: one route and one return per flying UAV, one task row per task with
    its performers, and the plans table holds the six objectives."""
    instance = load_instance(INSTANCE)
    front = load_front(FRONT, instance)
    data = report_data(instance, front)
    for k, plan in enumerate(front.plans):
        flying = sorted(u for u, up in plan.uavs.items() if up.sequence)
        rows = [i for i, p in enumerate(data.routes["plan"]) if p == k]
        assert sorted(data.routes["uav"][i] for i in rows
                      if data.routes["part"][i] == "route") == flying
        tasks = [i for i, p in enumerate(data.tasks["plan"]) if p == k]
        assert [data.tasks["id"][i] for i in tasks] == [t.id for t in instance.tasks]
        for i in tasks:
            assert set(data.tasks["uavs"][i].split()) == set(
                plan.tasks[data.tasks["id"][i]].uavs)
    assert data.plans["distance_nm"] == [p[0] for p in front.points]


def test_report_states_the_certified_gap(tmp_path):
    """A front with an exact run's lower bound set says its certified gap in the
    heading; one without (a heuristic's) says nothing of one."""
    import dataclasses

    from mpp.report import write_report

    instance = load_instance(INSTANCE)
    front = load_front(FRONT, instance)
    certified = dataclasses.replace(front, exact=False, method="exact+lns", stats={
        "lower_bounds": [[2250.0, 7.0]], "gap": 0.0305})
    write_report(instance, certified, tmp_path / "c.html")
    assert "certified gap 3.05%" in (tmp_path / "c.html").read_text(encoding="utf-8")
    write_report(instance, dataclasses.replace(front, stats={}), tmp_path / "h.html")
    assert "certified gap" not in (tmp_path / "h.html").read_text(encoding="utf-8")
