"""Geometry build time and `mpp validate` wall-clock time, per instance.

Usage: python scripts/bench_geometry.py [INSTANCE.json ...] [--repeat N]

Without arguments it measures the benchmark ladder (``instances/ladder/*.json``). Both
times are the median of ``--repeat`` runs; `mpp validate` runs in a fresh interpreter
(start-up, load, validation and geometry), with the same ``mpp`` this script imports.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import mpp
from mpp.geo import Geometry
from mpp.io import load_instance

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_ROOT = Path(mpp.__file__).resolve().parent.parent


def validate_s(path: Path) -> float:
    """Wall-clock seconds of one ``python -m mpp validate`` run."""
    began = time.perf_counter()
    subprocess.run([sys.executable, "-m", "mpp", "validate", str(path.resolve())],
                   cwd=PACKAGE_ROOT, check=True, capture_output=True)
    return time.perf_counter() - began


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("instances", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    paths = args.instances or sorted((ROOT / "instances" / "ladder").glob("*.json"))
    print("| instance | tasks x UAVs (GCSs, NFZs) | points | NFZ vertices "
          "| Geometry.build (s) | `mpp validate` (s) |")
    print("|---|---|---|---|---|---|")
    for path in paths:
        instance = load_instance(path)
        builds = []
        for _ in range(args.repeat):
            began = time.perf_counter()
            geo = Geometry.build(instance)
            builds.append(time.perf_counter() - began)
        validates = [validate_s(path) for _ in range(args.repeat)]
        corners = sum(len(z.polygon) for z in instance.nfzs)
        size = (f"{len(instance.tasks)} x {len(instance.uavs)} "
                f"({len(instance.gcss)}, {len(instance.nfzs)})")
        print(f"| {path.stem} | {size} | {len(geo.points)} | {corners} "
              f"| {statistics.median(builds):.3f} | {statistics.median(validates):.2f} |",
              flush=True)


if __name__ == "__main__":
    main()
