"""`plot_gantt`: each UAV's timeline as a row of bars (legs, waits, tasks, return)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mpp.model import Instance, Plan
from mpp.plotting._style import (
    LEG_COLOUR,
    LOITER_COLOUR,
    RETURN_COLOUR,
    TASK_COLOUR,
    new_axes,
    uav_colours,
)
from mpp.plotting.layers import plan_layers

if TYPE_CHECKING:
    from matplotlib.axes import Axes

BAR = 0.5
"""Height of a bar (rows are 1 apart)."""


def plot_gantt(instance: Instance, plan: Plan, ax: Axes | None = None) -> Axes:
    """Draw one row per UAV of the instance (idle ones say so): the legs to its tasks
    (hatched when flown at a profile other than the UAV's first), the loiter before
    each task, the tasks (labelled), and the return; a fixed window is outlined with a
    dashed, hatched frame; a dotted line marks the makespan. The row labels of flying
    UAVs have their colours on `plot_map`. Each kind of bar is one artist.

    Raises
    ------
    PlanError
        If the plan cannot be timed.
    """
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch

    ax = new_axes(ax, (9.0, 1.0 + 0.3 * len(instance.uavs)))
    layers = plan_layers(instance, plan)
    rows = {u.id: -i for i, u in enumerate(instance.uavs)}
    groups: dict[tuple[str, bool], list] = {}
    for bar in layers.bars:
        groups.setdefault((bar.kind, bar.first_profile), []).append(bar)
    for (kind, first), bars in sorted(groups.items()):
        high = 0.4 if kind == "window" else BAR / 2
        boxes = [[(b.start_h, rows[b.uav] - high), (b.end_h, rows[b.uav] - high),
                  (b.end_h, rows[b.uav] + high), (b.start_h, rows[b.uav] + high)]
                 for b in bars]
        hatch = ".." if kind == "window" else None if first else "///"
        ax.add_collection(PolyCollection(boxes, **_LOOK[kind], hatch=hatch))
    for bar in layers.bars:
        if bar.kind == "task":
            ax.text((bar.start_h + bar.end_h) / 2, rows[bar.uav], bar.task, ha="center",
                    va="center", fontsize="x-small", color="white", fontweight="bold",
                    clip_on=True)
    verdict = layers.evaluation
    if verdict.timelines:
        makespan = verdict.objectives["makespan_h"]
        ax.axvline(makespan, color="black", linestyle=":", linewidth=1)
        ax.annotate(f"makespan {makespan:.2f} h", (makespan, 0.45), ha="right", va="bottom",
                    fontsize="x-small")
    labels = [f"{u.id} ({u.type}, {plan.uavs[u.id].gcs})" if u.id in verdict.timelines
              else f"{u.id} ({u.type}, idle)" for u in instance.uavs]
    ax.set_yticks([-r for r in range(len(instance.uavs))], labels, fontsize="small")
    colours = uav_colours(instance)
    for tick, uav in zip(ax.get_yticklabels(), instance.uavs, strict=True):
        if uav.id in verdict.timelines:
            tick.set_color(colours[uav.id])
            tick.set_fontweight("bold")
    ax.set_ylim(-len(instance.uavs) + 0.4, 0.8)
    ax.set_xlim(0, max((b.end_h for b in layers.bars), default=1.0) * 1.02)
    ax.set_xlabel("time from the mission epoch (h)")
    ax.grid(True, axis="x", alpha=0.3)
    kinds = {k for k, _ in groups}
    handles = [Patch(**_LOOK[k], hatch=".." if k == "window" else None, label=_NAMES[k])
               for k in _NAMES if k in kinds]
    handles += [Patch(facecolor="white", edgecolor="grey", hatch="///", label=f"{p} profile")
                for p in sorted({b.profile for b in layers.bars if not b.first_profile})]
    ax.legend(handles=handles, fontsize="x-small", loc="upper left", ncols=len(handles),
              bbox_to_anchor=(0, -0.6 / max(len(instance.uavs), 1) - 0.12))
    return ax


_LOOK = {
    "leg": {"facecolor": LEG_COLOUR, "edgecolor": "white", "linewidth": 0.5},
    "return": {"facecolor": RETURN_COLOUR, "edgecolor": "white", "linewidth": 0.5},
    "loiter": {"facecolor": LOITER_COLOUR},
    "task": {"facecolor": TASK_COLOUR, "edgecolor": "darkgreen", "linewidth": 0.5},
    "window": {"facecolor": "none", "edgecolor": "black", "linestyle": "--",
               "linewidth": 0.8, "zorder": 0.5},
}
"""How each kind of bar looks (keyword arguments of a collection or a legend patch)."""
_NAMES = {"leg": "leg to a task", "task": "task", "return": "return", "loiter": "loiter (wait)",
          "window": "fixed window"}
