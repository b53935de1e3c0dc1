"""The report page: Bokeh figures and widgets on the report's columns, with BokehJS and
the glue script (`select.js`) inline, so the one HTML file works offline.

Selecting a plan (a point of the front, or a row of the table: they share one source)
runs the glue, which copies the plan's rows into the shown sources of the map and the
Gantt chart. The recommended plan is selected when the page opens.
"""

from __future__ import annotations

import math
import re
from importlib.resources import files
from itertools import combinations

from mpp.front import Front
from mpp.model import OBJECTIVES, Instance
from mpp.plotting._style import (
    APPROX_COLOUR,
    COVERAGE_COLOUR,
    NFZ_COLOUR,
    TASK_COLOUR,
    objective_label,
)
from mpp.report.data import ReportData

MAP_WIDTH = 640
"""Width of the map's frame in pixels; the height follows the mission's aspect."""
FRONT_SIZE = 380
"""Side of the front's scatter (two objectives), split among the scatter matrix's."""


def report_html(instance: Instance, front: Front, data: ReportData) -> str:
    """The standalone HTML page of ``front`` built from ``data`` (`report_data`)."""
    from bokeh.document import Document
    from bokeh.embed import file_html
    from bokeh.layouts import column, row
    from bokeh.models import ColumnDataSource, CustomJS, Div, Span
    from bokeh.resources import INLINE

    plans = ColumnDataSource(data.plans, name="plans")
    plans.selected.indices = [data.recommendation.index]
    pairs, shown = [], {}
    for name in ("routes", "bars", "windows", "tasks"):
        columns = getattr(data, name)
        if columns:
            shown[name] = ColumnDataSource({k: [] for k in columns}, name=name)
            pairs.append([ColumnDataSource(columns, name=f"all-{name}"), shown[name]])
    span = Span(location=0, dimension="height", line_dash="dotted", line_color="black",
                name="makespan")
    summary = Div(text="", name="summary", styles={"font-size": "14px"})
    title = Div(text=_heading(instance, front, data), styles={"font-size": "14px"})
    select = CustomJS(args={"plans": plans, "pairs": pairs, "span": span, "summary": summary},
                      code=files("mpp.report").joinpath("select.js").read_text("utf-8"))
    plans.selected.js_on_change("indices", select)

    page = column(title, row(_front(front, plans, data), _map(data, shown)), summary,
                  _gantt(instance, data, shown, span), _table(plans, front))
    document = Document()
    document.add_root(page)
    document.js_on_event("document_ready", select)  # show the recommended plan
    return _canonical(file_html(document, INLINE, title=f"mpp report: {instance.name}"))


_IDS = re.compile(r"\bp\d+\b|[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")


def _canonical(html: str) -> str:
    """The page with Bokeh's ids (a process-wide counter, random UUIDs) renumbered in
    order of appearance in the body (BokehJS itself is in the head, untouched), so the
    same front gives the same bytes, as the rest of `mpp solve`'s folder does."""
    head, sep, body = html.partition("</head>")
    ids: dict[str, str] = {}
    return head + sep + _IDS.sub(lambda m: ids.setdefault(m.group(0), f"p{len(ids) + 1}"),
                                 body)


def _heading(instance: Instance, front: Front, data: ReportData) -> str:
    kind = "exact (proven)" if front.exact else "heuristic (not proven)"
    if "lower_bounds" in front.stats:  # an exact run's certificate (docs/exact.md)
        gap = front.stats.get("gap")
        kind += "; certified gap " + ("unbounded" if gap is None else f"{gap:.2%}") + \
            " (every plan of the mission is within it, in every objective, of a plan here)"
    k = data.recommendation.index
    return (f"<h2>mpp report: {instance.name}</h2><p>{len(front)} Pareto plans on "
            f"{', '.join(front.objectives)}; method {front.method}, {kind}. "
            f"{len(instance.tasks)} tasks, {len(instance.uavs)} UAVs, "
            f"{len(instance.gcss)} GCSs, {len(instance.nfzs)} NFZs.</p>"
            f"<p><b>Recommended: plan {k + 1:02d}</b> ({data.recommendation.reason}). "
            "Click a point of the front or a row of the table to show its plan.</p>")


