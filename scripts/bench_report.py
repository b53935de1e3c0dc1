"""Size, writing time and opening time in headless Chromium of the HTML report.

Usage: python scripts/bench_report.py INSTANCE.json FRONT.json [--plans N] [--repeat R]

Pads the front's plans to ``--plans`` (default 20) with regret-insertion plans for each
objective and then repeats them (the size and the drawing work depend on the number of
plans, not on their being distinct), writes the report, and opens it ``--repeat`` times
in Debian's chromium: seconds from navigation until the recommended plan is drawn.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from itertools import cycle, islice
from pathlib import Path

import mpp
from mpp.front import Front
from mpp.model import OBJECTIVES

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
READY = ("() => window.Bokeh && Bokeh.documents.length > 0 && "
         "Bokeh.documents[0].get_model_by_name('summary').text.length > 0")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("instance")
    parser.add_argument("front")
    parser.add_argument("--plans", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    instance = mpp.load(args.instance)
    front = mpp.load_front(args.front, instance)
    plans = list(front.plans)
    plans += [p for o in OBJECTIVES if (p := mpp.construct(instance, o)) is not None]
    plans = list(islice(cycle(plans), args.plans))
    points = [tuple(mpp.evaluate(instance, p).objectives[n] for n in front.objectives)
              for p in plans]
    padded = Front(instance.name, front.objectives, front.method, False, tuple(points),
                   tuple(plans))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "report.html"
        started = time.perf_counter()
        mpp.write_report(instance, padded, path)
        written = time.perf_counter() - started
        loads = _open(path, args.repeat)
        size = path.stat().st_size
    print(f"{instance.name}: {len(instance.tasks)} tasks, {len(instance.uavs)} UAVs, "
          f"{len(plans)} plans: {size / 1e6:.2f} MB, written in {written:.2f} s, opened in "
          f"{statistics.median(loads):.2f} s (median of {len(loads)}: "
          + ", ".join(f"{s:.2f}" for s in loads) + ")")


def _open(path: Path, repeat: int) -> list[float]:
    from playwright.sync_api import sync_playwright

    seconds = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=FLAGS)
        for _ in range(repeat):
            page = browser.new_page(viewport={"width": 1400, "height": 1500})
            started = time.perf_counter()
            page.goto(path.as_uri())
            page.wait_for_function(READY, timeout=60_000)
            seconds.append(time.perf_counter() - started)
            page.close()
        browser.close()
    return seconds


if __name__ == "__main__":
    main()
