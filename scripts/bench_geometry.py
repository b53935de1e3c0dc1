"""Geometry build, instance loading and `mpp validate` wall-clock times, per instance.

Usage: python scripts/bench_geometry.py [INSTANCE.json ...] [--repeat N]

Without arguments it measures the benchmark ladder (``instances/ladder/*.json``). Times
are medians of ``--repeat`` runs: `Geometry.build` alone; `load_instance` (read, validate,
which builds the geometry); `mpp validate` in a fresh interpreter (start-up and imports
too), run with the same ``mpp`` this script imports.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mpp
from mpp.geo import Geometry
from mpp.io import load_instance

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_ROOT = Path(mpp.__file__).resolve().parent.parent


def seconds(run: Callable[[Any], object], arg: Any, repeat: int) -> float:
    """The median wall-clock seconds of ``repeat`` calls of ``run(arg)``."""
    times = []
    for _ in range(repeat):
        began = time.perf_counter()
        run(arg)
        times.append(time.perf_counter() - began)
    return statistics.median(times)


def validate(path: Path) -> None:
    """One ``python -m mpp validate`` run in a fresh interpreter."""
    subprocess.run([sys.executable, "-m", "mpp", "validate", str(path.resolve())],
                   cwd=PACKAGE_ROOT, check=True, capture_output=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("instances", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    paths = args.instances or sorted((ROOT / "instances" / "ladder").glob("*.json"))
    print("| instance | tasks x UAVs (GCSs, NFZs) | points | NFZ vertices "
          "| Geometry.build (s) | load_instance (s) | `mpp validate` (s) |")
    print("|---|---|---|---|---|---|---|")
    for path in paths:
        instance = load_instance(path)
        build = seconds(Geometry.build, instance, args.repeat)
        load = seconds(load_instance, path, args.repeat)
        run = seconds(validate, path, args.repeat)
        corners = sum(len(z.polygon) for z in instance.nfzs)
        size = (f"{len(instance.tasks)} x {len(instance.uavs)} "
                f"({len(instance.gcss)}, {len(instance.nfzs)})")
        print(f"| {path.stem} | {size} | {len(instance.geometry.points)} | {corners} "
              f"| {build:.3f} | {load:.3f} | {run:.2f} |", flush=True)


if __name__ == "__main__":
    main()
