"""Tiny random `mpp-instance/1` missions for differential tests against the brute force.

`random_mission(rng)` draws one mission dict around 40N 3W: 2-4 tasks of every kind with
fitting geometries (MAP sometimes needing two UAVs), 2-3 UAVs of random catalogue types
(fuel sometimes low enough to bind, occasional autonomy/range overrides), 1-2 GCSs with
random capacities, type subsets and coverage radii that may exclude things, at most one
small NFZ placed across (or beside) a straight route, fixed windows at non-round times or
durations, and 0-2 random dependencies. `small_mission(rng)` keeps drawing until the
mission loads and the brute force has at most ``limit`` decision sets to enumerate.

`brute(instance, decisions)` times every decision set by LP (each objective, and the
lexicographic and epsilon-constrained trade-offs of each objective against the makespan)
and keeps every evaluated vector; `check_optima` and `check_front` compare `mpp.optimize`
and `mpp.exact_front` with it (used by ``scripts/crosscheck.py`` and
``tests/cp/test_random_crosscheck.py``).
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Sequence
from dataclasses import dataclass, field

from bruteforce import TimingLP, beats, decisions, no_worse, pareto, weight

from mpp.errors import InfeasibleError, InstanceError
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict, plan_to_dict
from mpp.model import OBJECTIVES, Instance

CENTRE = (-3.0, 40.0)
TYPES = ("URAV", "MALE", "HALE", "UCAV")
KIND_TYPES = {  # catalogue: which types carry a sensor for each kind
    "MON": ("URAV", "HALE"),
    "ES": ("URAV", "UCAV"),
    "TP": TYPES,
    "MAP": ("MALE", "HALE", "UCAV"),
}
ECONOMY_RATE = {"URAV": 20.0, "MALE": 60.0, "HALE": 120.0, "UCAV": 400.0}
MAX_FUEL = {"URAV": 500.0, "MALE": 2500.0, "HALE": 6000.0, "UCAV": 9000.0}
RELATIONS = ("before", "meets", "overlaps", "starts", "during", "finishes", "equals",
             "same_uav", "diff_uav")


def _r(x: float, digits: int = 4) -> float:
    return round(x, digits)


def _pos(rng: random.Random, spread: float = 0.6) -> list[float]:
    return [_r(CENTRE[0] + rng.uniform(-spread, spread)),
            _r(CENTRE[1] + rng.uniform(-spread, spread))]


def _ring(rng: random.Random, centre: list[float], size: float, n: int | None = None
          ) -> list[list[float]]:
    """A star-shaped (hence simple) polygon of 3-5 vertices around ``centre``."""
    n = n or rng.randint(3, 5)
    # keep the angular gaps below pi so that the centre stays inside
    angles = [2 * math.pi * k / n + rng.uniform(-0.4, 0.4) * math.pi / n for k in range(n)]
    return [[_r(centre[0] + size * rng.uniform(0.6, 1.0) * math.cos(a)),
             _r(centre[1] + size * rng.uniform(0.6, 1.0) * math.sin(a))] for a in angles]


def _geometry(rng: random.Random, kind: str) -> dict:
    c = _pos(rng)
    if kind == "TP" or (kind == "MON" and rng.random() < 0.5):
        return {"type": "Point", "coordinates": c}
    if kind == "ES":
        pts = [c]
        for _ in range(rng.randint(1, 2)):
            last = pts[-1]
            pts.append([_r(last[0] + rng.uniform(-0.25, 0.25)),
                        _r(last[1] + rng.uniform(-0.25, 0.25))])
        return {"type": "LineString", "coordinates": pts}
    return {"type": "Polygon", "coordinates": [_ring(rng, c, rng.uniform(0.04, 0.15))]}


def _task(rng: random.Random, k: int, kind: str) -> dict:
    task: dict = {"id": f"t{k}", "kind": kind, "geometry": _geometry(rng, kind)}
    duration = _r(rng.uniform(0.15, 1.3), 3)
    if rng.random() < 0.45:
        start = _r(rng.uniform(0.4, 5.0), 3)
        task["window"] = [start, _r(start + duration, 3)]
    else:
        task["duration_h"] = duration
    return task


def _uav(rng: random.Random, k: int, type_name: str) -> dict:
    uav: dict = {"id": f"u{k}", "type": type_name, "base": _pos(rng, 0.5)}
    if rng.random() < 0.35:  # fuel for a few hours of economy flight: may bind
        uav["fuel_kg"] = _r(ECONOMY_RATE[type_name] * rng.uniform(1.0, 5.0), 1)
    else:
        uav["fuel_kg"] = MAX_FUEL[type_name]
    if rng.random() < 0.2:
        uav["autonomy_h"] = _r(rng.uniform(1.2, 6.0), 3)
    if rng.random() < 0.15:
        uav["range_nm"] = _r(rng.uniform(60.0, 400.0), 1)
    return uav


def _gcs(rng: random.Random, k: int, uavs: list[dict]) -> dict:
    if rng.random() < 0.7:
        types = list(TYPES)
    else:
        present = sorted({u["type"] for u in uavs})
        types = sorted(rng.sample(present, rng.randint(1, len(present))))
    coverage = _r(rng.uniform(35.0, 110.0), 1) if rng.random() < 0.35 else 300.0
    return {"id": f"g{k}", "position": _pos(rng, 0.4), "max_uavs": rng.randint(1, 3),
            "types": types, "coverage_nm": coverage}


def _nfz(rng: random.Random, uavs: list[dict], tasks: list[dict]) -> dict:
    """A small polygon near the straight route from a base to a task's first vertex."""
    a = rng.choice(uavs)["base"]
    geom = rng.choice(tasks)["geometry"]
    coords = geom["coordinates"]
    b = coords if geom["type"] == "Point" else (
        coords[0] if geom["type"] == "LineString" else coords[0][0])
    f = rng.uniform(0.3, 0.7)
    mid = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    dx, dy = b[0] - a[0], b[1] - a[1]
    norm = math.hypot(dx, dy) or 1.0
    shift = rng.uniform(-0.06, 0.06)  # small: the route usually crosses the zone
    centre = [mid[0] - dy / norm * shift, mid[1] + dx / norm * shift]
    return {"id": "z1", "polygon": _ring(rng, centre, rng.uniform(0.03, 0.12))}


