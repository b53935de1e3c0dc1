"""The output folder of ``mpp solve``: the front, its plans, pictures and exports.

`write_solution` fills a staging folder and hands it to `mpp.output.write_folder`,
which seals it with a manifest and puts it in place whole, replacing (with ``force``)
only an earlier mpp output that holds nothing else.
"""

from __future__ import annotations

import os
from pathlib import Path

from mpp.front import Front
from mpp.io import plan_to_dict, save_front, write_json
from mpp.model import Instance
from mpp.output import write_folder


def write_solution(instance: Instance, front: Front, directory: str | os.PathLike, *,
                   force: bool = False, reference: Front | None = None) -> list[Path]:
    """Write ``front`` into ``directory``: ``report.html`` (`mpp.report`), ``front.json``,
    ``plans/NN.json``, and per plan a picture (map and Gantt chart), a GeoJSON file and
    QGroundControl ``.plan`` files, plus ``pictures/front.png`` for two objectives
    (against ``reference`` when given).

    The folder appears complete or not at all. An existing one is replaced only with
    ``force`` and only when it is an mpp output holding nothing mpp did not write
    (`mpp.output.check_folder`); otherwise `OutputError` says why. Returns the files
    written, relative to ``directory``.
    """
    return write_folder(directory, lambda staging: _fill(staging, instance, front, reference),
                        force=force)


def _fill(folder: Path, instance: Instance, front: Front, reference: Front | None) -> None:
    from mpp.export import plan_to_geojson, plan_to_qgc
    from mpp.plotting import plot_front, plot_plan, save_figure
    from mpp.report import write_report

    save_front(folder / "front.json", front, instance)
    if len(front):
        write_report(instance, front, folder / "report.html")
    for k, plan in enumerate(front.plans, start=1):
        stem = f"{k:02d}"
        write_json(folder / "plans" / f"{stem}.json", plan_to_dict(plan, instance))
        plot_plan(instance, plan, folder / "pictures" / f"plan-{stem}.png")
        write_json(folder / "exports" / f"plan-{stem}.geojson", plan_to_geojson(instance, plan))
        for uid, up in plan.uavs.items():
            if up.sequence:
                write_json(folder / "exports" / f"plan-{stem}-{uid}.plan",
                           plan_to_qgc(instance, plan, uid))
    if len(front.objectives) == 2 and len(front):
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 5))
        try:
            plot_front(front, reference, ax=ax)
            save_figure(fig, folder / "pictures" / "front.png")
        finally:
            plt.close(fig)
