"""Wall and CPU time of campaigns and fronts on 1 and 2 Dask workers, in one session.

Run: ``python scripts/bench_distributed.py [--seeds 10] [--ids 1,2,...] [--no-triple]``.

1. The paper's Table 10 campaign (`mpp.compare.compare`: the nine instances x seeds,
   `GAParams.fast`, distance/makespan, against ``instances/fronts/``) on a
   `LocalCluster` of 1, then of 2 worker processes (one thread each).
2. The 4d distance/makespan front (the slowest pair) serially and with its ranges of
   makespan on 2 workers (CP-SAT's default portfolio in every solve).
3. The 4e distance/makespan/fuel front serially: `exact_front` splits only
   two-objective fronts, so an executor does not change how it runs.

Prints one markdown table row per measurement: wall seconds, CPU seconds (this process
plus, for campaigns, the workers' CPU during the runs) and the load average.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import mpp
from mpp.compare import compare
from mpp.compare.references import stored
from mpp.distributed import Pool
from mpp.mobb import exact_front

ROOT = Path(__file__).resolve().parents[1]
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
PAIR = ("distance_nm", "makespan_h")
TRIPLE = ("distance_nm", "makespan_h", "fuel_kg")


def row(what: str, workers: str, wall: float, cpu: float, note: str = "") -> None:
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"| {what} | {workers} | {wall:.1f} | {cpu:.1f} | {load} | {note} |", flush=True)


def campaign(ids: list[str], seeds: int, workers: int) -> None:
    from distributed import LocalCluster

    missions = {i: mpp.load(ROOT / "instances" / f"{i}.json") for i in ids}
    refs = {i: stored(ROOT / "instances" / "fronts" / f"{i}__{'__'.join(PAIR)}.json",
                      missions[i], PAIR) for i in ids}
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        cpu = time.process_time()
        result = compare(missions, PAIR, seeds=range(seeds), references=refs,
                         scheduler=cluster.scheduler_address)
        cpu = time.process_time() - cpu + sum(r.cpu_seconds for r in result.runs)
    gaps = sorted(r.gap for r in result.runs)
    row(f"Table 10 campaign ({len(ids)} x {seeds} GA runs)", str(workers), result.seconds,
        cpu, f"sum of run times {sum(r.seconds for r in result.runs):.1f} s; "
             f"median gap {gaps[len(gaps) // 2]:.1e}")


def front(iid: str, objectives: tuple[str, ...], scheduler: str | None, label: str) -> None:
    instance = mpp.load(ROOT / "instances" / f"{iid}.json")
    cpu, wall = time.process_time(), time.perf_counter()
    with Pool(scheduler) as pool:
        result = exact_front(instance, objectives, executor=pool.executor)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    row(f"{iid} front {', '.join(objectives)}", label, wall, cpu,
        f"{len(result)} points, {result.stats['subsolves']} sub-solves, exact "
        f"{str(result.exact).lower()}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ids", default=",".join(IDS))
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--no-triple", action="store_true", help="skip the 4e triple")
    args = parser.parse_args(argv)
    ids = [i.strip() for i in args.ids.split(",") if i.strip()]
    print(f"cores: {os.cpu_count()}; command: python scripts/bench_distributed.py "
          + " ".join(sys.argv[1:] if argv is None else argv))
    print("| what | workers | wall s | CPU s | load average (1, 5, 15 min) | note |")
    print("|---|---:|---:|---:|---|---|")
    for workers in (1, 2):
        campaign(ids, args.seeds, workers)
    from distributed import LocalCluster

    front("4d", PAIR, None, "serial")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        front("4d", PAIR, cluster.scheduler_address, "2 (ranges of makespan)")
    if not args.no_triple:
        front("4e", TRIPLE, None, "serial (no split for 3 objectives)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
