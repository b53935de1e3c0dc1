"""``mpp export``: files written, refusals, and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

from mpp.cli import main
from mpp.errors import PlanError
from mpp.io import read_json, write_json

INSTANCES = Path(__file__).resolve().parents[2] / "instances"
FIVE = str(INSTANCES / "5.json")
PLAN = str(INSTANCES / "plans" / "5.json")


def test_geojson_file(tmp_path, capsys):
    """--format geojson writes one FeatureCollection to -o and prints its path."""
    out = tmp_path / "five.geojson"
    assert main(["export", FIVE, PLAN, "--format", "geojson", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["type"] == "FeatureCollection"
    assert str(out) in capsys.readouterr().out


def test_qgc_one_file_per_flying_uav(tmp_path):
    """--format qgc writes <stem>-<uav>.plan for each flying UAV into the -o directory."""
    assert main(["export", FIVE, PLAN, "--format", "qgc", "-o", str(tmp_path / "qgc")]) == 0
    names = sorted(p.name for p in (tmp_path / "qgc").iterdir())
    assert names == ["5-M1.plan", "5-M2.plan", "5-R1.plan", "5-R2.plan"]
    assert read_json(tmp_path / "qgc" / "5-R1.plan", PlanError)["fileType"] == "Plan"


def test_default_output_in_current_directory(tmp_path, monkeypatch):
    """Without -o the GeoJSON goes to <plan stem>.geojson in the current directory."""
    monkeypatch.chdir(tmp_path)
    assert main(["export", FIVE, PLAN, "--format", "geojson"]) == 0
    assert (tmp_path / "5.geojson").is_file()


def test_existing_output_needs_force(tmp_path, capsys):
    """An existing output is refused (exit 2, one line) unless --force is given."""
    out = tmp_path / "five.geojson"
    out.write_text("keep")
    assert main(["export", FIVE, PLAN, "--format", "geojson", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("mpp: error: ") and "--force" in err[0]
    assert out.read_text() == "keep"
    assert main(["export", FIVE, PLAN, "--format", "geojson", "-o", str(out), "--force"]) == 0
    assert out.read_text() != "keep"


def test_bad_input_exit_2(tmp_path, capsys):
    """A plan for another instance, a missing file or a bad format exit 2 with one line."""
    other = str(INSTANCES / "plans" / "4d.json")
    for argv in (["export", FIVE, other, "--format", "geojson", "-o", str(tmp_path / "x")],
                 ["export", FIVE, str(tmp_path / "none.json"), "--format", "qgc"],
                 ["export", FIVE, PLAN, "--format", "kml"]):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse usage errors exit through _Parser.exit
            code = exc.code
        assert code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("mpp: error: ")
    assert not (tmp_path / "x").exists()


def test_infeasible_plan_qgc_exit_1(tmp_path, capsys):
    """An infeasible plan is not exported as QGC missions (exit 1); GeoJSON still is."""
    plan = read_json(PLAN, PlanError)
    plan["tasks"]["T4"]["start_h"] = 0.0  # T4's window starts at 3 h: rule 1
    bad = tmp_path / "bad.json"
    write_json(bad, plan)
    out = tmp_path / "qgc"
    assert main(["export", FIVE, str(bad), "--format", "qgc", "-o", str(out)]) == 1
    assert "infeasible" in capsys.readouterr().out and not out.exists()
    geo = tmp_path / "bad.geojson"
    assert main(["export", FIVE, str(bad), "--format", "geojson", "-o", str(geo)]) == 0
    assert json.loads(geo.read_text())["feasible"] is False


def test_bad_output_paths_are_one_line_and_write_nothing(tmp_path, capsys):
    """qgc into a file, geojson under a file, geojson onto a folder, a .plan name that is
    a folder: exit 2, one line, nothing written (not even the other UAVs' files)."""
    (tmp_path / "file").write_text("mine")
    (tmp_path / "qgc" / "5-R1.plan").mkdir(parents=True)
    cases = {("qgc", "file"): "file is not a folder",
             ("geojson", "file/x.geojson"): "file is not a folder",
             ("geojson", "qgc"): "is a folder, not a file",
             ("qgc", "qgc"): "5-R1.plan: is a folder, not a file"}
    for (fmt, out), message in cases.items():
        argv = ["export", FIVE, PLAN, "--format", fmt, "-o", str(tmp_path / out), "--force"]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], err
    assert (tmp_path / "file").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["5-R1.plan", "file", "qgc"]


def test_a_failing_write_is_one_line_and_leaves_no_temporary(tmp_path, capsys, monkeypatch):
    """A full disk while writing the GeoJSON: exit 2, one line, no temporary file."""
    def full(self, *args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full)
    out = tmp_path / "five.geojson"
    assert main(["export", FIVE, PLAN, "--format", "geojson", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot write (No space left on device)" in err[0]
    assert list(tmp_path.iterdir()) == []
