"""The paper's Algorithm 1 (MOGA-CSP) on DEAP: `nsga2(instance, objectives, seed=...)`.

One generation: the ``mu`` best of the population by NSGA-II order are the parents;
``lambda_ - mu`` children are bred from pairs drawn by a roulette wheel over them (linear
rank weights), crossed with `cx_chromosome` (probability ``cxpb``) and mutated with
`mut_chromosome` (probability ``mutpb`` per child), so parents and children together
number ``lambda_`` as in Algorithm 1; NSGA-II survival (`sel_nsga2`) then keeps
``population`` of the old population and the children (mu + lambda elitism). Not in the
paper (``local_moves``, the fast preset): up to ``local_moves`` of the children are instead
neighbours of the front's members by `mpp.ga.local`'s multi-gene moves (a Pareto local
search), and only those that no front point weakly dominates join the survival. The run stops
after ``generations`` generations, or earlier when the population's feasible Pareto front
(its set of objective vectors) has been the same, and non-empty, for ``stop_generations``
consecutive generations.

Everything random is drawn from one ``random.Random(seed)``; fitness is evaluated through a
pluggable map (builtin or `ProcessMap`) and cached by genes, so a seed gives one result.
"""

from __future__ import annotations

import logging
import math
import random
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np

from mpp.evaluate import evaluate
from mpp.front import Front
from mpp.ga._creator import fitness_class
from mpp.ga.encoding import Chromosome
from mpp.ga.fitness import PENALTY, ChromosomeFitness, MapFn, Outcome, Repair
from mpp.ga.local import ParetoLocalSearch
from mpp.ga.operators import cx_chromosome, mut_chromosome, mut_swap_uavs
from mpp.ga.result import GAResult, GenerationStats, Statistics
from mpp.ga.selection import SORTS, sel_nsga2, sel_roulette_ranked
from mpp.indicators import hypervolume_gap
from mpp.model import OBJECTIVES, FrozenMap, Instance, Plan

log = logging.getLogger("mpp.ga")

CHUNK = 16
"""Chromosomes judged between two looks at the clock when a run has a time limit."""

METHOD = "moga-csp"
"""The ``method`` of the fronts the GA writes."""


