"""The report in a real headless Chromium: clicking a point of the front shows that
plan on the map and in the Gantt chart; a screenshot of each goes to ``out/``.

Runs wherever Debian's ``chromium`` is installed (``.ci/run`` installs it); skips with
the reason elsewhere, but never under CI (``CI`` set), where a missing browser fails.
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import pytest

import mpp
from mpp.front import Front
from mpp.io import load_front, load_instance, load_plan
from mpp.report import write_report

ROOT = Path(__file__).resolve().parents[2]
INSTANCES = ROOT / "instances"
OUT = ROOT / "out"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
READY = ("() => window.Bokeh && Bokeh.documents.length > 0 && "
         "Bokeh.documents[0].get_model_by_name('summary').text.length > 0")


@pytest.fixture(scope="module")
def browser():
    """One headless Chromium for the module (Debian's, through Playwright)."""
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed; .ci/run installs it")
        pytest.skip("no chromium on this machine (apt-get install chromium)")
    sync = pytest.importorskip("playwright.sync_api")
    with sync.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield chromium
        chromium.close()


def instance_5():
    """Instance 5 and its exact distance/makespan/fuel front (a scatter matrix)."""
    instance = load_instance(INSTANCES / "5.json")
    return instance, load_front(
        INSTANCES / "fronts" / "5__distance_nm__makespan_h__fuel_kg.json", instance)


def mission_100():
    """The generated 100-task, 30-UAV ladder mission with a front made by hand: its
    reference plan and regret-insertion plans for several objectives (different fleets,
    so that a click visibly changes the map)."""
    instance = load_instance(INSTANCES / "ladder" / "t100_s1.json")
    plans = [load_plan(INSTANCES / "ladder" / "plans" / "t100_s1.json", instance)]
    plans += [p for o in ("distance_nm", "makespan_h", "cost", "fuel_kg")
              if (p := mpp.construct(instance, o)) is not None]
    points = []
    for plan in plans:
        o = mpp.evaluate(instance, plan).objectives
        points.append((o["distance_nm"], o["makespan_h"]))
    return instance, Front(instance.name, ("distance_nm", "makespan_h"), "lns", False,
                           tuple(points), tuple(plans))


def shown(page, name: str) -> dict:
    """The columns a source of the page holds now."""
    return page.evaluate(
        f"() => {{ const d = Bokeh.documents[0].get_model_by_name('{name}').data; "
        "const out = {}; for (const k of Object.keys(d)) { if (k !== 'xs' && k !== 'ys') "
        "out[k] = Array.from(d[k]) } return out }")


def summary(page) -> str:
    """The text of the selected plan's summary line."""
    return page.evaluate("() => Bokeh.documents[0].get_model_by_name('summary').text")


def click_point(page, x: float, y: float, figure: str) -> None:
    """Click the point (x, y) of the named figure, where BokehJS draws it."""
    where = page.evaluate(
        f"() => {{ const fig = Bokeh.documents[0].get_model_by_name('{figure}'); "
        "const view = Bokeh.index.find_one(fig); const box = view.el.getBoundingClientRect(); "
        f"return [box.left + view.frame.x_scale.compute({x}), "
        f"box.top + view.frame.y_scale.compute({y})] }}")
    page.mouse.click(*where)


@pytest.mark.parametrize("make", [instance_5, mission_100], ids=["5", "t100_s1"])
def test_clicking_a_point_shows_its_plan(browser, make, tmp_path):
    """The recommended plan is shown when the page opens; clicking another plan's point
    of the front shows that plan: one route per flying UAV on the map, its task ids in
    the Gantt chart, its number in the summary. No script error; nothing fetched but
    the file itself."""
    instance, front = make()
    path = write_report(instance, front, tmp_path / "report.html")
    page = browser.new_page(viewport={"width": 1400, "height": 1500})
    errors: list[str] = []
    fetched: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: fetched.append(r.url))
    started = time.perf_counter()
    page.goto(path.as_uri())
    page.wait_for_function(READY, timeout=30_000)
    print(f"{instance.name}: {path.stat().st_size / 1e6:.2f} MB, ready in "
          f"{time.perf_counter() - started:.2f} s")
    first = mpp.recommend(front)
    assert f"plan {first + 1:02d}" in summary(page)
    target = max(range(len(front)), key=lambda k: (
        len(_flying(front.plans[k]) ^ _flying(front.plans[first])), -k))
    assert target != first
    x, y = front.objectives[0], front.objectives[1]
    click_point(page, *front.points[target][:2], figure=f"front-{x}-{y}")
    page.wait_for_function(
        "() => Bokeh.documents[0].get_model_by_name('plans').selected.indices[0] === "
        f"{target}", timeout=10_000)
    routes, bars = shown(page, "routes"), shown(page, "bars")
    flying = _flying(front.plans[target])
    assert sorted(u for u, part in zip(routes["uav"], routes["part"], strict=True)
                  if part == "route") == sorted(flying)
    assert {t for t in bars["label"] if t} == {
        t for u in flying for t in front.plans[target].uavs[u].sequence}
    assert f"plan {target + 1:02d}" in summary(page)
    assert not errors
    assert all(url.startswith(("file:", "data:", "blob:")) for url in fetched), fetched
    OUT.mkdir(exist_ok=True)
    page.screenshot(path=OUT / f"report-{instance.name}.png", full_page=True)
    page.close()


def _flying(plan) -> set[str]:
    return {u for u, up in plan.uavs.items() if up.sequence}
