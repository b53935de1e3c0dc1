"""Multi-objective large-neighbourhood search: ruin and recreate over weighted runs.

One run per weight vector (each objective alone, and mixes) keeps its own current
solution. A step removes a few related tasks (random, near in space, near in time, or a
whole route) and reinserts them by regret insertion with noise (Ropke and Pisinger 2006);
a candidate replaces the current one when its weighted value is within a shrinking
threshold of it (record-to-record travel); a run that stops improving restarts from the
archived plan best for its weights if that beats its own. Every feasible plan met, judged by
`mpp.evaluate`, enters one archive of non-dominated plans: the front returned.
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from mpp.errors import MppError
from mpp.evaluate import evaluate
from mpp.front import Front, dominates
from mpp.heuristic.insertion import Inserter, Weights
from mpp.heuristic.routes import Routes
from mpp.heuristic.tables import Tables
from mpp.model import OBJECTIVES, Instance, Plan

PROFILE_MOVES = 0.2
"""Share of steps that change one flight profile instead of ruining and recreating."""
FASTEST = 99
"""A profile index past every UAV's last: clamped, it means each UAV's fastest."""
ADOPT_AFTER = 100
"""A run that has not improved its best value for this many of its steps restarts from
the archive's best plan for its weights, if that beats its current one."""
DISTANCE_SHARE = 0.05
"""Weight of distance in every run's insertion cost, so routes stay sensible even when a
run minimises makespan or the number of UAVs alone."""


@dataclass
class Archive:
    """Non-dominated ``(vector, plan)`` pairs on some objectives."""

    objectives: tuple[str, ...]
    entries: list[tuple[tuple[float, ...], Plan]] = field(default_factory=list)

    def add(self, values: dict[str, float], plan: Plan) -> bool:
        """Keep ``plan`` if nothing archived dominates or equals it; True if kept."""
        vec = tuple(float(values[o]) for o in self.objectives)
        if any(v == vec or dominates(v, vec) for v, _ in self.entries):
            return False
        self.entries = [(v, p) for v, p in self.entries if not dominates(vec, v)]
        self.entries.append((vec, plan))
        return True


@dataclass
class _Run:
    """One weighted search: its weights, its current and best solution."""

    weights: dict[str, float]
    inserter: Inserter
    current: Routes
    value: float
    best: float
    stale: int = 0
    """Steps since the run last improved on its best value."""


def weight_vectors(objectives: Sequence[str]) -> list[dict[str, float]]:
    """Each objective alone, then even mixes: for two objectives 3:1, 1:1 and 1:3, for
    more the centroid and every pair."""
    k = len(objectives)
    out = [{o: float(o == p) for o in objectives} for p in objectives]
    if k == 2:
        out += [dict(zip(objectives, w, strict=True)) for w in ((.75, .25), (.5, .5), (.25, .75))]
    elif k > 2:
        out.append({o: 1.0 / k for o in objectives})
        out += [{o: 0.5 * (o in (a, b)) for o in objectives}
                for i, a in enumerate(objectives) for b in objectives[i + 1:]]
    return out


@dataclass(frozen=True)
class SearchStats:
    """What a search did."""

    iterations: int
    accepted: int
    first_plan_seconds: float | None
    seconds: float


