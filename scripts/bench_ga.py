"""Benchmark of the GA: seconds per generation at the paper's population by NSGA-II sort.

Run: ``python scripts/bench_ga.py [instance.json] [generations]``. Prints, per sort
(``standard``, ``log``, ``moocore``), the mean seconds of a generation and of its two
NSGA-II selections (parents, survival) on the paper's defaults, all six objectives.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import mpp
from mpp.ga import GAParams, algorithm, nsga2
from mpp.ga.selection import SORTS, sel_nsga2
from mpp.model import OBJECTIVES


def largest_instance() -> Path:
    """The instance of ``instances/`` with the most tasks times UAVs."""
    files = sorted(Path(__file__).parents[1].joinpath("instances").glob("*.json"))
    return max(files, key=lambda f: (lambda i: len(i.tasks) * len(i.uavs))(mpp.load(f)))


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else largest_instance()
    generations = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    instance = mpp.load(path)
    print(f"{path.name}: {len(instance.tasks)} tasks, {len(instance.uavs)} UAVs, "
          f"population 1000, {generations} generations, all six objectives")
    for nd in SORTS:
        spent = [0.0]

        def timed(individuals, k, sort, spent=spent):
            t = time.perf_counter()
            out = sel_nsga2(individuals, k, sort)
            spent[0] += time.perf_counter() - t
            return out

        algorithm.sel_nsga2 = timed
        params = GAParams(generations=generations, stop_generations=generations + 1, nd=nd)
        result = nsga2(instance, OBJECTIVES, seed=1, params=params)
        algorithm.sel_nsga2 = sel_nsga2
        secs = result.statistics.column("seconds")
        per_gen = (secs[-1] - secs[0]) / max(1, len(secs) - 1)
        print(f"  nd={nd:8s}: {per_gen:6.3f} s/generation, of which NSGA-II selection "
              f"{spent[0] / result.generations:6.3f} s; front {len(result.front)}, "
              f"evaluations {result.evaluations}")


if __name__ == "__main__":
    main()
