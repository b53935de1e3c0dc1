"""The paper's two-phase fitness, and maps that run it serially or in worker processes.

Phase one is feasibility: a chromosome is decoded (`mpp.ga.decode`) and its plan judged by
`mpp.evaluate`; an infeasible plan gets the penalty ``penalty + number of violations`` in
every objective, so every infeasible individual ranks below every feasible one and fewer
violations rank better. Phase two, for a feasible plan, is `evaluate`'s objectives in the
chosen order. The GA never computes an objective itself.

**Repair hook.** ``repair(instance, plan) -> Plan | None`` is called on each infeasible
decoded plan (the CP-SAT completion oracle of `mpp.cp` fits: it keeps the plan's task
assignment and order and completes the rest). If it returns a plan that `evaluate` finds
feasible, that plan is the individual's, with its objectives, and its encoding is written
back into the individual (Lamarckian repair) when it fits the gene space. ``None`` or an
infeasible answer leaves the penalty. `ChromosomeFitness.judge` and
`ChromosomeFitness.repaired` are the two steps, for a caller (the GA) that repairs only
some infeasible chromosomes; with a process map only ``judge`` runs in the workers.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

from mpp.evaluate import evaluate
from mpp.ga.decode import Decoder
from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.model import Instance, Plan

Repair = Callable[[Instance, Plan], Plan | None]
"""``repair(instance, plan)``: a feasible plan close to ``plan``, or None."""

MapFn = Callable[[Callable[[Any], Any], Iterable[Any]], Iterable[Any]]
"""A ``map``: the builtin (serial, the default) or a `ProcessMap`."""

PENALTY = 1e12
"""Every objective of an infeasible plan is at least this (far above any real value)."""


@dataclass(frozen=True, slots=True)
class Outcome:
    """The fitness of one chromosome."""

    values: tuple[float, ...]
    feasible: bool
    violations: int
    plan: Plan | None = None
    """The repaired plan when repair made it feasible (else re-decode the chromosome)."""
    genes: Chromosome | None = None
    """The encoding of the repaired plan, when it fits the gene space."""


class ChromosomeFitness:
    """The callable fitness ``chromosome -> Outcome`` of one instance and objective set.

    It holds no random state, so it gives the same outcome wherever it runs.
    """

    def __init__(self, instance: Instance, objectives: Sequence[str], *,
                 repair: Repair | None = None, right_shift: bool = True,
                 penalty: float = PENALTY) -> None:
        self.instance = instance
        self.objectives = tuple(objectives)
        self.repair = repair
        self.penalty = penalty
        self.space = GeneSpace.from_instance(instance)
        self.decoder = Decoder(self.space, right_shift=right_shift)

    def __call__(self, ch: Chromosome) -> Outcome:
        """Decode, judge and (if infeasible and a repair is given) repair ``ch``."""
        outcome = self.judge(ch)
        if outcome.feasible or self.repair is None:
            return outcome
        return self.repaired(ch) or outcome

    def judge(self, ch: Chromosome) -> Outcome:
        """Decode and judge ``ch``, without repair."""
        verdict = evaluate(self.instance, self.decoder(ch).plan)
        if verdict.feasible:
            return Outcome(self._values(verdict.objectives), True, 0)
        return Outcome((self.penalty + len(verdict.violations),) * len(self.objectives),
                       False, len(verdict.violations))

    def repaired(self, ch: Chromosome) -> Outcome | None:
        """The outcome of repairing ``ch``'s plan, or None when there is no repair or it
        gives no feasible plan."""
        if self.repair is None:
            return None
        fixed = self.repair(self.instance, self.decoder(ch).plan)
        if fixed is None:
            return None
        verdict = evaluate(self.instance, fixed)
        if not verdict.feasible:
            return None
        try:
            genes = self.space.encode(fixed)
        except (ValueError, KeyError):
            genes = None
        return Outcome(self._values(verdict.objectives), True, 0, fixed, genes)

    def _values(self, objectives) -> tuple[float, ...]:
        return tuple(float(objectives[name]) for name in self.objectives)


# ---------------------------------------------------------------- process map
_INSTALLED: Callable[[Any], Any] | None = None
"""The function a worker process runs (set once per worker by its initializer)."""


def _install(fn: Callable[[Any], Any]) -> None:
    global _INSTALLED
    _INSTALLED = fn


def _call_installed(item: Any) -> Any:
    assert _INSTALLED is not None
    return _INSTALLED(item)


class ProcessMap:
    """A ``map`` over a `concurrent.futures.ProcessPoolExecutor`.

    The mapped function (the fitness, with its instance) is sent to each worker once, when
    the pool starts, not with every item; mapping a different function restarts the pool.
    Results come back in input order, so a run is as deterministic as with the builtin map.
    Use it as a context manager, or call `close`.

    Parameters
    ----------
    max_workers
        Worker processes (default: the CPU count).
    chunks_per_worker
        Items are sent in about this many chunks per worker and call.
    """

    def __init__(self, max_workers: int | None = None, chunks_per_worker: int = 4) -> None:
        self.max_workers = max_workers or os.cpu_count() or 1
        self.chunks_per_worker = chunks_per_worker
        self._pool: ProcessPoolExecutor | None = None
        self._fn: Callable[[Any], Any] | None = None

    def __call__(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> list[Any]:
        items = list(iterable)
        if not items:
            return []
        if self._pool is None or fn is not self._fn:
            self.close()
            self._pool = ProcessPoolExecutor(self.max_workers, initializer=_install,
                                             initargs=(fn,))
            self._fn = fn
        chunk = max(1, math.ceil(len(items) / (self.max_workers * self.chunks_per_worker)))
        return list(self._pool.map(_call_installed, items, chunksize=chunk))

    def close(self) -> None:
        """Shut the worker processes down."""
        if self._pool is not None:
            self._pool.shutdown()
        self._pool, self._fn = None, None

    def __enter__(self) -> ProcessMap:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