def lns_front(instance: Instance, objectives: Sequence[str], *,
              time_limit: float | None = None,
              seed: int = 0, iterations: int | None = None, initial: Sequence[Plan] = (),
              progress: Callable[[int, list[tuple[float, ...]]], None] | None = None
              ) -> tuple[Front, SearchStats]:
    """The non-dominated plans a ruin-and-recreate search finds within ``time_limit``
    seconds or ``iterations`` steps, whichever ends first. Steps alone (no time limit)
    make it independent of the machine; neither means 60 s.

    ``initial`` plans (e.g. an exact front's) join the archive. ``progress(steps,
    points)`` is called about once a second with the archive's points so far.
    """
    objectives = tuple(objectives)
    for name in objectives:
        if name not in OBJECTIVES:
            raise MppError(f"unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
    if time_limit is None:
        time_limit = math.inf if iterations is not None else 60.0
    started = time.perf_counter()
    deadline = started + time_limit
    rng = random.Random(seed)
    tables = Tables.build(instance)
    archive = Archive(objectives)
    for plan in initial:
        verdict = evaluate(instance, plan)
        if verdict.feasible:
            archive.add(dict(verdict.objectives), plan)

    first_plan: float | None = None

    def judged(routes: Routes) -> dict[str, float]:
        """Objectives of ``routes`` (partial ones too); complete plans join the archive."""
        nonlocal first_plan
        if not routes.unassigned() and _archive(instance, routes, archive) and (
                first_plan is None):
            first_plan = time.perf_counter() - started
        return routes.objectives()

    scale_nm = tables.scale_nm()
    scales = {o: 1.0 for o in OBJECTIVES}
    runs: list[_Run] = []
    for weights in weight_vectors(objectives):
        if time.perf_counter() > deadline and runs:
            break
        routes = _construct(tables, _inserter(weights, scales, scale_nm, tables, rng))
        if routes is None:
            continue
        values = judged(routes)
        if not runs:
            scales = {o: max(abs(values[o]), 1e-9) for o in OBJECTIVES}
        value = _scalar(values, weights, scales) + _penalty(routes)
        runs.append(_Run(weights, _inserter(weights, scales, scale_nm, tables, rng), routes,
                         value, value))

    done = accepted = 0
    last_report = time.perf_counter()
    while runs and (iterations is None or done < iterations):
        now = time.perf_counter()
        if now >= deadline:
            break
        run = runs[done % len(runs)]
        if run.stale >= ADOPT_AFTER:
            _adopt(run, archive, tables, scales)
            run.stale = 0
        share = done / iterations if iterations else (now - started) / max(time_limit, 1e-9)
        threshold = 0.02 * max(0.0, 1.0 - share)
        candidate = run.current.copy()
        if rng.random() < PROFILE_MOVES:
            ok = _reprofile(candidate, rng)
        else:
            _ruin(candidate, rng)
            ok = candidate.retime()
            if ok:
                run.inserter.noise = rng.choice((0.0, 0.2, 1.0))
                run.inserter.run(candidate)
        if ok:
            value = _scalar(judged(candidate), run.weights, scales) + _penalty(candidate)
            run.stale = 0 if value < run.best * (1 - 1e-9) else run.stale + 1
            run.best = min(run.best, value)
            if value <= run.value * (1 + threshold):
                run.current, run.value = candidate, value
                accepted += 1
        else:
            run.stale += 1
        done += 1
        if progress and time.perf_counter() - last_report >= 1.0:
            progress(done, [v for v, _ in archive.entries])
            last_report = time.perf_counter()

    seconds = time.perf_counter() - started
    evaluated = [(dict(zip(objectives, v, strict=True)), p) for v, p in archive.entries]
    stats = {"iterations": done, "accepted": accepted, "runs": len(runs), "seed": seed}
    front = Front.from_plans(instance.name, objectives, "lns", False, evaluated, stats,
                             seconds=seconds)
    return front, SearchStats(done, accepted, first_plan, seconds)


def _adopt(run: _Run, archive: Archive, tables: Tables, scales: dict[str, float]) -> None:
    """Restart ``run`` from the archived plan best for its weights, if that beats its
    current solution (another run, or an ``initial`` plan, may have found it)."""
    if not archive.entries:
        return
    value, plan = min(((_scalar(dict(zip(archive.objectives, v, strict=True)), run.weights,
                                scales), p) for v, p in archive.entries),
                      key=lambda x: x[0])
    if value < run.value * (1 - 1e-9):
        routes = Routes.from_plan(tables, plan)
        if routes is not None:
            run.current, run.value = routes, value


def construct(instance: Instance, objective: str = "distance_nm") -> Plan | None:
    """One regret-insertion plan minimising ``objective``, or None if some task could
    not be placed (flying the objective's preferred profile first, then the other
    extreme); under a second at 100 tasks."""
    tables = Tables.build(instance)
    inserter = _inserter({objective: 1.0}, {o: 1.0 for o in OBJECTIVES}, tables.scale_nm(),
                         tables, random.Random(0))
    for profile in dict.fromkeys((inserter.default, FASTEST - inserter.default)):
        inserter.default = profile
        routes = _construct(tables, inserter)
        if routes is not None and not routes.unassigned():
            return routes.plan()
    return None


def _inserter(weights: dict[str, float], scales: dict[str, float], scale_nm: float,
              tables: Tables, rng: random.Random) -> Inserter:
    """An inserter for ``weights`` (objectives divided by ``scales``), flying the fastest
    profile when makespan dominates the weights and the slowest otherwise."""
    coef = {o: w / scales[o] for o, w in weights.items()}
    coef["distance_nm"] = coef.get("distance_nm", 0.0) + DISTANCE_SHARE / (
        scales["distance_nm"] if scales["distance_nm"] != 1.0 else scale_nm * tables.tasks)
    profile = FASTEST if weights.get("makespan_h", 0.0) > 0.5 else 0
    return Inserter(Weights(**coef), profile, rng=rng)


def _construct(tables: Tables, inserter: Inserter) -> Routes | None:
    """Every task it can place inserted into empty routes; None if the fixed windows and
    Allen relations alone contradict each other."""
    try:
        routes = Routes.empty(tables, inserter.default)
    except ValueError:
        return None
    inserter.run(routes)
    return routes


def _archive(instance: Instance, routes: Routes, archive: Archive) -> bool:
    """Offer the complete ``routes``' plan to ``archive`` if `evaluate` finds it feasible;
    True if it was feasible."""
    plan = routes.plan()
    verdict = evaluate(instance, plan)
    if verdict.feasible:
        archive.add(dict(verdict.objectives), plan)
    return verdict.feasible


def _penalty(routes: Routes) -> float:
    """A missing task costs as much as the whole plan's scaled value."""
    return float(len(routes.unassigned()))


def _scalar(values: dict[str, float], weights: dict[str, float],
            scales: dict[str, float]) -> float:
    """The weighted, scaled value, with every objective a little (ties broken)."""
    main = sum(w * values[o] / scales[o] for o, w in weights.items())
    return main + 1e-3 * sum(values[o] / scales[o] for o in weights)


def _reprofile(routes: Routes, rng: random.Random) -> bool:
    """Fly one leg or one return of one UAV with another profile; False if that breaks
    the timing or a limit."""
    tb = routes.tables
    flying = [u for u, s in enumerate(routes.seq) if s]
    if not flying:
        return False
    u = rng.choice(flying)
    choices = len(tb.profiles[u])
    k = rng.randrange(len(routes.seq[u]) + 1)
    if k == len(routes.seq[u]):
        routes.return_profile[u] = rng.randrange(choices)
    else:
        routes.leg_profile[routes.seq[u][k], u] = rng.randrange(choices)
    return routes.retime() and all(routes.within_limits(v) for v in flying)


def _ruin(routes: Routes, rng: random.Random) -> None:
    """Remove a few related tasks: at random, near one in space or in time, or a route."""
    tb = routes.tables
    n = tb.tasks
    q = rng.randint(min(2, n), min(n, 4 + n // 6))
    flying = [u for u, s in enumerate(routes.seq) if s]
    kind = rng.randrange(4 if flying else 3)
    seed_task = rng.randrange(n)
    if kind == 0:
        victims = rng.sample(range(n), q)
    elif kind == 1:
        here = tb.entry[seed_task]
        victims = sorted(range(n), key=lambda t: tb.length[here][tb.entry[t]])[:q]
    elif kind == 2:
        s0 = routes.start[seed_task]
        victims = sorted(range(n), key=lambda t: abs(routes.start[t] - s0))[:q]
    else:
        u = rng.choice(flying)
        victims = list(routes.seq[u])
        if len(victims) < q:
            victims += rng.sample(range(n), q - len(victims))
    for t in dict.fromkeys(victims):
        for s in (t, *tb.same_uav[t]):  # partners go back in together
            if routes.crew[s]:
                routes.remove(s)
