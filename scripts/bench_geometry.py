"""Geometry build, instance loading and `mpp validate` wall-clock times, per instance.

Usage: python scripts/bench_geometry.py [INSTANCE.json ...] [--repeat N]

Without arguments it measures the benchmark ladder (``instances/ladder/*.json``). Times
are medians of ``--repeat`` runs, wall clock and (in brackets) CPU: `Geometry.build`
alone; `load_instance` (read, validate, which builds the geometry); `mpp validate` in a
fresh interpreter (start-up and imports too), run with the same ``mpp`` this script
imports.
"""

from __future__ import annotations

import argparse
import re
import resource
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


def seconds(run: Callable[[Any], object], arg: Any, repeat: int) -> str:
    """``"wall (CPU)"``: median seconds of ``repeat`` calls of ``run(arg)``, the CPU time
    including child processes' (the machine is shared: CPU time is the steadier one)."""
    walls, cpus = [], []
    for _ in range(repeat):
        began, cpu = time.perf_counter(), _cpu()
        run(arg)
        walls.append(time.perf_counter() - began)
        cpus.append(_cpu() - cpu)
    return f"{statistics.median(walls):.3f} ({statistics.median(cpus):.3f})"


def _cpu() -> float:
    """CPU seconds of this process and its finished children."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def validate(path: Path) -> None:
    """One ``python -m mpp validate`` run in a fresh interpreter."""
    subprocess.run([sys.executable, "-m", "mpp", "validate", str(path.resolve())],
                   cwd=PACKAGE_ROOT, check=True, capture_output=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("instances", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    paths = args.instances or sorted((ROOT / "instances" / "ladder").glob("*.json"),
                                     key=lambda p: [int(x) for x in re.findall(r"\d+", p.stem)])
    print("| instance | tasks x UAVs (GCSs, NFZs) | points | NFZ vertices "
          "| Geometry.build, s (CPU) | load_instance, s (CPU) | `mpp validate`, s (CPU) |")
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
              f"| {build} | {load} | {run} |", flush=True)


if __name__ == "__main__":
    main()