@dataclass(frozen=True, slots=True)
class GAParams:
    """The GA's parameters; the defaults are the paper's (Algorithm 1, section 6).

    Raises `ValueError` on construction when a value is out of range.
    """

    population: int = 1000
    """Individuals kept by NSGA-II survival each generation."""
    initial_population: int | None = None
    """Individuals drawn (and evaluated) for generation 0, of which NSGA-II keeps
    ``population``; None: ``population``. A wide random start at little cost."""
    mu: int = 100
    """Parents: the best of the population by NSGA-II order."""
    lambda_: int = 1000
    """Parents plus children per generation (``lambda_ - mu`` children are bred)."""
    generations: int = 300
    """At most this many generations after the initial population."""
    stop_generations: int = 10
    """Stop when the front is unchanged for this many consecutive generations."""
    cxpb: float = 1.0
    """Probability that a pair of parents is crossed (else copied)."""
    mutpb: float = 0.1
    """Probability that a child is mutated (the paper's mutation probability)."""
    swap_pb: float = 0.0
    """Probability that a child also gets `mut_swap_uavs` (not in the paper: 0)."""
    local_moves: int = 0
    """Pareto local search (not in the paper: 0): up to this many of a generation's
    ``lambda_ - mu`` children are instead neighbours (`mpp.ga.local`) of the front's
    members not yet explored (all of them when it is ``lambda_ - mu`` or more)."""
    indpb: float | None = None
    """Per-gene mutation probability; None: one gene per part on average."""
    nd: str = "moocore"
    """Non-dominated sort of NSGA-II survival: ``'standard'``, ``'log'`` or ``'moocore'``."""
    right_shift: bool = True
    """Decode with the right-shifted schedule (see `mpp.ga.decode`), not the earliest."""
    penalty: float = PENALTY
    """Objective value of an infeasible plan, plus its number of violations."""
    repair_budget: int | None = None
    """Infeasible new chromosomes per generation given to the repair hook, fewest
    violations first; None: every one."""
    lamarckian: bool = True
    """Write a repaired plan's encoding back into the individual."""
    cache_size: int = 200_000
    """Fitness outcomes remembered by genes (least recently used are dropped)."""

    @classmethod
    def fast(cls, **changes: object) -> GAParams:
        """The preset tuned against the exact fronts of ``instances/`` (docs/ga_vs_exact.md).

        Population 200 (lambda 200, mu 20) after a random start of 1000; every child
        mutated, and half of them also by the UAV-swap mutation (`mut_swap_uavs`); at most
        60 generations, stopping after 30 with an unchanged front. A run costs at most
        1000 + 60 * 180 = 11,800 evaluations, under a tenth of the paper's budget
        (population 1000 for up to 122 generations). ``changes`` override fields.
        """
        preset: dict[str, object] = {"population": 200, "initial_population": 1000,
                                     "mu": 20, "lambda_": 200, "generations": 60,
                                     "stop_generations": 30, "mutpb": 1.0, "swap_pb": 0.5,
                                     "local_moves": 45, "repair_budget": 5}
        return cls(**{**preset, **changes})

    def __post_init__(self) -> None:
        for name in ("population", "mu", "lambda_"):
            if getattr(self, name) < 1:
                raise ValueError(f"GAParams.{name} must be >= 1, not {getattr(self, name)}")
        if self.initial_population is not None and self.initial_population < self.population:
            raise ValueError(f"GAParams.initial_population ({self.initial_population}) is "
                             f"below population ({self.population})")
        if self.mu > self.population:
            raise ValueError(f"GAParams.mu ({self.mu}) exceeds population ({self.population})")
        if self.lambda_ <= self.mu:
            raise ValueError(f"GAParams.lambda_ ({self.lambda_}) must exceed mu ({self.mu})")
        if self.repair_budget is not None and self.repair_budget < 0:
            raise ValueError(f"GAParams.repair_budget must be >= 0 or None, not "
                             f"{self.repair_budget}")
        if self.local_moves < 0:
            raise ValueError(f"GAParams.local_moves must be >= 0, not {self.local_moves}")
        if self.generations < 0 or self.stop_generations < 1:
            raise ValueError("GAParams.generations must be >= 0 and stop_generations >= 1")
        for name in ("cxpb", "mutpb", "swap_pb"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"GAParams.{name} must be in [0, 1], not {getattr(self, name)}")
        if self.indpb is not None and not 0.0 <= self.indpb <= 1.0:
            raise ValueError(f"GAParams.indpb must be in [0, 1] or None, not {self.indpb}")
        if self.nd not in SORTS:
            raise ValueError(f"GAParams.nd must be one of {', '.join(SORTS)}, not {self.nd!r}")
        if not self.penalty > 0 or self.cache_size < 0:
            raise ValueError("GAParams.penalty must be > 0 and cache_size >= 0")


