"""`plot_gantt`: each UAV's timeline as a row of bars (legs, waits, tasks, return)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mpp.export.route import timed_evaluation
from mpp.model import Instance, Plan
from mpp.plotting._style import (
    LEG_COLOUR,
    LOITER_COLOUR,
    RETURN_COLOUR,
    TASK_COLOUR,
    new_axes,
    uav_colours,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

BAR = 0.5
"""Height of a bar (rows are 1 apart)."""


def plot_gantt(instance: Instance, plan: Plan, ax: Axes | None = None) -> Axes:
    """Draw one row per UAV of the instance (idle ones say so): the legs to its tasks
    (hatched when flown at the ``fast`` profile, or any profile but the first), the
    loiter before each task, the tasks (labelled), and the return; a fixed window is
    outlined with a dashed, hatched frame; a dotted line marks the makespan. The row
    labels of flying UAVs have their colours on `plot_map`.

    Raises
    ------
    PlanError
        If the plan cannot be timed.
    """
    from matplotlib.patches import Patch, Rectangle

    ax = new_axes(ax, (9.0, 1.0 + 0.6 * len(instance.uavs)))
    verdict = timed_evaluation(instance, plan)
    labels = []
    hatched_profiles: set[str] = set()
    drawn: set[str] = set()
    for row, uav in enumerate(instance.uavs):
        y = -row
        timeline = verdict.timelines.get(uav.id)
        if timeline is None:
            labels.append(f"{uav.id} ({uav.type}, idle)")
            continue
        labels.append(f"{uav.id} ({uav.type}, {plan.uavs[uav.id].gcs})")
        first_profile = next(iter(uav.profiles))
        for leg in timeline.legs:
            hatch = None if leg.profile == first_profile else "///"
            if hatch:
                hatched_profiles.add(leg.profile)
            colour = RETURN_COLOUR if leg.task is None else LEG_COLOUR
            ax.broken_barh([(leg.depart_h, leg.arrive_h - leg.depart_h)], (y - BAR / 2, BAR),
                           facecolors=colour, edgecolor="white", hatch=hatch, linewidth=0.5)
        for visit in timeline.visits:
            if visit.loiter_h > 0:
                drawn.add("loiter")
                ax.broken_barh([(visit.start_h - visit.loiter_h, visit.loiter_h)],
                               (y - BAR / 2, BAR), facecolors=LOITER_COLOUR)
            ax.broken_barh([(visit.start_h, visit.end_h - visit.start_h)], (y - BAR / 2, BAR),
                           facecolors=TASK_COLOUR, edgecolor="darkgreen", linewidth=0.5)
            ax.annotate(visit.task, ((visit.start_h + visit.end_h) / 2, y), ha="center",
                        va="center", fontsize="x-small", color="white", fontweight="bold")
            task = instance.task(visit.task)
            if task.fixed:
                drawn.add("fixed")
                ax.add_patch(Rectangle((task.window[0], y - 0.4), task.duration_h, 0.8,
                                       fill=False, edgecolor="black", linestyle="--",
                                       hatch="..", linewidth=0.8, zorder=0.5))
    if verdict.timelines:
        makespan = verdict.objectives["makespan_h"]
        ax.axvline(makespan, color="black", linestyle=":", linewidth=1)
        ax.annotate(f"makespan {makespan:.2f} h", (makespan, 0.45), ha="right", va="bottom",
                    fontsize="x-small")
    ax.set_yticks([-r for r in range(len(instance.uavs))], labels)
    colours = uav_colours(instance)
    for tick, uav in zip(ax.get_yticklabels(), instance.uavs, strict=True):
        if uav.id in verdict.timelines:
            tick.set_color(colours[uav.id])
            tick.set_fontweight("bold")
    ax.set_ylim(-len(instance.uavs) + 0.4, 0.8)
    ax.set_xlim(left=0)
    ax.set_xlabel("time from the mission epoch (h)")
    ax.grid(True, axis="x", alpha=0.3)
    handles = [Patch(facecolor=LEG_COLOUR, label="leg to a task"),
               Patch(facecolor=TASK_COLOUR, label="task"),
               Patch(facecolor=RETURN_COLOUR, label="return")]
    if "loiter" in drawn:
        handles.append(Patch(facecolor=LOITER_COLOUR, label="loiter (wait)"))
    if "fixed" in drawn:
        handles.append(Patch(fill=False, edgecolor="black", linestyle="--", hatch="..",
                             label="fixed window"))
    handles += [Patch(facecolor="white", edgecolor="grey", hatch="///",
                      label=f"{p} profile") for p in sorted(hatched_profiles)]
    ax.legend(handles=handles, fontsize="x-small", loc="upper left", ncols=3,
              bbox_to_anchor=(0, -0.18))
    return ax
