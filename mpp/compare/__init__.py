"""Campaigns: methods x seeds on missions, against their exact fronts (the paper's Table 10).

::

    from mpp.compare import compare, write_campaign
    campaign = compare({"5": mpp.load("instances/5.json")}, seeds=range(10),
                       methods=("ga", "hybrid"), scheduler=None, processes=2)
    write_campaign(campaign, "out/compare")        # table.md/.csv, runs.csv, plots

Each mission's reference front comes first (`mpp.compare.references`: stored, cached or
computed once). Then the mission x method x seed grid runs on a `mpp.distributed.Pool`:
a Dask cluster (``scheduler``), local processes, or this process; every job is plain
data, and results are put back in grid order, so the campaign does not depend on where
or in which order its runs finished. Gaps are measured once every run is in, against
the proven front or, when the exact front was not proven within its budget, the best
known front.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, replace

from mpp.cache import Cache
from mpp.compare.references import Reference, best_known, exact
from mpp.compare.report import write_campaign
from mpp.compare.runs import METHODS, TARGET, Run, job, run_job
from mpp.cp.complete import DEFAULT_TIME_LIMIT
from mpp.distributed import Pool, payload
from mpp.errors import MppError
from mpp.ga import GAParams
from mpp.indicators import hypervolume_gap
from mpp.model import Instance

__all__ = ["METHODS", "TARGET", "Campaign", "Run", "compare", "write_campaign"]

HYBRID_ITERATIONS = 2000
"""Steps of a hybrid run: a step budget, so a seed gives the same run on any machine."""
EXACT_TIME_LIMIT = 300.0
"""Seconds an exact front may take before the campaign uses the best known front."""


@dataclass(frozen=True)
class Campaign:
    """What a campaign ran and found."""

    objectives: tuple[str, ...]
    methods: tuple[str, ...]
    seeds: tuple[int, ...]
    ga_params: GAParams
    iterations: int
    repair_time_limit: float | None
    references: Mapping[str, Reference]
    """Per mission label, in the order given."""
    best: Mapping[str, tuple[tuple[float, ...], ...]]
    """Per mission, the points the gaps are measured against (`best_known`)."""
    runs: tuple[Run, ...]
    """In grid order: mission, method, seed."""
    seconds: float
    workers: int


def compare(missions: Mapping[str, Instance],
            objectives: Sequence[str] = ("distance_nm", "makespan_h"), *,
            seeds: Iterable[int] = range(10), methods: Sequence[str] = ("ga",),
            ga_params: GAParams | None = None, iterations: int = HYBRID_ITERATIONS,
            repair_time_limit: float | None = DEFAULT_TIME_LIMIT,
            references: Mapping[str, Reference] | None = None, cache: Cache | None = None,
            exact_time_limit: float | None = EXACT_TIME_LIMIT,
            max_subsolves: int | None = None, exact_workers: int | None = None,
            scheduler: str | None = None, processes: int | None = None,
            progress: bool = False, on_run: Callable[[Run], None] | None = None) -> Campaign:
    """Run every method with every seed on every mission (labels to instances).

    ``references`` gives stored fronts by label; the others come from ``cache`` or are
    computed within ``exact_time_limit`` seconds / ``max_subsolves`` sub-solves with
    ``exact_workers`` CP-SAT workers a solve. ``scheduler`` (a Dask scheduler address)
    or ``processes`` (local processes) run the grid and the fronts' sub-solves side by
    side. ``progress`` shows a bar on stderr; ``on_run`` is called with each finished run.
    """
    objectives, methods, seeds = tuple(objectives), tuple(methods), tuple(seeds)
    if not missions:
        raise MppError("give one or more missions")
    if not seeds or not methods:
        raise MppError("give one or more seeds and one or more methods")
    for method in methods:
        if method not in METHODS:
            raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    params = ga_params or GAParams.fast()
    began = time.perf_counter()
    with Pool(scheduler, processes) as pool:
        refs = dict(references or {})
        for label, instance in missions.items():
            if label not in refs:
                if progress:
                    print(f"exact front of {label} ...", file=sys.stderr, flush=True)
                refs[label] = exact(instance, objectives, cache=cache,
                                    time_limit=exact_time_limit, max_subsolves=max_subsolves,
                                    workers=exact_workers, executor=pool.executor)
        refs = {label: refs[label] for label in missions}
        jobs = [job(payload(instance), label, objectives, method, seed,
                    ga_params=asdict(params), iterations=iterations,
                    repair_time_limit=repair_time_limit,
                    exact=[list(p) for p in refs[label].front.points]
                    if refs[label].proven else None)
                for label, instance in missions.items() for method in methods
                for seed in seeds]
        runs = _run_all(pool, jobs, progress, on_run)
        workers = pool.workers
    best = {label: best_known(ref.front, [r.points for r in runs if r.mission == label])
            for label, ref in refs.items()}
    runs = [replace(r, gap=hypervolume_gap(r.points, best[r.mission]))
            if best[r.mission] else r for r in runs]
    return Campaign(objectives, methods, seeds, params, iterations, repair_time_limit, refs,
                    best, tuple(runs), time.perf_counter() - began, workers)


def _run_all(pool: Pool, jobs: list[dict], progress: bool,
             on_run: Callable[[Run], None] | None) -> list[Run]:
    """Every job's `Run`, in job order, with a progress bar counting finished runs."""
    from tqdm import tqdm

    runs: list[Run | None] = [None] * len(jobs)
    with tqdm(total=len(jobs), desc="runs", unit="run", file=sys.stderr,
              disable=not progress) as bar:
        for index, data in pool.map(run_job, jobs):
            runs[index] = run = Run.from_dict(data)
            bar.update()
            if on_run is not None:
                on_run(run)
    return [r for r in runs if r is not None]