def _front(front: Front, plans, data: ReportData):
    """The front: a scatter (two objectives) or a scatter matrix (three or more)."""
    from bokeh.layouts import gridplot
    from bokeh.models import ColumnDataSource, HoverTool, TapTool
    from bokeh.plotting import figure

    names = front.objectives
    tips = [("plan", "@label"), *((objective_label(n), f"@{{{n}}}{{0.000}}")
                                  for n in OBJECTIVES), ("found by", "@provenance")]
    k = data.recommendation.index
    star = ColumnDataSource({n: [data.plans[n][k]] for n in names})
    pairs = [(names[0], names[1])] if len(names) == 2 else list(combinations(names, 2))
    side = FRONT_SIZE if len(names) == 2 else max(150, FRONT_SIZE * 2 // (len(names) - 1))
    figures = {}
    for n, (x, y) in enumerate(pairs):
        legend = {} if n else {"legend_label": "recommended"}
        fig = figure(width=side, height=side, tools="pan,wheel_zoom,reset",
                     x_axis_label=objective_label(x), y_axis_label=objective_label(y),
                     name=f"front-{x}-{y}")
        fig.scatter(x, y, source=star, marker="star", size=26, fill_color="gold",
                    line_color="black", **legend)
        dots = fig.scatter(x, y, source=plans, size=10, color=APPROX_COLOUR,
                           selection_color="crimson", nonselection_alpha=0.5,
                           **({} if n else {"legend_label": "plans (selected: red)"}))
        fig.add_tools(HoverTool(renderers=[dots], tooltips=tips),
                      TapTool(renderers=[dots]))
        if not n:
            fig.legend.location = "top_right"
            fig.legend.label_text_font_size = "8pt"
        figures[x, y] = fig
    if len(names) == 2:
        return figures[pairs[0]]
    grid = [[figures.get((x, y)) for x in names[:-1]] for y in names[1:]]
    return gridplot(grid, toolbar_location="right")


def _map(data: ReportData, shown: dict):
    """The mission map: NFZs, coverage outlines, task shapes and markers, bases, GCSs,
    and the shown plan's routes (returns dashed)."""
    from bokeh.models import ColumnDataSource, HoverTool, Range1d
    from bokeh.plotting import figure

    lon0, lat0, lon1, lat1 = data.extent
    pad = max(0.05 * max(lon1 - lon0, lat1 - lat0), 0.1)
    lon0, lat0, lon1, lat1 = lon0 - pad, lat0 - pad, lon1 + pad, lat1 + pad
    squeeze = math.cos(math.radians((lat0 + lat1) / 2))  # degrees of lon per degree of lat
    height = round(MAP_WIDTH * (lat1 - lat0) / ((lon1 - lon0) * squeeze))
    if height > 1.3 * MAP_WIDTH:  # tall mission: widen the longitudes shown instead
        height = round(1.3 * MAP_WIDTH)
        grow = (lat1 - lat0) * MAP_WIDTH / (height * squeeze) - (lon1 - lon0)
        lon0, lon1 = lon0 - grow / 2, lon1 + grow / 2
    elif height < 0.5 * MAP_WIDTH:
        height = round(0.5 * MAP_WIDTH)
        grow = height * (lon1 - lon0) * squeeze / MAP_WIDTH - (lat1 - lat0)
        lat0, lat1 = lat0 - grow / 2, lat1 + grow / 2
    fig = figure(frame_width=MAP_WIDTH, frame_height=height, name="map", match_aspect=True,
                 x_range=Range1d(lon0, lon1), y_range=Range1d(lat0, lat1),
                 tools="pan,wheel_zoom,reset,save", active_scroll="wheel_zoom",
                 x_axis_label="longitude (deg E)", y_axis_label="latitude (deg N)")
    m = {k: ColumnDataSource(v) for k, v in data.mission.items() if v}
    hovers = []
    if "coverage" in m:
        fig.multi_line("xs", "ys", source=m["coverage"], color=COVERAGE_COLOUR, line_width=1,
                       legend_label="GCS coverage")
    if "nfzs" in m:
        r = fig.patches("xs", "ys", source=m["nfzs"], fill_color=NFZ_COLOUR,
                        fill_alpha=0.35, line_color=NFZ_COLOUR, legend_label="no-fly zone")
        hovers.append(HoverTool(renderers=[r], tooltips=[("NFZ", "@id")]))
    if "polygons" in m:
        fig.patches("xs", "ys", source=m["polygons"], fill_color=TASK_COLOUR,
                    fill_alpha=0.25, line_color=TASK_COLOUR)
    if "lines" in m:
        fig.multi_line("xs", "ys", source=m["lines"], color=TASK_COLOUR, line_width=4,
                       line_alpha=0.6)
    if "routes" in shown:
        r = fig.multi_line("xs", "ys", source=shown["routes"], line_color="colour",
                           line_dash="dash", line_width=2,
                           legend_label="route (return dashed)")
        hovers.append(HoverTool(renderers=[r], line_policy="interp", tooltips=[
            ("UAV", "@uav (@type) via @gcs"), ("", "@part"), ("tasks", "@sequence")]))
    if "tasks" in shown:
        r = fig.scatter("x", "y", source=shown["tasks"], size=8, color=TASK_COLOUR,
                      legend_label="task")
        fig.text("x", "y", text="id", source=shown["tasks"], x_offset=5, y_offset=-3,
                 text_font_size="8pt", text_color="darkgreen")
        hovers.append(HoverTool(renderers=[r], tooltips=[
            ("task", "@id (@kind)"), ("", "@timing"), ("UAVs", "@uavs"),
            ("start", "@start{0.000} h")]))
    r = fig.scatter("x", "y", source=m["bases"], marker="square", size=10,
                    fill_color="white", line_color="black", legend_label="base")
    hovers.append(HoverTool(renderers=[r], tooltips=[("base of", "@uavs")]))
    if "gcss" in m:
        r = fig.scatter("x", "y", source=m["gcss"], marker="triangle", size=12,
                        color="black", legend_label="GCS")
        hovers.append(HoverTool(renderers=[r], tooltips=[
            ("GCS", "@id"), ("coverage", "@coverage NM"), ("UAVs at most", "@max_uavs"),
            ("types", "@types")]))
    fig.add_tools(*hovers)
    fig.legend.label_text_font_size = "8pt"
    fig.legend.click_policy = "hide"
    fig.add_layout(fig.legend[0], "right")  # outside the map
    return fig


def _gantt(instance: Instance, data: ReportData, shown: dict, span):
    """The Gantt chart: one row per UAV; the shown plan's bars, task labels and window
    frames, and the makespan line."""
    from bokeh.models import FactorRange, HoverTool
    from bokeh.plotting import figure

    rows = [u.id for u in reversed(instance.uavs)]
    end = max(max(data.bars.get("right", [1.0])), max(data.windows.get("right", [0.0])))
    fig = figure(width=MAP_WIDTH + FRONT_SIZE + 100, height=80 + 18 * len(rows),
                 y_range=FactorRange(*rows), x_range=(0, end * 1.02), name="gantt",
                 tools="xpan,xwheel_zoom,reset", x_axis_label="time from the mission epoch (h)")
    if "bars" in shown:
        r = fig.hbar(y="uav", left="left", right="right", height=0.6, source=shown["bars"],
                     fill_color="colour", line_color="white", hatch_pattern="hatch",
                     hatch_color="white")
        fig.text("mid", "uav", text="label", source=shown["bars"], text_align="center",
                 text_baseline="middle", text_font_size="7pt", text_color="white")
        fig.add_tools(HoverTool(renderers=[r], tooltips=[
            ("UAV", "@uav"), ("", "@what"), ("from", "@left{0.000} h"),
            ("to", "@right{0.000} h")]))
    if "windows" in shown:
        fig.hbar(y="uav", left="left", right="right", height=0.85, source=shown["windows"],
                 fill_alpha=0, line_color="black", line_dash="dashed", level="underlay")
    fig.add_layout(span)
    fig.ygrid.grid_line_color = None
    return fig


def _table(plans, front: Front):
    """The sortable table of the plans; selecting a row selects the plan."""
    from bokeh.models import DataTable, NumberFormatter, TableColumn

    number = NumberFormatter(format="0.00")
    columns = [TableColumn(field="label", title="plan", width=40),
               TableColumn(field="mark", title="rec.", width=30)]
    columns += [TableColumn(field=n, title=objective_label(n), formatter=number)
                for n in OBJECTIVES]
    columns += [TableColumn(field="uavs_used", title="UAVs used", width=260),
                TableColumn(field="provenance", title="found by", width=80)]
    return DataTable(source=plans, columns=columns, sortable=True, selectable=True,
                     index_position=None, width=MAP_WIDTH + FRONT_SIZE + 100,
                     height=min(60 + 26 * len(front), 560), name="table")
