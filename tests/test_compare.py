"""The GA-vs-exact harness (scripts/compare.py): its table agrees with the fronts it read."""

import csv
import importlib.util
import sys
from pathlib import Path

import pytest

from mpp.ga import GAParams, nsga2
from mpp.indicators import hypervolume_gap
from mpp.io import load_front, load_instance

ROOT = Path(__file__).resolve().parents[1]
OBJECTIVES = ("distance_nm", "makespan_h")


def _compare_module():
    spec = importlib.util.spec_from_file_location("compare", ROOT / "scripts" / "compare.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["3", "1"])
def test_table_matches_the_fronts_it_read(tmp_path, name):
    """Exact size, GA front size and gap in the CSV equal what the fronts themselves give."""
    out = tmp_path / "table"
    assert _compare_module().main(["--ids", name, "--seeds", "1", "--repair", "no",
                                   "--out", str(out)]) == 0
    with open(f"{out}.csv", newline="") as handle:
        (row,) = list(csv.DictReader(handle))
    instance = load_instance(ROOT / "instances" / f"{name}.json")
    exact = load_front(ROOT / "instances/fronts" / f"{name}__distance_nm__makespan_h.json",
                       instance)
    ga = nsga2(instance, OBJECTIVES, seed=0, params=GAParams.fast())
    assert int(row["exact_size"]) == len(exact)
    assert float(row["median_front_size"]) == len(ga.front)
    assert float(row["median_gap"]) == pytest.approx(
        hypervolume_gap(ga.front.points, exact.points), abs=1e-12)
    assert int(row["max_evaluations"]) == ga.evaluations
    assert (Path(f"{out}.md").read_text()).count(f"| {name} |") >= 1