def nsga2(instance: Instance, objectives: Sequence[str], *, seed: int = 0,
          params: GAParams | None = None, repair: Repair | None = None,
          polish: Repair | None = None, exact: np.ndarray | Sequence[Sequence[float]] | None = None,
          map_fn: MapFn | None = None, initial: Sequence[Plan] = (),
          time_limit: float | None = None,
          progress: Callable[[GenerationStats], None] | None = None,
          **overrides: object) -> GAResult:
    """Run MOGA-CSP on ``instance`` minimising ``objectives`` (names of `OBJECTIVES`).

    Parameters
    ----------
    instance
        The mission.
    objectives
        Any non-empty subset of the six objective names; the front's points follow it.
    seed
        Seed of the run's only random generator: one seed, one result.
    params, **overrides
        `GAParams`, or its fields as keywords (``population=200``), or both (keywords win).
    repair
        ``repair(instance, plan) -> Plan | None``, called on the infeasible decoded plans
        of new chromosomes, at most ``repair_budget`` a generation (fewest violations
        first; see `mpp.ga.fitness`), in this process; e.g. the CP-SAT completion oracle.
    polish
        ``polish(instance, plan) -> Plan | None``, called once on each plan of the final
        front; feasible answers join the front, which is then filtered again.
    exact
        The exact front's points (same objectives), to report the hypervolume gap per
        generation.
    map_fn
        How fitness is mapped over new chromosomes: the builtin ``map`` (default) or a
        `ProcessMap`.
    initial
        Plans to seed the initial population with (encoded; they replace random ones
        and are judged first, so a time limit never drops them).
    time_limit
        Seconds; the run stops at the end of the first generation that passes it (None:
        no limit). Within that generation, judging stops after the chunk (`CHUNK`
        chromosomes) that passes it and repair after the call that does, so a run ends
        at most about one chunk and one repair call late. A time limit makes a run
        depend on the machine's speed.
    progress
        Called with each generation's `GenerationStats` row (generation 0 included).

    On KeyboardInterrupt the run stops and returns the front of the last fully evaluated
    population (``GAResult.interrupted``; ``polish`` is then skipped).

    Returns
    -------
    GAResult
        The feasible non-dominated front of the last population (an `mpp.front.Front`,
        method ``"moga-csp"``, not exact), per-generation statistics.

    Raises
    ------
    ValueError
        For unknown or repeated objectives or bad parameters.
    InfeasibleError
        When some task has fewer capable UAVs than it requires.
    """
    objectives = _check_objectives(objectives)
    known = {f.name for f in fields(GAParams)}
    unknown = set(overrides) - known
    if unknown:
        raise ValueError(f"unknown GA parameters: {', '.join(sorted(unknown))}")
    base = params or GAParams()
    p = GAParams(**{**{f.name: getattr(base, f.name) for f in fields(GAParams)}, **overrides})
    exact_arr = None if exact is None else np.asarray(exact, dtype=float)
    if exact_arr is not None and (exact_arr.ndim != 2 or exact_arr.shape[1] != len(objectives)):
        raise ValueError(f"the exact front must be (n, {len(objectives)}), not {exact_arr.shape}")

    started = time.perf_counter()
    deadline = None if time_limit is None else started + time_limit
    rng = random.Random(seed)
    fitness = ChromosomeFitness(instance, objectives, repair=repair,
                                right_shift=p.right_shift, penalty=p.penalty)
    space = fitness.space
    run = _Run(fitness, fitness_class(len(objectives)), map_fn or map, p)
    search = ParetoLocalSearch(fitness.decoder)
    stats = Statistics()
    pop: list[Chromosome] = []
    unchanged, converged, interrupted, timed_out, gen = 0, False, False, False, 0
    try:
        size = p.initial_population or p.population
        initial_pop = [space.encode(plan) for plan in initial][:size]
        initial_pop += [space.random(rng) for _ in range(size - len(initial_pop))]
        initial_pop, evaluations = run.evaluate(initial_pop, deadline)
        pop = initial_pop if len(initial_pop) <= p.population \
            else sel_nsga2(initial_pop, p.population, p.nd)
        front = _front_keys(pop, run)
        _record(stats, run.stats(0, evaluations, pop, front, exact_arr, started), progress)
        n_children = p.lambda_ - p.mu
        for gen in range(1, p.generations + 1):
            if deadline is not None and time.perf_counter() >= deadline:
                timed_out, gen = True, gen - 1
                break
            parents = sel_nsga2(pop, p.mu, p.nd)
            neighbours = search.step(_front_members(pop, run), min(p.local_moves, n_children),
                                     run.cache.__contains__, rng) if p.local_moves else []
            children: list[Chromosome] = []
            while len(children) < n_children - len(neighbours):
                a, b = (c.copy() for c in sel_roulette_ranked(parents, 2, rng))
                if rng.random() < p.cxpb:
                    cx_chromosome(a, b, rng)
                for child in (a, b):
                    if rng.random() < p.mutpb:
                        mut_chromosome(child, space, rng, p.indpb)
                    if p.swap_pb and rng.random() < p.swap_pb:
                        mut_swap_uavs(child, space, rng)
                    del child.fitness.values
                children.extend((a, b))
            children = children[:n_children - len(neighbours)]
            evaluated, evaluations = run.evaluate(children + neighbours, deadline)
            done = {id(ind) for ind in evaluated}
            children = [c for c in children if id(c) in done]
            neighbours = [c for c in neighbours if id(c) in done]
            pop = sel_nsga2(pop + children + _improving(neighbours, front, run), p.population,
                            p.nd)
            new_front = _front_keys(pop, run)
            unchanged = unchanged + 1 if new_front and new_front == front else 0
            front = new_front
            _record(stats, run.stats(gen, evaluations, pop, front, exact_arr, started),
                    progress)
            if unchanged >= p.stop_generations:
                converged = True
                break
    except KeyboardInterrupt:
        # ``pop`` is only ever rebound to a fully evaluated population: return its front.
        interrupted = True
        gen = stats.rows[-1].generation if stats.rows else 0
        log.info("interrupted after generation %d", gen)
    seconds = time.perf_counter() - started
    run_stats = {"generations": gen, "evaluations": run.total,
                 "seed": seed, "converged": converged, "interrupted": interrupted,
                 "population": p.population, "mu": p.mu, "lambda": p.lambda_,
                 "repair": repair is not None}
    result_front = _final_front(pop, run, instance, objectives,
                                None if interrupted else polish, run_stats, seconds)
    return GAResult(result_front, stats, gen, run.total, converged, seconds, seed,
                    interrupted, timed_out)


