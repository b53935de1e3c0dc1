"""One run of the campaign grid: a method on a mission with a seed, as plain data.

`run_job` is what a worker executes: a dict in (the mission's JSON object, objectives,
method, seed, budgets), a dict out (the run's points and counters). Every plan of the
run's front is checked with `evaluate` on the worker (feasible, and its point is what
`evaluate` computes) before its point is returned. The budgets count steps, never
seconds, except the CP-SAT repair's time limit, so a seed gives the same run anywhere.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, fields

from mpp.distributed import rebuild
from mpp.errors import MppError
from mpp.evaluate import evaluate
from mpp.front import Front
from mpp.model import Instance

METHODS = ("ga", "ga-repair", "hybrid")
"""``ga``: `mpp.ga.nsga2`; ``ga-repair``: the same with the CP-SAT completion oracle;
``hybrid``: `mpp.heuristic.lns_front` for a number of steps."""
TARGET = 1e-3
"""A run *reaches* the reference front when its gap is at most this."""

Point = tuple[float, ...]


@dataclass(frozen=True, slots=True)
class Run:
    """One run against the reference front of its mission."""

    mission: str
    method: str
    seed: int
    points: tuple[Point, ...]
    """The run's front."""
    steps: int
    """GA generations run (to the stopping rule or the cap); hybrid search steps."""
    evaluations: int
    """Plans decoded and judged (GA; cache hits excluded); the hybrid's steps."""
    reach_generation: float
    """First GA generation whose front had gap <= TARGET to a proven front (NaN: never,
    not a GA run, or the reference is not proven)."""
    reach_evaluations: float
    """Evaluations up to and including that generation (NaN likewise)."""
    seconds: float
    cpu_seconds: float
    """CPU time of the worker process during the run."""
    repair_calls: int = 0
    """Calls of the completion oracle (0 without repair)."""
    repair_hits: int = 0
    """Of them, answered from its cache."""
    repair_solves: int = 0
    """CP-SAT solves it ran."""
    repair_timeouts: int = 0
    """Solves stopped by the time limit."""
    repair_seconds: float = 0.0
    """Seconds spent in those solves."""
    gap: float = math.nan
    """Hypervolume gap to the reference front (set once the reference is known)."""

    @property
    def front_size(self) -> int:
        return len(self.points)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> Run:
        values = {f.name: data[f.name] for f in fields(cls)}
        values["points"] = tuple(tuple(map(float, p)) for p in values["points"])
        return cls(**values)


def job(mission: dict, label: str, objectives: tuple[str, ...], method: str, seed: int, *,
        ga_params: dict, iterations: int, repair_time_limit: float | None,
        exact: list[list[float]] | None) -> dict:
    """The plain-data payload of one run (`run_job`'s argument)."""
    if method not in METHODS:
        raise MppError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    return {"mission": mission, "label": label, "objectives": list(objectives),
            "method": method, "seed": seed, "ga_params": ga_params, "iterations": iterations,
            "repair_time_limit": repair_time_limit, "exact": exact}


def run_job(payload: dict) -> dict:
    """Run one payload of `job` on this worker; the `Run` as a dict (gap not yet set)."""
    instance = rebuild(payload["mission"])
    objectives = tuple(payload["objectives"])
    began, cpu = time.perf_counter(), time.process_time()
    if payload["method"] == "hybrid":
        front, counts = _hybrid(instance, objectives, payload)
    else:
        front, counts = _ga(instance, objectives, payload)
    check_front(instance, front)
    return Run(payload["label"], payload["method"], payload["seed"], front.points,
               seconds=time.perf_counter() - began, cpu_seconds=time.process_time() - cpu,
               **counts).to_dict()


def _ga(instance: Instance, objectives: tuple[str, ...], payload: dict) -> tuple[Front, dict]:
    from mpp.ga import GAParams, nsga2

    oracle = None
    if payload["method"] == "ga-repair":
        from mpp.cp.complete import repair_oracle

        oracle = repair_oracle(instance, objectives[0],
                               time_limit=payload["repair_time_limit"])
    result = nsga2(instance, objectives, seed=payload["seed"],
                   params=GAParams(**payload["ga_params"]), repair=oracle,
                   exact=payload["exact"])
    counts: dict = {"steps": result.generations, "evaluations": result.evaluations,
                    "reach_generation": math.nan, "reach_evaluations": math.nan}
    if payload["exact"] is not None:
        gaps = result.statistics.column("hv_gap")
        evals = result.statistics.column("evaluations")
        reach = next((g for g, gap in enumerate(gaps) if gap <= TARGET), None)
        if reach is not None:
            counts.update(reach_generation=reach,
                          reach_evaluations=float(sum(evals[: reach + 1])))
    if oracle is not None:
        c = oracle.completer  # type: ignore[attr-defined]
        counts.update(repair_calls=c.calls, repair_hits=c.hits, repair_solves=c.solves,
                      repair_timeouts=c.timeouts, repair_seconds=c.solve_seconds)
    return result.front, counts


def _hybrid(instance: Instance, objectives: tuple[str, ...], payload: dict
            ) -> tuple[Front, dict]:
    from mpp.heuristic import lns_front

    front, stats = lns_front(instance, objectives, time_limit=math.inf, seed=payload["seed"],
                             iterations=payload["iterations"])
    return front, {"steps": stats.iterations, "evaluations": stats.iterations,
                   "reach_generation": math.nan, "reach_evaluations": math.nan}


def check_front(instance: Instance, front: Front) -> None:
    """Every plan is feasible and its point is what `evaluate` computes."""
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        if not verdict.feasible:
            raise AssertionError(f"{instance.name}: infeasible plan: {verdict.violations}")
        values = tuple(float(verdict.objectives[n]) for n in front.objectives)
        if any(not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
               for a, b in zip(point, values, strict=True)):
            raise AssertionError(f"{instance.name}: point {point} but evaluate gives {values}")