def random_mission(rng: random.Random) -> dict:
    """One random tiny mission dict (it may fail to load: see `small_mission`)."""
    n_uavs = rng.randint(2, 3)
    types = [rng.choice(TYPES) for _ in range(n_uavs)]
    uavs = [_uav(rng, k, t) for k, t in enumerate(types, 1)]
    tasks = []
    for k in range(1, rng.randint(2, 4) + 1):
        usable = [kind for kind, ok in KIND_TYPES.items() if set(ok) & set(types)]
        if rng.random() < 0.95:  # mostly kinds some UAV can fly
            kind = rng.choice(usable)
        else:
            kind = rng.choice(list(KIND_TYPES))
        task = _task(rng, k, kind)
        able = sum(t in KIND_TYPES["MAP"] for t in types)
        if kind == "MAP" and able >= 2 and rng.random() < 0.4:
            task["uavs_required"] = 2
        tasks.append(task)
    gcss = [_gcs(rng, k, uavs) for k in range(1, rng.randint(1, 2) + 1)]
    nfzs = [_nfz(rng, uavs, tasks)] if rng.random() < 0.35 else []
    deps = []
    for _ in range(rng.choice((0, 0, 1, 1, 2))):
        a, b = rng.sample([t["id"] for t in tasks], 2)
        deps.append({"type": rng.choice(RELATIONS), "a": a, "b": b})
    return {"format": "mpp-instance/1", "name": "random",
            "description": "a random tiny mission (tests/random_missions.py)",
            "uavs": uavs, "gcss": gcss, "nfzs": nfzs, "tasks": tasks, "dependencies": deps}


def decision_list(instance: Instance, limit: int) -> list | None:
    """The brute force's decision sets, or None if there are more than ``limit``."""
    out = list(itertools.islice(decisions(instance), limit + 1))
    return None if len(out) > limit else out


def small_mission(rng: random.Random, limit: int = 5000, attempts: int = 1000
                  ) -> tuple[dict, Instance, list]:
    """A random mission that loads and has at most ``limit`` decision sets: its dict,
    its `Instance` and the decision sets."""
    for _ in range(attempts):
        data = random_mission(rng)
        try:
            instance = instance_from_dict(data)
        except InstanceError:
            continue
        found = decision_list(instance, limit)
        if found is not None:
            return data, instance, found
    raise RuntimeError("no small mission drawn")


# ----------------------------------------------------------------------------- brute force

OPT_REL, OPT_ABS = 1e-6, 1e-9
"""An optimum must equal the brute force's within this relative (plus absolute) margin."""
LINEAR = ("flight_time_h", "cost", "distance_nm", "fuel_kg")
EPS_LEVELS = (0.25, 0.5, 0.75)
"""Where, between a decision set's two lexicographic (f, makespan) points, the
epsilon-constrained LP adds intermediate trade-off points."""