def _record(stats: Statistics, row: GenerationStats,
            progress: Callable[[GenerationStats], None] | None) -> None:
    """Append ``row`` to ``stats``, log it and pass it to ``progress``."""
    stats.rows.append(row)
    log.debug("generation %d: %s", row.generation, row)
    if progress is not None:
        progress(row)


def _check_objectives(objectives: Sequence[str]) -> tuple[str, ...]:
    """The objective names as a tuple, or `ValueError`."""
    if isinstance(objectives, str):
        objectives = (objectives,)
    names = tuple(objectives)
    if not names:
        raise ValueError("choose at least one objective")
    bad = [n for n in names if n not in OBJECTIVES]
    if bad:
        raise ValueError(f"unknown objectives {bad} (known: {', '.join(OBJECTIVES)})")
    if len(set(names)) != len(names):
        raise ValueError(f"objectives repeated: {names}")
    return names


class _Run:
    """The mutable state of one run: the fitness cache and evaluation counts."""

    def __init__(self, fitness: ChromosomeFitness, fitness_cls: type, map_fn: MapFn,
                 params: GAParams) -> None:
        self.fitness = fitness
        self.fitness_cls = fitness_cls
        self.map_fn = map_fn
        self.params = params
        self.judge = ChromosomeFitness(fitness.instance, fitness.objectives,
                                       right_shift=fitness.decoder.right_shift,
                                       penalty=fitness.penalty)
        """The fitness without repair: what ``map_fn`` runs (picklable)."""
        self.cache: OrderedDict[tuple, Outcome] = OrderedDict()
        self.total = 0
        self.repairs = 0

    def evaluate(self, individuals: list[Chromosome], deadline: float | None = None
                 ) -> tuple[list[Chromosome], int]:
        """Give the individuals their fitness; returns those evaluated and how many
        chromosomes were new.

        New chromosomes are judged (``map_fn``) in chunks of `CHUNK` while ``deadline``
        (a `time.perf_counter` value) has not passed, at least one chunk; without a
        deadline all at once. Then up to ``repair_budget`` of the new infeasible ones,
        fewest violations first, go to the repair hook, one by one until the deadline.
        """
        keys = [ind.key() for ind in individuals]
        found: dict[tuple, Outcome] = {}
        todo: dict[tuple, Chromosome] = {}
        for ind, key in zip(individuals, keys, strict=True):
            if key in found or key in todo:
                continue
            if key in self.cache:
                self.cache.move_to_end(key)
                found[key] = self.cache[key]
            else:
                todo[key] = Chromosome(list(ind.uavs), list(ind.order), list(ind.gcs),
                                       list(ind.profiles), list(ind.sensors),
                                       list(ind.returns))
        pending = list(todo.items())
        step = len(pending) if deadline is None else CHUNK
        judged: list[tuple[tuple, Chromosome]] = []
        while pending and (not judged or deadline is None
                           or time.perf_counter() < deadline):
            chunk, pending = pending[:step], pending[step:]
            for (key, _), outcome in zip(chunk, self.map_fn(self.judge, [c for _, c in chunk]),
                                          strict=True):
                found[key] = outcome
            judged += chunk
        self._repair(judged, found, deadline)
        for key, _ in judged:
            self.cache[key] = found[key]
        while len(self.cache) > self.params.cache_size:
            self.cache.popitem(last=False)
        done = []
        for ind, key in zip(individuals, keys, strict=True):
            outcome = found.get(key)
            if outcome is None:
                continue
            if self.params.lamarckian and outcome.genes is not None:
                g = outcome.genes
                ind.uavs, ind.order, ind.gcs = list(g.uavs), list(g.order), list(g.gcs)
                ind.profiles, ind.sensors = list(g.profiles), list(g.sensors)
                ind.returns = list(g.returns)
            if ind.fitness is None:
                ind.fitness = self.fitness_cls()
            ind.fitness.values = outcome.values
            ind.fitness.outcome = outcome
            done.append(ind)
        self.total += len(judged)
        return done, len(judged)

    def _repair(self, judged: list[tuple[tuple, Chromosome]], found: dict[tuple, Outcome],
                deadline: float | None) -> None:
        """Repair the budgeted share of the infeasible ``judged`` chromosomes in place in
        ``found`` (fewest violations first, ties in order)."""
        if self.fitness.repair is None:
            return
        broken = sorted((kc for kc in judged if not found[kc[0]].feasible),
                        key=lambda kc: found[kc[0]].violations)
        budget = self.params.repair_budget
        for key, ch in broken if budget is None else broken[:budget]:
            if deadline is not None and time.perf_counter() >= deadline:
                break
            self.repairs += 1
            outcome = self.fitness.repaired(ch)
            if outcome is not None:
                found[key] = outcome

    @staticmethod
    def outcome(ind: Chromosome) -> Outcome:
        """The outcome of an evaluated individual."""
        return ind.fitness.outcome

    def stats(self, gen: int, evaluations: int, pop: list[Chromosome], front: frozenset,
              exact: np.ndarray | None, started: float) -> GenerationStats:
        """The statistics row of generation ``gen``."""
        feasible = sum(self.outcome(ind).feasible for ind in pop) / len(pop)
        gap = math.nan
        if exact is not None:
            gap = hypervolume_gap(np.array(sorted(front)).reshape(-1, exact.shape[1]), exact) \
                if front else 1.0
        return GenerationStats(gen, evaluations, feasible, len(front), gap,
                               time.perf_counter() - started)


