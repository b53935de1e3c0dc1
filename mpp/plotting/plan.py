"""`plot_plan` (map and Gantt chart in one PNG) and `save_figure` (atomic writes)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from mpp.export.route import timed_evaluation
from mpp.model import Instance, Plan
from mpp.output import atomic_file
from mpp.plotting.gantt import plot_gantt
from mpp.plotting.mission_map import plot_map

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def save_figure(fig: Figure, path: str | os.PathLike, *, dpi: float = 150,
                force: bool = True) -> Path:
    """Write ``fig`` to ``path`` atomically (`mpp.output.atomic_file`).

    The format follows the suffix (``.png`` when there is none); an existing file is
    refused unless ``force``.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    with atomic_file(path, force=force) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi)
    return path


def plot_plan(instance: Instance, plan: Plan, path: str | os.PathLike, *,
              dpi: float = 120, force: bool = True) -> Path:
    """Draw the map (`plot_map`) above the Gantt chart (`plot_gantt`) of ``plan`` and
    write them to ``path`` as one image; the title gives the objectives."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    verdict = timed_evaluation(instance, plan)
    rows = len(instance.uavs)
    gantt = 1.2 + 0.22 * rows
    fig = Figure(figsize=(11, 6.5 + gantt), layout="constrained")
    FigureCanvasAgg(fig)
    top, bottom = fig.subfigures(2, 1, height_ratios=[6.5, gantt])  # each its own width
    plot_gantt(instance, plan, ax=bottom.add_subplot())
    plot_map(instance, plan, ax=top.add_subplot())  # last: it places labels on the layout
    o = verdict.objectives
    status = "feasible" if verdict.feasible else f"INFEASIBLE ({len(verdict.violations)} "\
        "violations)"
    fig.suptitle(f"instance {instance.name}: {status}; {o['uavs']:g} UAVs, distance "
                 f"{o['distance_nm']:.1f} NM, makespan {o['makespan_h']:.2f} h, fuel "
                 f"{o['fuel_kg']:.1f} kg, flight time {o['flight_time_h']:.2f} h, "
                 f"cost {o['cost']:.1f}", fontsize="medium")
    return save_figure(fig, path, dpi=dpi, force=force)
