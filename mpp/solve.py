"""The planner's main job: the best front a time budget allows, and its output folder.

`solve` picks by size: the exact front where it can be proven, otherwise the hybrid
heuristic (regret insertion and large-neighbourhood search), seeded with the exact
points found, for the rest of the budget.
`write_solution` writes the front, one plan file per point, pictures and exports into a
folder, atomically: everything goes to a temporary folder renamed into place.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

from mpp.errors import MppError, NoPlanError
from mpp.front import Front
from mpp.io import plan_to_dict, save_front, write_json
from mpp.model import FrozenMap, Instance

METHODS = ("auto", "exact", "hybrid", "ga")
EXACT_MAX_TASKS = 12
"""``auto`` tries to prove the front up to this many tasks (docs/benchmarks.md: 12-task
fronts prove in about 20 s, 18-task ones not in 300 s)."""
EXACT_SHARE = 0.5
"""Share of ``auto``'s budget the exact attempt may use before the heuristic takes over."""


def solve(instance: Instance, objectives: Sequence[str] = ("distance_nm", "makespan_h"), *,
          method: str = "auto", time_limit: float = 60.0, seed: int = 0,
          max_subsolves: int | None = None, on_point: Callable | None = None,
          on_generation: Callable | None = None,
          on_progress: Callable[[int, list[tuple[float, ...]]], None] | None = None) -> Front:
    """The Pareto front of ``instance`` within ``time_limit`` seconds in all.

    ``exact``: the epsilon-constraint front (`mpp.mobb`), ``exact: false`` if unproven.
    ``hybrid``: regret insertion and large-neighbourhood search (`mpp.heuristic`).
    ``ga``: the MOGA-CSP seeded with the regret-insertion plans.
    ``auto``: up to `EXACT_MAX_TASKS` tasks the exact front, if it is proven within
    `EXACT_SHARE` of the budget; otherwise (and beyond that size) the hybrid for the
    rest of the budget, seeded with the exact points found. ``max_subsolves`` caps the
    exact attempt's CP-SAT sub-solves (a budget independent of the machine's speed).

    Raises `NoPlanError` when no feasible plan was found, `InfeasibleError` when the
    mission is proven to have none.
    """
    from mpp.ga import GAParams, nsga2
    from mpp.heuristic import construct, lns_front
    from mpp.mobb import exact_front

    if method not in METHODS:
        raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    if not time_limit or time_limit <= 0:
        raise MppError(f"the time limit must be positive seconds, not {time_limit!r}")
    objectives = tuple(objectives)
    started = time.monotonic()
    exact = None
    if method == "exact" or (method == "auto" and len(instance.tasks) <= EXACT_MAX_TASKS):
        share = 1.0 if method == "exact" else EXACT_SHARE
        exact = exact_front(instance, objectives, time_limit=share * time_limit,
                            max_subsolves=max_subsolves, on_point=on_point)
        if method == "exact" or exact.exact:
            return _found(exact, time_limit)
    rest = max(0.0, time_limit - (time.monotonic() - started))
    if method == "ga":
        seeds = [p for p in (construct(instance, o) for o in objectives) if p is not None]
        front = nsga2(instance, objectives, seed=seed, params=GAParams.fast(),
                      initial=seeds, time_limit=rest, progress=on_generation).front
    else:
        front, _ = lns_front(instance, objectives, time_limit=rest, seed=seed,
                             initial=exact.plans if exact else (), progress=on_progress)
    if exact is not None:
        front = replace(front, method=f"exact+{front.method}", stats=FrozenMap({
            **front.stats, "exact_points": len(exact),
            "exact_subsolves": exact.stats["subsolves"]}))
    return _found(replace(front, seconds=time.monotonic() - started), time_limit)


def _found(front: Front, time_limit: float) -> Front:
    """``front``, or `NoPlanError` if it is empty."""
    if not len(front):
        raise NoPlanError(f"no feasible plan found within {time_limit:g} s "
                          "(this does not prove the mission infeasible: try a longer "
                          "--time-limit)")
    return front


def write_solution(instance: Instance, front: Front, directory: str | os.PathLike, *,
                   force: bool = False, reference: Front | None = None) -> list[Path]:
    """Write ``front`` into ``directory``: ``front.json``, ``plans/NN.json``, and per plan
    a picture (map and Gantt chart), a GeoJSON file and QGroundControl ``.plan`` files,
    plus ``front.png`` for two objectives (against ``reference`` when given).

    The folder appears complete or not at all; an existing one is replaced only with
    ``force``. Returns the files written, relative to ``directory``.
    """
    from mpp.export import plan_to_geojson, plan_to_qgc
    from mpp.plotting import plot_front, plot_plan, save_figure

    target = Path(directory)
    if target.exists() and not force:
        raise MppError(f"{target}: exists already (use --force to replace it)")
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        save_front(staging / "front.json", front, instance)
        for k, plan in enumerate(front.plans, start=1):
            stem = f"{k:02d}"
            write_json(staging / "plans" / f"{stem}.json", plan_to_dict(plan, instance))
            plot_plan(instance, plan, staging / "pictures" / f"plan-{stem}.png")
            write_json(staging / "exports" / f"plan-{stem}.geojson",
                       plan_to_geojson(instance, plan))
            for uid, up in plan.uavs.items():
                if up.sequence:
                    write_json(staging / "exports" / f"plan-{stem}-{uid}.plan",
                               plan_to_qgc(instance, plan, uid))
        if len(front.objectives) == 2 and len(front):
            import matplotlib.pyplot as plt

            fig, ax = plt.subplots(figsize=(7, 5))
            plot_front(front, reference, ax=ax)
            save_figure(fig, staging / "pictures" / "front.png")
            plt.close(fig)
        written = sorted(p.relative_to(staging) for p in staging.rglob("*") if p.is_file())
        if target.exists():
            shutil.rmtree(target)
        os.replace(staging, target)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return written