def _nondominated(points: list[tuple[float, ...]]) -> list[int]:
    """Indices of the points no other point dominates (minimising), first of equals only."""
    arr = np.asarray(points, dtype=float)
    try:
        import moocore
    except ImportError:  # pragma: no cover - exercised only without moocore
        moocore = None
    if moocore is not None:
        return [int(i) for i in np.flatnonzero(moocore.is_nondominated(arr, keep_weakly=False))]
    keep = []
    seen: set[tuple[float, ...]] = set()
    for i, pt in enumerate(points):
        if pt in seen:
            continue
        dominated = np.any(np.all(arr <= arr[i], axis=1) & np.any(arr < arr[i], axis=1))
        if not dominated:
            keep.append(i)
            seen.add(pt)
    return keep


def _front_members(pop: list[Chromosome], run: _Run) -> list[Chromosome]:
    """The population's feasible non-dominated individuals (first of equal points),
    sorted by objective vector."""
    feasible = [ind for ind in pop if run.outcome(ind).feasible]
    if not feasible:
        return []
    keep = _nondominated([tuple(ind.fitness.values) for ind in feasible])
    return sorted((feasible[i] for i in keep), key=lambda ind: tuple(ind.fitness.values))


def _improving(candidates: list[Chromosome], front: frozenset[tuple[float, ...]],
               run: _Run) -> list[Chromosome]:
    """The feasible ``candidates`` that no point of ``front`` weakly dominates."""
    return [c for c in candidates if run.outcome(c).feasible
            and not any(all(f <= v for f, v in zip(pt, c.fitness.values, strict=True))
                        for pt in front)]


def _front_keys(pop: list[Chromosome], run: _Run) -> frozenset[tuple[float, ...]]:
    """The objective vectors of the population's feasible non-dominated front."""
    points = [tuple(ind.fitness.values) for ind in pop if run.outcome(ind).feasible]
    return frozenset(points[i] for i in _nondominated(points)) if points else frozenset()


def _final_front(pop: list[Chromosome], run: _Run, instance: Instance,
                 objectives: tuple[str, ...], polish: Repair | None,
                 stats: dict[str, object], seconds: float) -> Front:
    """The feasible non-dominated plans of ``pop`` (polished when asked), sorted."""
    points: list[tuple[float, ...]] = []
    plans: list[Plan] = []
    for ind in pop:
        outcome = run.outcome(ind)
        if outcome.feasible:
            points.append(tuple(ind.fitness.values))
            plans.append(outcome.plan or run.fitness.decoder(ind).plan)
    keep = _nondominated(points) if points else []
    points, plans = [points[i] for i in keep], [plans[i] for i in keep]
    if polish is not None:
        for plan in list(plans):
            better = polish(instance, plan)
            if better is None:
                continue
            verdict = evaluate(instance, better)
            if verdict.feasible:
                points.append(tuple(float(verdict.objectives[n]) for n in objectives))
                plans.append(better)
        keep = _nondominated(points) if points else []
        points, plans = [points[i] for i in keep], [plans[i] for i in keep]
    order = sorted(range(len(points)), key=points.__getitem__)
    return Front(instance.name, objectives, METHOD, False, tuple(points[i] for i in order),
                 tuple(plans[i] for i in order), FrozenMap(stats), seconds)
