"""One measured run of the benchmark ladder, meant to run in its own process.

``python scripts/scale_runs.py METHOD MISSION.json [--time-limit 60] [--seed 1]`` with
METHOD one of ``setup`` (load, geometry, evaluator throughput on the reference plan),
``cp`` (CP-SAT on distance), ``ga`` (the MOGA-CSP seeded with regret insertion, as
``mpp solve --method ga``) or ``hybrid`` (`mpp.heuristic.lns_front`).

It prints JSON lines on stdout, flushed as they happen, so that a caller that kills it
at a hard timeout still has what it found: ``{"t": s, "best": nm}`` at each improvement
of the best distance (seconds since the solver was called), then one final record with
``"done": true``. The GA's and the hybrid's budgets count from the call, construction
included; CP-SAT's is `mpp.optimize`'s, which excludes construction and model building.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from mpp.cp.solve import Status, optimize
from mpp.evaluate import evaluate
from mpp.front import Front
from mpp.ga import GAParams, nsga2
from mpp.geo import Geometry
from mpp.heuristic import construct, lns_front
from mpp.io import load_instance, load_plan
from mpp.model import Instance

OBJECTIVES = ("distance_nm", "makespan_h")
METHODS = ("setup", "cp", "ga", "hybrid")
MEMORY_BYTES = 12 * 2**30
"""Address-space cap of a run, so a huge CP-SAT model fails alone instead of starving
the machine."""
EVAL_SECONDS = 2.0
"""How long the evaluator is timed on the reference plan."""


def emit(record: dict[str, Any]) -> None:
    """One JSON line on stdout, flushed."""
    print(json.dumps(record), flush=True)


class Tracker:
    """The best distance so far, emitted at each improvement with its time."""

    def __init__(self) -> None:
        self.began = time.perf_counter()
        self.best = math.inf
        self.first: float | None = None

    def elapsed(self) -> float:
        return time.perf_counter() - self.began

    def see(self, distance: float) -> None:
        if self.first is None:
            self.first = self.elapsed()
        if distance < self.best:
            self.best = distance
            emit({"t": round(self.elapsed(), 3), "best": distance})


def reference_path(mission: Path) -> Path:
    return mission.parent / "plans" / mission.name


def run_setup(mission: Path) -> dict[str, Any]:
    """Load (validation, which builds the geometry), a second geometry build alone, and
    plans/s of `evaluate` on the reference plan."""
    began = time.perf_counter()
    instance = load_instance(mission)
    load_s = time.perf_counter() - began
    began = time.perf_counter()
    Geometry.build(instance)
    geometry_s = time.perf_counter() - began
    plan = load_plan(reference_path(mission), instance)
    verdict = evaluate(instance, plan)
    n, began = 0, time.perf_counter()
    while n < 20 or time.perf_counter() - began < EVAL_SECONDS:
        evaluate(instance, plan)
        n += 1
    return {"load_s": load_s, "geometry_s": geometry_s,
            "validate_s": max(0.0, load_s - geometry_s),
            "evals_per_s": n / (time.perf_counter() - began), "feasible": verdict.feasible,
            "reference": [verdict.objectives[o] for o in OBJECTIVES]}


def run_cp(instance: Instance, time_limit: float, seed: int) -> dict[str, Any]:
    """`mpp.optimize` on distance as ``mpp optimize`` runs it (regret-insertion hint):
    its time limit is CP-SAT's, so construction and model building come on top."""
    track = Tracker()
    result = optimize(instance, "distance_nm", time_limit=time_limit,
                      on_solution=lambda _s, value: track.see(value))
    out: dict[str, Any] = {"status": result.status.value, "seconds": track.elapsed(),
                           "first_plan_s": track.first, "bound": result.bound}
    if result.plan is not None:
        track.see(result.value)  # evaluate's value, at most the resolution below CP's
        out["front"] = [[result.objectives[o] for o in OBJECTIVES]]
        out["valid"] = evaluate(instance, result.plan).feasible
    if result.status == Status.UNKNOWN:
        out["status"] = "no plan"
    return out


class _TrackedMap:
    """A ``map`` for `nsga2` that shows every feasible outcome to a `Tracker`, one by one
    (lazily, so each is timed when it is computed)."""

    def __init__(self, track: Tracker) -> None:
        self.track = track

    def __call__(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        for item in items:
            outcome = fn(item)
            if outcome.feasible:
                self.track.see(outcome.values[0])
            yield outcome


def run_ga(instance: Instance, time_limit: float, seed: int) -> dict[str, Any]:
    """The GA as ``mpp solve --method ga`` runs it: seeded with one regret-insertion plan
    per objective, the fast preset, the rest of the budget."""
    track = Tracker()
    seeds = [p for p in (construct(instance, o) for o in OBJECTIVES) if p is not None]
    result = nsga2(instance, OBJECTIVES, seed=seed, params=GAParams.fast(), initial=seeds,
                   time_limit=max(0.01, time_limit - track.elapsed()),
                   map_fn=_TrackedMap(track))
    return {**_front_record(instance, result.front, track),
            "generations": result.generations, "converged": result.converged}


def run_hybrid(instance: Instance, time_limit: float, seed: int) -> dict[str, Any]:
    """`lns_front` with its progress (about once a second) as the distance timeline."""
    track = Tracker()

    def progress(_steps: int, points: list[tuple[float, ...]]) -> None:
        if points:
            track.see(min(p[0] for p in points))

    front, stats = lns_front(instance, OBJECTIVES, time_limit=time_limit, seed=seed,
                             progress=progress)
    return {**_front_record(instance, front, track), "first_plan_s": stats.first_plan_seconds,
            "iterations": stats.iterations}


def _front_record(instance: Instance, front: Front, track: Tracker) -> dict[str, Any]:
    """Status, time, first plan, the front's points and whether every plan passes."""
    if len(front):
        track.see(min(p[0] for p in front.points))
    return {"status": "ok" if len(front) else "no plan", "seconds": track.elapsed(),
            "first_plan_s": track.first, "front": [list(p) for p in front.points],
            "valid": all(evaluate(instance, p).feasible for p in front.plans)}


RUNS = {"cp": run_cp, "ga": run_ga, "hybrid": run_hybrid}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("method", choices=METHODS)
    parser.add_argument("mission", type=Path)
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
    if args.method == "setup":
        record = run_setup(args.mission)
    else:
        instance = load_instance(args.mission)
        try:
            record = RUNS[args.method](instance, args.time_limit, args.seed)
        except MemoryError:
            record = {"status": "out of memory"}
    emit({**record, "done": True})


if __name__ == "__main__":
    sys.exit(main())
