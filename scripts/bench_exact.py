"""How far CP-SAT proves the distance optimum of the ladder missions (issue 11).

Usage: python scripts/bench_exact.py [--sizes 12,18,25] [--seeds 1,2,3] [--time-limit 120]
                                     [--early 10] [--workers N]

For each mission, one `mpp.cp.solve.optimize(instance, "distance_nm", time_limit=T)` run
(hinted by the regret-insertion plan, as `mpp optimize`), printed as a markdown row:
status, value (evaluate's), proven bound, relative gap, the bound after ``--early``
seconds (the root LP's strength, from CP-SAT's bound callback), wall and CPU seconds of
the run and CP-SAT's deterministic time of the main solve.
"""

from __future__ import annotations

import argparse
import resource
import time
from pathlib import Path

from ortools.sat.python import cp_model

import mpp.cp.solve as cp_solve
from mpp.io import load_instance

ROOT = Path(__file__).resolve().parent.parent
LADDER = ROOT / "instances" / "ladder"


def _cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def bench(path: Path, time_limit: float, early: float, workers: int | None) -> str:
    """One mission's markdown row."""
    instance = load_instance(path)
    solvers: list[cp_model.CpSolver] = []
    bounds: list[tuple[float, float]] = []
    began = time.perf_counter()
    configure = cp_solve.configure

    def watched(solver: cp_model.CpSolver, *args, **kwargs) -> None:
        """`configure`, also remembering the solver and timing its bounds."""
        configure(solver, *args, **kwargs)
        solvers.append(solver)
        solver.best_bound_callback = lambda b: bounds.append((time.perf_counter() - began, b))

    cp_solve.configure = watched
    try:
        cpu = _cpu_seconds()
        result = cp_solve.optimize(instance, "distance_nm", time_limit=time_limit,
                                   workers=workers)
        cpu = _cpu_seconds() - cpu
    finally:
        cp_solve.configure = configure
    wall = time.perf_counter() - began
    unit = cp_solve.Solver(instance).mission.unit["distance_nm"]
    early_bound = max((b for t, b in bounds if t <= early), default=None)
    value, bound = result.value, result.bound
    gap = "" if value is None or bound is None else f"{(value - bound) / value:.1%}"

    def nm(x: float | None) -> str:
        return "none" if x is None else f"{x:.0f}"

    return (f"| {path.stem} | {result.status.value} | {nm(value)} | {nm(bound)} | {gap} | "
            f"{nm(None if early_bound is None else early_bound * unit)} | {wall:.1f} | "
            f"{cpu:.1f} | {solvers[-1].deterministic_time:.1f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    ints = lambda s: [int(x) for x in s.split(",")]  # noqa: E731
    parser.add_argument("--sizes", type=ints, default=[12, 18, 25])
    parser.add_argument("--seeds", type=ints, default=[1, 2, 3])
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--early", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args()
    print(f"| mission | status | distance NM | bound NM | gap | bound@{args.early:g}s NM "
          "| wall s | CPU s | det. time |")
    print("|---|---|---|---|---|---|---|---|---|")
    for size in args.sizes:
        for seed in args.seeds:
            row = bench(LADDER / f"t{size}_s{seed}.json", args.time_limit, args.early,
                        args.workers)
            print(row, flush=True)


if __name__ == "__main__":
    main()
