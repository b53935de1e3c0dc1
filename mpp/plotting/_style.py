"""Shared look of the plots and the report: colours (the paper's: tasks green, NFZs red,
coverage orange, exact front red, approximation blue, hypervolume gap yellow), labels,
axes. Colours are hex codes or CSS names, which matplotlib and Bokeh both read."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from mpp.model import Instance

OBJECTIVE_LABELS = {
    "uavs": "UAVs flying",
    "flight_time_h": "total flight time (h)",
    "fuel_kg": "fuel (kg)",
    "distance_nm": "distance (NM)",
    "cost": "cost (currency units)",
    "makespan_h": "makespan (h)",
}
TASK_COLOUR = "#2ca02c"
NFZ_COLOUR = "#d62728"
COVERAGE_COLOUR = "#ff7f0e"
EXACT_COLOUR = "#d62728"
APPROX_COLOUR = "#1f77b4"
GAP_COLOUR = "gold"
LEG_COLOUR = "#1f77b4"
LOITER_COLOUR = "lightgrey"
RETURN_COLOUR = "#9467bd"
UAV_PALETTE = ("#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
               "navy", "magenta", "teal", "black", "slateblue", "deepskyblue", "indigo",
               "sienna", "hotpink", "steelblue", "darkviolet", "darkslategray", "goldenrod",
               "grey")
"""Route colours, avoiding the red, green and orange of NFZs, tasks and coverage."""


def objective_label(name: str) -> str:
    """An axis label with units for an objective name."""
    return OBJECTIVE_LABELS.get(name, name)


def uav_colours(instance: Instance) -> dict[str, str]:
    """One colour per UAV, by its position in the instance (the same on every plot)."""
    return {u.id: UAV_PALETTE[i % len(UAV_PALETTE)] for i, u in enumerate(instance.uavs)}


def new_axes(ax: Axes | None, figsize: tuple[float, float]) -> Axes:
    """``ax``, or the axes of a new Agg figure (no display, no pyplot state)."""
    if ax is not None:
        return ax
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot()
