"""``mpp compare`` and `mpp.compare`: cached exact fronts, unproven fronts, the folder."""

import csv
import shutil
from pathlib import Path

import pytest

import mpp
from mpp.cache import Cache
from mpp.cli import main
from mpp.compare import compare
from mpp.compare.references import cache_key
from mpp.ga import GAParams
from mpp.indicators import hypervolume_gap
from mpp.output import read_manifest

ROOT = Path(__file__).resolve().parents[1]
OBJECTIVES = ("distance_nm", "makespan_h")
TINY = GAParams.fast(generations=2, initial_population=200, stop_generations=2)


def test_the_exact_front_is_computed_once_and_found_by_content(tmp_path):
    """A second campaign reads the cached front, also for a copy of the mission under
    another name; the cached front equals the computed one."""
    cache = Cache(tmp_path / "cache")
    instance = mpp.load(ROOT / "instances" / "3.json")
    kwargs = dict(seeds=[0], ga_params=TINY, cache=cache, exact_workers=1)
    first = compare({"3": instance}, OBJECTIVES, **kwargs)
    shutil.copy(ROOT / "instances" / "3.json", tmp_path / "copy.json")
    again = compare({"copy": mpp.load(tmp_path / "copy.json")}, OBJECTIVES, **kwargs)
    assert first.references["3"].source.startswith("computed")
    assert again.references["copy"].source == "cache"
    assert again.references["copy"].front.points == first.references["3"].front.points
    assert again.runs[0].gap == first.runs[0].gap
    assert len(list((tmp_path / "cache").glob("*.entry"))) == 1


def test_an_unproven_front_is_not_cached_and_the_best_known_front_is_used(tmp_path):
    """One sub-solve cannot prove instance 1's three-point front: the campaign says so
    and measures the gaps against the union of the exact points found and the runs'."""
    cache = Cache(tmp_path / "cache")
    instance = mpp.load(ROOT / "instances" / "1.json")
    campaign = compare({"1": instance}, OBJECTIVES, seeds=[0, 1], ga_params=TINY,
                       methods=("hybrid",), iterations=100, cache=cache, max_subsolves=1,
                       exact_workers=1)
    ref = campaign.references["1"]
    assert not ref.proven and len(ref.front) == 1
    assert cache.get(cache_key(instance, OBJECTIVES)) is None
    best = campaign.best["1"]
    union = set(ref.front.points) | {p for r in campaign.runs for p in r.points}
    assert set(best) <= union and len(best) >= 1
    for run in campaign.runs:
        assert run.gap == hypervolume_gap(run.points, best)
        assert run.gap >= -1e-12  # nothing beats the front it is part of


def _compare(tmp_path, *extra):
    return main(["compare", str(ROOT / "instances" / "3.json"),
                 str(ROOT / "instances" / "4b.json"), "--seeds", "2", "--methods", "ga,hybrid",
                 "--generations", "2", "--iterations", "50", "--fronts",
                 str(ROOT / "instances" / "fronts"), "--cache", str(tmp_path / "cache"),
                 "-o", str(tmp_path / "out"), *extra])


def test_compare_writes_its_folder_and_refuses_to_overwrite_it(tmp_path, capsys):
    assert _compare(tmp_path) == 0
    out = capsys.readouterr()
    assert "8 runs in" in out.out and "runs:" in out.err  # the progress bar, on stderr
    files = read_manifest(tmp_path / "out")
    assert set(files) == {"table.md", "table.csv", "runs.csv", "summary.png",
                          "fronts/3.png", "fronts/4b.png"}
    with open(tmp_path / "out" / "table.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["instance"], r["method"], r["runs"]) for r in rows] == [
        ("3", "ga", "2"), ("3", "hybrid", "2"), ("4b", "ga", "2"), ("4b", "hybrid", "2")]
    table = (tmp_path / "out" / "table.md").read_text()
    assert "stored 3__distance_nm__makespan_h.json" in table
    assert not list((tmp_path / "cache").glob("*.entry"))  # stored fronts: nothing computed
    assert _compare(tmp_path) == 2
    assert "exists already" in capsys.readouterr().err
    assert _compare(tmp_path, "--force") == 0


@pytest.mark.parametrize("args, message", [
    (["--methods", "ga,sa"], "--methods: unknown method 'sa'"),
    (["--seeds", "0"], "--seeds: must be 1 or more"),
    (["--objectives", "distance_nm,speed"], "--objectives: unknown objective 'speed'"),
    (["--processes", "0"], "--processes: must be 1 or more"),
])
def test_bad_arguments_are_one_line_and_exit_2(tmp_path, capsys, args, message):
    assert _compare(tmp_path, *args) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"mpp: error: {message}") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_two_missions_of_one_name_are_refused(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    shutil.copy(ROOT / "instances" / "3.json", tmp_path / "a" / "3.json")
    code = main(["compare", str(ROOT / "instances" / "3.json"), str(tmp_path / "a" / "3.json"),
                 "-o", str(tmp_path / "out")])
    assert code == 2
    assert "a second mission named '3'" in capsys.readouterr().err