@dataclass
class Brute:
    """Every feasible plan vector the brute force evaluated, and its optima."""

    vectors: list[tuple[float, ...]] = field(default_factory=list)
    """Objective vectors in `OBJECTIVES` order, of plans that evaluate accepts."""
    optima: dict[str, float] = field(default_factory=dict)
    plans: dict[str, object] = field(default_factory=dict)
    suspicious: list[str] = field(default_factory=list)
    """LP-timed plans evaluate rejects, or LP predictions evaluate disagrees with."""

    def front(self, objectives: Sequence[str]) -> list[tuple[float, ...]]:
        idx = [OBJECTIVES.index(n) for n in objectives]
        pts = [tuple(v[i] for i in idx) for v in self.vectors]
        return pareto(pts)


def _linear_coefs(lp: TimingLP, objective: str) -> dict:
    coefs: dict = {}
    for uid, seq in lp.decision.sequences.items():
        w = weight(lp.instance, objective, uid)
        for var, sign in ((lp.start[seq[-1]], 1.0), (lp.start[seq[0]], -1.0)):
            coefs[var] = coefs.get(var, 0.0) + sign * w
    return coefs


def _solve_with(lp: TimingLP, objective: str, cap: tuple[str, float] | None):
    """``lp.solve(objective)`` with one extra bound ``cap = (name, value)`` (a linear
    objective or the makespan) on the true objective value."""
    extra = None
    if cap is not None:
        name, value = cap
        if name == "makespan_h":
            lp.makespan.SetUb(value)
        else:
            coefs = _linear_coefs(lp, name)
            zero = {t: 0.0 for t in lp.start}
            const = lp.predict(name, zero)
            extra = lp.solver.Constraint(-lp.solver.infinity(), value - const)
            for var, c in coefs.items():
                extra.SetCoefficient(var, c)
    try:
        return lp.solve(objective)
    finally:
        if cap is not None:
            if cap[0] == "makespan_h":
                lp.makespan.SetUb(lp.solver.infinity())
            else:
                extra.SetBounds(-lp.solver.infinity(), lp.solver.infinity())


def _slack(value: float) -> float:
    return 1e-9 * max(1.0, abs(value))


def brute(instance: Instance, decision_sets: Sequence | None = None) -> Brute:
    """Every decision set timed by LP for each objective, for the lexicographic
    (f, makespan) and (makespan, f) orders of each linear f, and at `EPS_LEVELS` between
    them; each timed plan judged by `evaluate` and its vector kept if feasible."""
    out = Brute()
    if decision_sets is None:
        decision_sets = list(decisions(instance))
    for d in decision_sets:
        lp = TimingLP(instance, d)
        if not lp.feasible:
            continue
        first = _solve_with(lp, "makespan_h", None)
        if first is None:
            continue
        timings = [("makespan_h", first)]
        m_star = first[1]
        for name in LINEAR:
            lo = _solve_with(lp, name, None)
            if lo is None:  # LP trouble: try the other objectives anyway
                out.suspicious.append(f"LP {name} failed where makespan succeeded")
                continue
            timings.append((name, lo))
            f_star = lo[1]
            a = _solve_with(lp, name, ("makespan_h", m_star + _slack(m_star)))
            b = _solve_with(lp, "makespan_h", (name, f_star + _slack(f_star)))
            for solved, t in ((name, a), ("makespan_h", b)):
                if t is not None:
                    timings.append((solved, t))
            if a is not None and b is not None and b[1] > m_star + 1e-7:
                m_hi = b[1]
                for level in EPS_LEVELS:
                    cap = ("makespan_h", m_star + level * (m_hi - m_star))
                    t = _solve_with(lp, name, cap)
                    if t is not None:
                        timings.append((name, t))
        seen = set()
        for name, (starts, predicted) in timings:
            key = tuple(round(starts[t], 9) for t in sorted(starts))
            if key in seen:
                continue
            seen.add(key)
            plan = d.plan(starts)
            verdict = evaluate(instance, plan)
            if not verdict.feasible:
                out.suspicious.append(f"LP-timed plan rejected: {verdict.violations[0]}")
                continue
            value = verdict.objectives[name]
            if abs(value - predicted) > 1e-6 * max(1.0, abs(value)):
                out.suspicious.append(f"{name}: LP predicts {predicted}, evaluate {value}")
            vec = tuple(verdict.objectives[n] for n in OBJECTIVES)
            out.vectors.append(vec)
            for k, n in enumerate(OBJECTIVES):
                if n not in out.optima or vec[k] < out.optima[n]:
                    out.optima[n] = vec[k]
                    out.plans[n] = plan
    return out


# ----------------------------------------------------------------------------- comparisons

def close(value: float, target: float) -> bool:
    return abs(value - target) <= OPT_REL * max(abs(value), abs(target)) + OPT_ABS


