"""The planner's main job: the best front a time budget allows, and its output folder.

`solve` tries the exact front first; when it cannot be proven within the budget it
seeds the GA with the points found and returns the merged, non-dominated front.
`write_solution` writes the front, one plan file per point, pictures and exports into a
folder, atomically: everything goes to a temporary folder renamed into place.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from mpp.errors import MppError
from mpp.evaluate import evaluate
from mpp.front import Front
from mpp.io import plan_to_dict, save_front, write_json
from mpp.model import Instance

METHODS = ("auto", "exact", "ga")


def solve(instance: Instance, objectives: Sequence[str] = ("distance_nm", "makespan_h"), *,
          method: str = "auto", time_limit: float | None = 60.0, seed: int = 0,
          on_point: Callable | None = None, on_generation: Callable | None = None) -> Front:
    """The Pareto front of ``instance``: exact when it is proven within ``time_limit``
    (``method="auto"`` or ``"exact"``), else completed by the GA (``"auto"`` or ``"ga"``)."""
    from mpp.ga import GAParams, nsga2
    from mpp.mobb import exact_front

    if method not in METHODS:
        raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    objectives = tuple(objectives)
    seeds: tuple = ()
    exact = None
    if method in ("auto", "exact"):
        exact = exact_front(instance, objectives, time_limit=time_limit, on_point=on_point)
        if method == "exact" or exact.exact:
            return exact
        seeds = exact.plans
    result = nsga2(instance, objectives, seed=seed, params=GAParams.fast(), initial=seeds,
                   time_limit=time_limit, progress=on_generation)
    if exact is None:
        return result.front
    evaluated = [(evaluate(instance, p).objectives, p) for p in (*exact.plans, *result.front.plans)]
    stats = {"exact_points": len(exact), "exact_subsolves": exact.stats["subsolves"],
             "ga_generations": result.generations, "ga_evaluations": result.evaluations,
             "seed": seed}
    return Front.from_plans(instance.name, objectives, "exact+moga-csp", False, evaluated,
                            stats, seconds=exact.seconds + result.seconds)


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
