"""Seconds to write each plan picture of a front (`mpp.plotting.plot_plan`).

Usage: python scripts/bench_pictures.py INSTANCE.json FRONT.json [--plans N]

Writes the first ``--plans`` plans (default all) into a temporary folder and prints the
seconds per picture and the file sizes. The front comes from
``mpp solve INSTANCE --time-limit 20 -o DIR`` (``DIR/front.json``).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from mpp.io import load_front, load_instance
from mpp.plotting import plot_plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("instance")
    parser.add_argument("front")
    parser.add_argument("--plans", type=int, default=None)
    args = parser.parse_args()
    instance = load_instance(args.instance)
    front = load_front(args.front, instance)
    plans = front.plans[:args.plans]
    seconds, sizes = [], []
    with tempfile.TemporaryDirectory() as folder:
        for k, plan in enumerate(plans, start=1):
            started = time.perf_counter()
            path = plot_plan(instance, plan, Path(folder) / f"plan-{k:02d}.png")
            seconds.append(time.perf_counter() - started)
            sizes.append(path.stat().st_size)
    print(f"{instance.name}: {len(plans)} pictures, median {statistics.median(seconds):.2f} s "
          f"(min {min(seconds):.2f}, max {max(seconds):.2f}), median size "
          f"{statistics.median(sizes) / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