def check_optima(instance: Instance, reference: Brute, objectives: Sequence[str] = OBJECTIVES,
                 *, time_limit: float = 120.0, workers: int | None = None) -> list[dict]:
    """`mpp.optimize` on each objective against the brute force: mismatches (empty: ok)."""
    from mpp.cp.solve import Status, optimize

    problems = []
    for name in objectives:
        expected = reference.optima.get(name)
        try:
            r = optimize(instance, name, time_limit=time_limit, workers=workers)
        except InfeasibleError as exc:
            if expected is not None:
                problems.append({"check": "optimum", "objective": name, "brute": expected,
                                 "solver": f"InfeasibleError: {exc}",
                                 "brute_plan": plan_to_dict(reference.plans[name], instance)})
            continue
        if r.status == Status.INFEASIBLE:
            if expected is not None:
                problems.append({"check": "optimum", "objective": name, "brute": expected,
                                 "solver": "Status.INFEASIBLE",
                                 "brute_plan": plan_to_dict(reference.plans[name], instance)})
            continue
        entry = {"check": "optimum", "objective": name, "brute": expected,
                 "solver": r.value, "status": r.status.value, "bound": r.bound,
                 "solver_plan": None if r.plan is None else plan_to_dict(r.plan, instance)}
        if expected is None:
            problems.append({**entry, "why": "solver found a plan, brute force found none"})
            continue
        entry["brute_plan"] = plan_to_dict(reference.plans[name], instance)
        if r.status != Status.OPTIMAL:
            problems.append({**entry, "why": f"status {r.status.value}"})
        elif not evaluate(instance, r.plan).feasible:
            problems.append({**entry, "why": "solver plan fails evaluate"})
        elif not close(r.value, expected):
            problems.append({**entry, "why": "value differs"})
        elif r.bound is not None and r.bound > expected + OPT_REL * abs(expected) + OPT_ABS:
            problems.append({**entry, "why": "bound exceeds the brute-force optimum"})
    return problems


UNPROVEN = "front not proven exact"
"""`check_front`'s problem for a front that ran out of time, not of sub-solves: its
proof did not finish (on a loaded machine, perhaps), which is not a wrong answer; its
certified gap is checked all the same."""


def check_front(instance: Instance, reference: Brute, objectives: Sequence[str], *,
                time_limit: float | None = 300.0, workers: int | None = None,
                max_subsolves: int | None = None, seen: list | None = None) -> list[dict]:
    """`mpp.exact_front` against the brute-force front (tests/mobb/test_exact_front.py's
    rule): every point `evaluate`'s, and, for a front that says it is exact, every brute
    point matched and no point beaten. A front that is not exact must have a certified
    gap that bounds every brute point's distance to its points. With ``max_subsolves``
    (a proof cut short, the certificate's path) that is all; without, the front must
    also be exact (`UNPROVEN` if not). The front's ``stats["exact_by"]`` is appended to
    ``seen``, if given ("open" if not exact)."""
    from mpp.mobb import exact_front

    objectives = tuple(objectives)
    brute_pts = reference.front(objectives)
    base = {"check": "front", "objectives": list(objectives), "brute": brute_pts,
            "max_subsolves": max_subsolves}
    try:
        front = exact_front(instance, objectives, time_limit=time_limit, workers=workers,
                            max_subsolves=max_subsolves)
    except InfeasibleError as exc:
        if brute_pts:
            return [{**base, "solver": f"InfeasibleError: {exc}"}]
        return []
    points = [list(p) for p in front.points]
    base["solver"] = points
    if seen is not None:
        seen.append(front.stats.get("exact_by") or "open")
    if not brute_pts:
        return [{**base, "why": "solver found points, brute force found none"}] if points else []
    problems = []
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        if not verdict.feasible or tuple(point) != tuple(
                verdict.objectives[n] for n in objectives):
            problems.append({**base, "why": "front point not evaluate's", "point": list(point)})
    if not front.exact:
        if max_subsolves is None:
            problems.append({**base, "why": UNPROVEN})
        return problems + _gap_problems(front, brute_pts, base)
    missed = [b for b in brute_pts if not any(no_worse(e, b) for e in front.points)]
    if missed:
        problems.append({**base, "why": "missed brute-force points", "missed": missed})
    beaten = [e for e in front.points if any(beats(b, e) for b in brute_pts)]
    if beaten:
        problems.append({**base, "why": "exact points dominated by brute force",
                         "beaten": [list(e) for e in beaten]})
    return problems


def _gap_problems(front, brute_pts: Sequence[Sequence[float]], base: dict) -> list[dict]:
    """The brute points farther from every point of a front cut short than its certified
    gap says (relative, in every objective): the gap's promise broken."""
    gap = front.stats["gap"]
    if gap is None:  # nothing certified
        return []
    far = [b for b in brute_pts
           if not any(all(e <= v + gap * abs(v) + 1e-9 * max(1.0, abs(v))
                          for e, v in zip(p, b, strict=True)) for p in front.points)]
    return [{**base, "why": "brute-force points beyond the certified gap", "gap": gap,
             "far": far}] if far else []
