"""Pictures of fronts and plans (matplotlib, imported only when a plot is drawn).

Every ``plot_*`` function takes ``ax=None`` and draws one thing, on a new Agg figure
when no axes are given, and returns the axes; `plot_plan` composes `plot_map` and
`plot_gantt` into one image written with `save_figure`::

    from mpp.plotting import plot_front, plot_plan
    plot_plan(instance, plan, "out/5.png")
    ax = plot_front(ga_front, exact=exact_front)
    save_figure(ax.figure, "out/5-front.png")
"""

from mpp.plotting.front import plot_front
from mpp.plotting.gantt import plot_gantt
from mpp.plotting.layers import coverage_circle
from mpp.plotting.mission_map import plot_map
from mpp.plotting.plan import plot_plan, save_figure

__all__ = ["coverage_circle", "plot_front", "plot_gantt", "plot_map", "plot_plan",
           "save_figure"]
