"""The pictures: every instance's reference plan, a front against the exact one, and
the contracts of the plot functions (``ax=None``, one thing drawn, no pyplot)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mpp.errors import MppError
from mpp.geo import geodesic_nm
from mpp.io import load_front, load_instance, load_plan
from mpp.plotting import (
    coverage_circle,
    plot_front,
    plot_gantt,
    plot_map,
    plot_plan,
    save_figure,
)

INSTANCES = Path(__file__).resolve().parents[2] / "instances"
NAMES = sorted(p.stem for p in INSTANCES.glob("*.json"))
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def is_png(path: Path) -> bool:
    """Whether ``path`` is a non-empty PNG file."""
    return path.stat().st_size > 1000 and path.read_bytes()[:8] == PNG_MAGIC


@pytest.fixture(scope="module")
def four_d():
    """Instance 4d and its exact distance/makespan front."""
    instance = load_instance(INSTANCES / "4d.json")
    front = load_front(INSTANCES / "fronts" / "4d__distance_nm__makespan_h.json", instance)
    return instance, front


def ga_like(front):
    """A worse copy of ``front``: its best-distance point lost, the others 3-5% worse."""
    points = tuple((d * 1.03, m * 1.05) for d, m in front.points[1:])
    return dataclasses.replace(front, method="ga", exact=False, points=points,
                               plans=front.plans[1:])


@pytest.mark.parametrize("name", NAMES)
def test_plot_plan_of_every_reference_plan(name, tmp_path):
    """plot_plan writes a PNG of map and Gantt chart for each reference plan."""
    instance = load_instance(INSTANCES / f"{name}.json")
    plan = load_plan(INSTANCES / "plans" / f"{name}.json", instance)
    out = plot_plan(instance, plan, tmp_path / "sub" / f"{name}.png", dpi=50)
    assert is_png(out) and out == tmp_path / "sub" / f"{name}.png"
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".")]  # no temp left


def test_plot_front_against_exact(four_d, tmp_path):
    """A GA-like front against the exact one: both drawn, the gap shaded and reported."""
    _, exact = four_d
    ax = plot_front(ga_like(exact), exact)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    gap_label = next(lab for lab in labels if lab.startswith("hypervolume gap"))
    assert float(gap_label.split()[-1]) > 0
    assert len(ax.collections) == 1 and len(ax.collections[0].get_paths()) > 0
    assert ax.get_xlabel() == "distance (NM)" and ax.get_ylabel() == "makespan (h)"
    assert is_png(save_figure(ax.figure, tmp_path / "front.png", dpi=50))


def test_gap_region_matches_hypervolume_gap(four_d):
    """The shaded area, normalised, equals the hypervolume gap times HV(exact)."""
    from mpp.indicators import REFERENCE, hypervolume, normalise

    _, exact = four_d
    approx = ga_like(exact)
    ax = plot_front(approx, exact)
    ex = np.asarray(exact.points)
    scale = ex.max(axis=0) - ex.min(axis=0)
    area = sum(abs(np.ptp(v[:, 0]) * np.ptp(v[:, 1]))
               for v in (p.vertices for p in ax.collections[0].get_paths()))
    ref = [REFERENCE, REFERENCE]
    expected = (hypervolume(normalise(ex, ex), ref)
                - hypervolume(normalise(np.asarray(approx.points), ex), ref))
    assert area / scale.prod() == pytest.approx(expected, rel=1e-9)


def test_plot_front_alone_and_exact_itself(four_d):
    """A front alone draws no gap; the exact front against itself has gap 0."""
    _, exact = four_d
    assert not plot_front(exact).collections
    ax = plot_front(exact, exact)
    assert not ax.collections
    assert "hypervolume gap 0.0000" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_plot_front_needs_two_objectives():
    """Three objectives cannot be drawn on one plane: ValueError."""
    with pytest.raises(ValueError, match="two objectives"):
        plot_front([[1, 2, 3], [2, 1, 3]])


def test_functions_draw_on_given_axes(four_d):
    """With ax given, each plot function draws there and returns that axes."""
    from matplotlib.figure import Figure

    instance, exact = four_d
    plan = load_plan(INSTANCES / "plans" / "4d.json", instance)
    fig = Figure()
    axes = fig.subplots(1, 3)
    assert plot_map(instance, plan, ax=axes[0]) is axes[0]
    assert plot_gantt(instance, plan, ax=axes[1]) is axes[1]
    assert plot_front(exact, ax=axes[2]) is axes[2]
    assert len(fig.axes) == 3


def test_matplotlib_is_imported_lazily_and_without_pyplot():
    """Importing mpp.plotting loads no matplotlib; drawing loads it but never pyplot."""
    code = ("import sys, mpp.plotting as p; assert 'matplotlib' not in sys.modules; "
            "p.plot_front([[1, 2], [2, 1]]); assert 'matplotlib' in sys.modules; "
            "assert 'matplotlib.pyplot' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_map_routes_and_labels(four_d):
    """The map has one legend entry per flying UAV and lon/lat axis labels."""
    instance, _ = four_d
    plan = load_plan(INSTANCES / "plans" / "4d.json", instance)
    ax = plot_map(instance, plan)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    flying = [u for u, up in plan.uavs.items() if up.sequence]
    assert sum(lab.split()[0] in flying for lab in labels) == len(flying)
    assert "longitude" in ax.get_xlabel() and "latitude" in ax.get_ylabel()
    assert plot_map(instance).get_legend() is not None  # the mission alone


def test_gantt_has_a_row_per_uav(four_d):
    """The Gantt chart has one labelled row per UAV of the instance, idle ones too."""
    instance, _ = four_d
    plan = load_plan(INSTANCES / "plans" / "4d.json", instance)
    ax = plot_gantt(instance, plan)
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert [lab.split()[0] for lab in labels] == [u.id for u in instance.uavs]
    assert any("idle" in lab for lab in labels)


def test_coverage_circle_is_geodesic():
    """Every vertex of a coverage circle lies at the coverage radius from its GCS."""
    lons, lats = coverage_circle((2.739, 39.551), 110.0)
    assert len(lons) > 100
    for lon, lat in zip(lons, lats, strict=True):
        assert geodesic_nm((2.739, 39.551), (lon, lat)) == pytest.approx(110.0, rel=1e-9)


def test_save_figure_refuses_existing_without_force(four_d, tmp_path):
    """save_figure(force=False) leaves an existing file alone and raises MppError."""
    _, exact = four_d
    out = tmp_path / "front.png"
    out.write_bytes(b"old")
    with pytest.raises(MppError, match="exists already"):
        save_figure(plot_front(exact).figure, out, force=False)
    assert out.read_bytes() == b"old"


def test_plot_front_draws_the_proven_lower_bounds(four_d):
    """A front carrying a lower bound set gets its staircase, through every corner, and
    the certified gap in the legend."""
    front = dataclasses.replace(four_d[1], stats={"lower_bounds": [[1200.0, 3.5], [1300.0, 3.0]],
                                                  "gap": 0.125})
    ax = plot_front(front)
    (line,) = [ln for ln in ax.get_lines() if "lower bounds" in ln.get_label()]
    assert "12.50%" in line.get_label()
    xy = set(zip(line.get_xdata(), line.get_ydata(), strict=True))
    assert {(1200.0, 3.5), (1300.0, 3.0)} <= xy
