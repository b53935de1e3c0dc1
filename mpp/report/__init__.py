"""The planner's report: one self-contained HTML page for a front (Bokeh, inline).

The front (a scatter, or a scatter matrix for three or more objectives), the selected
plan's map and Gantt chart, and a sortable table of the plans; the recommended plan
(`mpp.recommend`, the front's knee) is selected when the page opens::

    import mpp
    mpp.write_report(instance, front, "out/5/report.html")
"""

from __future__ import annotations

import os
from pathlib import Path

from mpp.front import Front
from mpp.model import Instance
from mpp.output import atomic_file, check_file

__all__ = ["write_report"]


def write_report(instance: Instance, front: Front, path: str | os.PathLike, *,
                 force: bool = True) -> Path:
    """Write the report of ``front`` to ``path`` atomically; an existing file is refused
    unless ``force``. Raises `MppError` for an empty front, `PlanError` for a plan that
    cannot be timed, `OutputError` when the file cannot be written."""
    from mpp.report.data import report_data
    from mpp.report.page import report_html

    path = Path(path)
    check_file(path, force=force)  # before any work
    html = report_html(instance, front, report_data(instance, front))
    with atomic_file(path, force=force) as tmp:
        tmp.write_text(html, encoding="utf-8")
    return path
