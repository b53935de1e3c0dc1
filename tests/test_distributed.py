"""Work on a Dask cluster equals the serial work, and survives a worker that dies.

A `LocalCluster` of 2 worker processes (one thread each) stands in for a real cluster:
the jobs cross process boundaries as plain data exactly as they would cross machines.
All budgets count steps (sub-solves, generations, search steps), never seconds, so the
serial and distributed results can be compared for equality.
"""

import os
import signal
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

import mpp  # noqa: E402
import mpp.distributed as md  # noqa: E402
from mpp.cli import main  # noqa: E402
from mpp.compare import compare  # noqa: E402
from mpp.compare.references import stored  # noqa: E402
from mpp.distributed import Pool  # noqa: E402
from mpp.ga import GAParams  # noqa: E402
from mpp.heuristic.parallel import split_lns_front  # noqa: E402
from mpp.io import front_to_dict  # noqa: E402
from mpp.mobb import exact_front  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OBJECTIVES = ("distance_nm", "makespan_h")
PARAMS = GAParams.fast(generations=4, initial_population=300, stop_generations=4)


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c


def _missions(*ids):
    return {i: mpp.load(ROOT / "instances" / f"{i}.json") for i in ids}


def _stored(missions):
    return {i: stored(ROOT / "instances" / "fronts" / f"{i}__distance_nm__makespan_h.json",
                      inst, OBJECTIVES) for i, inst in missions.items()}


def _campaign(**kwargs):
    missions = _missions("3", "4b")
    return compare(missions, OBJECTIVES, seeds=range(3), methods=("ga", "hybrid"),
                   ga_params=PARAMS, iterations=300, references=_stored(missions), **kwargs)


def _results(campaign):
    """Everything a run found (its seconds differ from run to run), as exact text: the
    repr of a float round-trips, and NaN (no reach generation) equals itself there."""
    return [repr(replace(r, seconds=0.0, cpu_seconds=0.0)) for r in campaign.runs]


@pytest.fixture(scope="module")
def serial_campaign():
    return _campaign()


def test_exact_front_on_the_cluster_equals_the_serial_one(cluster):
    """Instance 1's three-point front: the ranges of makespan solved on two Dask workers
    give the front of two local processes byte for byte, and the serial front's points."""
    instance = mpp.load(ROOT / "instances" / "1.json")
    serial = exact_front(instance, OBJECTIVES, workers=1)
    with Pool(processes=2) as pool:
        local = exact_front(instance, OBJECTIVES, workers=1, executor=pool.executor)
    with Pool(cluster.scheduler_address) as pool:
        dask = exact_front(instance, OBJECTIVES, workers=1, executor=pool.executor)
    assert dask.exact and len(dask) == 3
    assert front_to_dict(dask, instance) == front_to_dict(local, instance)
    np.testing.assert_allclose(dask.points, serial.points, rtol=1e-4)
    assert dask.stats["subsolves"] > serial.stats["subsolves"]  # it was split


def test_harness_on_the_cluster_equals_the_serial_run(cluster, serial_campaign):
    campaign = _campaign(scheduler=cluster.scheduler_address)
    assert campaign.workers == 2
    assert len(campaign.runs) == 2 * 2 * 3
    assert _results(campaign) == _results(serial_campaign)
    assert [(r.mission, r.method, r.seed) for r in campaign.runs] == [
        (m, k, s) for m in ("3", "4b") for k in ("ga", "hybrid") for s in range(3)]


def test_a_killed_worker_costs_a_retry_not_the_run(cluster, serial_campaign):
    """After the first result, the process of a worker that holds a task is killed
    (SIGKILL, no goodbye); its nanny starts a new one and every result still arrives,
    equal to the serial run's."""
    killed = []
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        before = client.run(os.getpid)

        def kill_once(run) -> None:
            if killed:
                return
            busy = [w for w, keys in client.processing().items() if keys]
            if busy:
                os.kill(before[busy[0]], signal.SIGKILL)
                killed.append(busy[0])

        campaign = _campaign(scheduler=cluster.scheduler_address, on_run=kill_once)
        client.wait_for_workers(2, timeout=60)
        after = client.run(os.getpid)
    assert killed, "no worker was busy after the first result"
    assert before[killed[0]] not in after.values()
    assert _results(campaign) == _results(serial_campaign)


def test_split_search_on_the_cluster_equals_local_processes(cluster):
    """The hybrid's independent searches merge to the same front wherever they ran."""
    instance = mpp.load(ROOT / "instances" / "4e.json")
    with Pool() as pool:
        here = split_lns_front(instance, OBJECTIVES, pool, searches=3, seed=2, iterations=200)
    with Pool(cluster.scheduler_address) as pool:
        there = split_lns_front(instance, OBJECTIVES, pool, searches=3, seed=2,
                                iterations=200)
    assert front_to_dict(there, instance) == front_to_dict(here, instance)
    assert here.stats["seeds"] == [6, 7, 8] and here.stats["iterations"] == 600


def test_solve_on_the_cluster_sends_the_exact_ranges(cluster):
    """``solve(scheduler=...)`` proves the same front as the serial call."""
    instance = mpp.load(ROOT / "instances" / "5.json")
    serial = mpp.solve(instance, OBJECTIVES, method="exact", time_limit=120)
    dask = mpp.solve(instance, OBJECTIVES, method="exact", time_limit=120,
                     scheduler=cluster.scheduler_address)
    assert dask.exact
    np.testing.assert_allclose(dask.points, serial.points, rtol=1e-4)


def _die_once(marker: str) -> int:
    """A job whose first attempt kills its own process."""
    if not os.path.exists(marker):
        Path(marker).touch()
        os._exit(1)
    return 42


def test_local_processes_retry_after_a_worker_died(tmp_path):
    with Pool(processes=2) as pool:
        results = dict(pool.map(_die_once, [str(tmp_path / "m")] * 3))
    assert results == {0: 42, 1: 42, 2: 42}


def test_unreachable_scheduler_is_one_line_and_exit_2(capsys, monkeypatch):
    monkeypatch.setattr(md, "CONNECT_TIMEOUT", 1.0)
    code = main(["front", str(ROOT / "instances" / "5.json"), "--scheduler",
                 "tcp://127.0.0.1:9"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("mpp: error: --scheduler 'tcp://127.0.0.1:9': cannot connect")
    assert err.count("\n") == 1
