"""The GA against the stored exact fronts, its front files, determinism, time limit and
interruption."""

from __future__ import annotations

import json

import pytest
from ga_support import INSTANCES

import mpp
from mpp.cli import main
from mpp.evaluate import evaluate
from mpp.front import Front
from mpp.ga import GAParams, nsga2
from mpp.indicators import hypervolume_gap
from mpp.io import load_front

OBJ = ("distance_nm", "makespan_h")


def _exact(iid: str):
    path = INSTANCES / "fronts" / f"{iid}__distance_nm__makespan_h.json"
    if not path.exists():
        pytest.skip(f"no stored exact front {path.name} (scripts/compute_fronts.py)")
    instance = mpp.load(INSTANCES / f"{iid}.json")
    return instance, load_front(path, instance)


@pytest.mark.parametrize("iid", ["3", "1", "5"])
def test_fast_preset_reaches_the_exact_front(iid: str) -> None:
    """With `GAParams.fast` and one seed the GA's front has hypervolume gap <= 1e-3 to the
    stored exact front, and every plan of it passes `evaluate` with the point's values
    (on 5, seed 0 missed a point before the local search)."""
    instance, exact = _exact(iid)
    result = nsga2(instance, OBJ, seed=0, params=GAParams.fast(), exact=exact.points)
    assert hypervolume_gap(result.front.points, exact.points) <= 1e-3
    assert result.hv_gap <= 1e-3 and result.evaluations <= 11_800
    for point, plan in zip(result.front.points, result.front.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible
        assert point == tuple(verdict.objectives[n] for n in OBJ)


def test_the_result_front_is_the_shared_front(tiny) -> None:
    """GAResult.front is an `mpp.front.Front`: method moga-csp, not exact, with the run's
    statistics."""
    result = nsga2(tiny[0], OBJ, seed=2, population=30, mu=5, lambda_=30, generations=4)
    front = result.front
    assert isinstance(front, Front)
    assert (front.instance, front.method, front.exact) == (tiny[0].name, "moga-csp", False)
    assert front.objectives == OBJ
    assert front.stats["generations"] == result.generations
    assert front.stats["evaluations"] == result.evaluations
    assert front.stats["seed"] == 2


def _cli_front(tmp_path, name: str, *extra: str) -> str:
    out = tmp_path / name
    code = main(["front", str(INSTANCES / "3.json"), "--method", "ga", "--seed", "4",
                 "--population", "40", "--generations", "8", *extra, "-o", str(out)])
    assert code == 0
    return out.read_text()


def test_cli_ga_front_file_loads_and_is_not_exact(tmp_path, capsys) -> None:
    """``mpp front --method ga -o F.json`` writes a front that `load_front` reads back,
    with ``exact: false``, and reports per-generation progress on stderr."""
    _cli_front(tmp_path, "F.json")
    instance = mpp.load(INSTANCES / "3.json")
    front = load_front(tmp_path / "F.json", instance)
    assert front.exact is False and front.method == "moga-csp" and len(front) > 0
    assert all(evaluate(instance, p).feasible for p in front.plans)
    err = capsys.readouterr().err
    assert "generation 0:" in err and "generation 8:" in err


def test_same_seed_gives_byte_identical_front_files(tmp_path) -> None:
    """Two CLI runs with one seed write the same file, byte for byte."""
    first, second = (_cli_front(tmp_path, name) for name in ("a.json", "b.json"))
    assert first == second
    assert json.loads(first)["points"]


def test_time_limit_stops_after_the_generation_that_passes_it(tiny) -> None:
    """time_limit=0 stops before generation 1: the result is generation 0's front."""
    result = nsga2(tiny[0], OBJ, seed=1, population=30, mu=5, lambda_=30, generations=50,
                   time_limit=0.0)
    assert result.generations == 0 and result.stopped_by_time
    assert len(result.statistics) == 1


def test_keyboard_interrupt_returns_the_front_so_far(tiny) -> None:
    """An interrupt during the run returns the last complete population's front."""
    seen = []

    def progress(row) -> None:
        seen.append(row.generation)
        if row.generation == 3:
            raise KeyboardInterrupt

    result = nsga2(tiny[0], OBJ, seed=1, population=30, mu=5, lambda_=30, generations=50,
                   progress=progress)
    assert result.interrupted and result.front.stats["interrupted"]
    assert seen == [0, 1, 2, 3] and result.generations == 3
    assert len(result.front) > 0
    assert all(evaluate(tiny[0], p).feasible for p in result.front.plans)
