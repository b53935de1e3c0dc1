"""The exact front equals a brute-force front built on evaluate, on tiny instances."""

import math
from pathlib import Path

import pytest
from bruteforce import TimingLP, beats, decisions, load, no_worse, pareto, split_clusters, trade_off

import mpp
import mpp.mobb.certificate as certificate
import mpp.mobb.epsilon as epsilon
from mpp.evaluate import evaluate
from mpp.mobb import exact_front
from mpp.mobb.region import certified_gap
from mpp.model import OBJECTIVES

ROOT = Path(__file__).resolve().parents[2]
CASES = [
    ("fixed_windows", ("distance_nm", "makespan_h")),
    ("unfixed_durations", ("fuel_kg", "makespan_h")),
    ("multi_map", ("distance_nm", "makespan_h")),
    ("nfz", ("cost", "makespan_h")),
    ("gcs_binding", ("distance_nm", "uavs")),
    ("allen_b", ("flight_time_h", "makespan_h")),
    ("mixed_loiter", ("distance_nm", "makespan_h", "fuel_kg")),
    ("trade_off", ("distance_nm", "makespan_h")),
]
LEVELS = 5
"""Caps on the third objective, evenly from its least to its largest value on the
trade-off of the first two, at which a 3-objective reference redoes that trade-off."""


def timings(lp: TimingLP, objectives) -> list[dict]:
    """Start times spanning one decision set's whole trade-off on ``objectives``
    (`bruteforce.trade_off`; with a third objective, at `LEVELS` caps on it)."""
    f, g, *rest = objectives
    out = trade_off(lp, f, g)
    if not rest or not out or rest[0] == "uavs":
        return out
    (h,) = rest
    low = lp.solve_weighted({h: 1.0})
    values = [lp.predict(h, t) for t in (*out, low)]
    lo, hi = min(values), max(values)
    for k in range(LEVELS):
        cap = lo + (hi - lo) * k / (LEVELS - 1)
        out += trade_off(lp, f, g, {h: cap + 1e-9 * max(1.0, abs(cap))})
    return out


def brute_front(instance, objectives):
    """The Pareto front of every decision set's whole trade-off, each point evaluate's,
    filtered by `bruteforce.pareto` (not by mpp.front, which the solver uses)."""
    vectors = []
    for decision in decisions(instance):
        lp = TimingLP(instance, decision)
        seen = set()
        for starts in timings(lp, objectives):
            key = tuple(round(v, 9) for v in starts.values())
            if key in seen:
                continue
            seen.add(key)
            verdict = evaluate(instance, decision.plan(starts))
            if verdict.feasible:
                vectors.append(tuple(verdict.objectives[n] for n in objectives))
    return pareto(vectors)


@pytest.mark.parametrize(("name", "objectives"), CASES)
def test_exact_front_matches_brute_force(name, objectives):
    """Each brute-force point is matched by the exact front and no exact point is beaten."""
    instance = load(name)
    front = exact_front(instance, objectives, time_limit=120)
    assert front.exact
    brute = brute_front(instance, objectives)
    assert brute
    for b in brute:
        assert any(no_worse(e, b) for e in front.points), f"missed brute-force point {b}"
    for e in front.points:
        assert not any(beats(b, e) for b in brute), f"exact point {e} is beaten by brute force"
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible
        assert point == tuple(verdict.objectives[n] for n in objectives)


def test_subsolve_budget_stops_the_search_unproven():
    """With fewer sub-solves than the proof needs (instance 1: three points, a fourth
    solve proves that no point remains; a run cut short spends its last solve on the
    makespan end: one more) the front is the points found so far, each a point of the
    full front, ``exact=False`` unless the certificate closed (`CLOSED_GAP`), and then
    every point of the full front is within its gap; with enough it is the whole front,
    proven."""
    instance = mpp.load(ROOT / "instances" / "1.json")
    objectives = ("distance_nm", "makespan_h")
    full = exact_front(instance, objectives)
    assert full.exact and (len(full), full.stats["subsolves"]) == (3, 4)
    needed = full.stats["subsolves"] + 1
    unproven = 0
    for budget in range(1, needed):
        cut = exact_front(instance, objectives, max_subsolves=budget)
        gap = cut.stats["gap"]
        assert cut.stats["subsolves"] == budget and 1 <= len(cut) <= budget
        assert cut.exact == (gap is not None and gap <= epsilon.CLOSED_GAP)
        unproven += not cut.exact
        assert all(any(no_worse(e, c) and no_worse(c, e) for e in full.points)
                   for c in cut.points)
        if cut.exact:
            assert all(any(all(e <= v * (1 + gap) for e, v in zip(c, p, strict=True))
                           for c in cut.points) for p in full.points)
    assert unproven, "some budget leaves the front unproven"
    proven = exact_front(instance, objectives, max_subsolves=needed)
    assert proven.exact and proven.points == full.points
    ends = exact_front(instance, objectives, max_subsolves=2)
    assert ends.points == (min(full.points), min(full.points, key=lambda p: (p[1], p[0])))
    proven = exact_front(instance, objectives, max_subsolves=needed)
    assert proven.exact and len(proven) == len(full)


@pytest.mark.parametrize(("name", "objectives"), [CASES[0], CASES[2], CASES[6], CASES[7]])
def test_certified_gap_bounds_the_distance_to_the_brute_force_front(name, objectives):
    """Cut short after 1, 2, ..., 6 sub-solves, then every eighth budget (a run costs as
    many sub-solves as its budget, and its relaxations: trade_off's 57 would take
    minutes), every brute-force point is within the certified gap (relative, in every
    objective) of a returned point."""
    instance = load(name)
    brute = brute_front(instance, objectives)
    full = exact_front(instance, objectives)
    certified_unproven = 0
    end = full.stats["subsolves"] + len(objectives)
    for budget in sorted({*range(1, min(end, 7)), *range(7, end, 8), end - 1}):
        cut = exact_front(instance, objectives, max_subsolves=budget)
        gap = cut.stats["gap"]
        if gap is None:  # a lower bound still zero: nothing certified
            continue
        certified_unproven += not cut.exact
        for b in brute:
            assert any(all(e <= v * (1 + gap) + 1e-9 * max(1.0, v) for e, v in
                           zip(p, b, strict=True)) for p in cut.points), (budget, gap, b)
        if cut.exact:
            assert gap < 1e-3
    assert certified_unproven, "some cut-short run certifies a finite gap"


def test_makespan_caps_certify_a_front_cut_after_its_two_ends(monkeypatch):
    """`bruteforce.split_clusters`: cut after the two extreme solves, the sweep has proved
    nothing between the shortest and the fastest plan, so without caps the ideal corner
    leaves a 41 % gap; the route relaxation capped just below the shortest plan's
    makespan proves every faster plan as long as the fastest, and the gap left is the
    cap's step. Every brute-force point lies within it."""
    instance = split_clusters()
    objectives = ("distance_nm", "makespan_h")
    cut = exact_front(instance, objectives, max_subsolves=2)
    assert not cut.exact and len(cut) == 2
    assert cut.stats["gap"] <= certificate.CAP_STEP * 1.01
    for b in brute_front(instance, objectives):
        assert any(all(e <= v * (1 + cut.stats["gap"]) + 1e-9 for e, v in zip(p, b, strict=True))
                   for p in cut.points)
    monkeypatch.setattr(certificate.Certificate, "lift_by_makespan", lambda *args: None)
    uncapped = exact_front(instance, objectives, max_subsolves=2)
    assert uncapped.stats["gap"] > 0.4


def test_ranges_on_an_executor_give_the_serial_front():
    """Split into ranges of makespan solved side by side, instance 4a's (fuel, makespan)
    front (6 points) is the serial one, point for point, and proven; its lower bounds
    certify it as tightly."""
    from concurrent.futures import ThreadPoolExecutor

    instance = mpp.load(ROOT / "instances" / "4a.json")
    objectives = ("fuel_kg", "makespan_h")
    serial = exact_front(instance, objectives)
    with ThreadPoolExecutor(2) as pool:
        split = exact_front(instance, objectives, executor=pool, parts=2, workers=4)
    assert split.exact and serial.exact
    assert split.points == serial.points
    assert split.stats["gap"] < 1e-3


def test_later_stages_cut_short_still_give_the_brute_force_front(monkeypatch):
    """With every stage after the first cut at once (0.01 s), each sub-solve
    still proves its least f1, which is all the enumeration needs: the fronts are the
    brute force's, proven (the dominated plans left by the cut stages are found again
    below them, and the cap doubles each time). Whether a stage is cut within 0.01 s
    depends on the machine; mixed_loiter's 3-objective front cuts several on any."""
    import mpp.cp.solve

    cuts = 0
    solve = epsilon.Search.solve

    def counted(search, order, bounds):
        nonlocal cuts
        result = solve(search, order, bounds)
        cuts += result.plan is not None and 1 <= result.proven_stages <= len(order)
        return result

    for name, objectives in (CASES[0], CASES[6], CASES[7]):  # 2 and 3 objectives; a trade-off
        instance = load(name)
        monkeypatch.setattr(mpp.cp.solve, "MIN_STAGE_SECONDS", 0.0)
        monkeypatch.setattr(epsilon, "STAGE_EFFORT", 1e-6)
        monkeypatch.setattr(epsilon.Search, "solve", counted)
        cut = exact_front(instance, objectives)
        monkeypatch.undo()
        assert cut.exact
        brute = brute_front(instance, objectives)
        for b in brute:
            assert any(no_worse(e, b) for e in cut.points), (name, b)
        for e in cut.points:
            assert not any(beats(b, e) for b in brute), (name, e)
        for point, plan in zip(cut.points, cut.plans, strict=True):
            assert point == tuple(evaluate(instance, plan).objectives[n] for n in objectives)
    assert cuts, "some later stage was cut"


def test_a_cut_plan_is_dropped_whichever_of_two_comes_first(monkeypatch):
    """Keys (f1, f2) from sub-solves whose later stages were cut: a cut plan that a found
    point is no worse than (f1 up to the tie) is never kept, and a found cut plan that a
    new point is no worse than is dropped; either way the stage cap doubles. The case
    the cut-stage test above met only under load: a proven f1 just below a found
    point's, and a cut stage that left it worse in f2."""
    from mpp.cp.solve import Result, Status
    from mpp.mobb.epsilon import Search

    instance = load(CASES[0][0])
    search = Search(instance, CASES[0][1], deadline=None)
    answers = iter([((1000, 50), 3), ((999, 60), 1), ((1000, 40), 3), ((1001, 45), 1),
                    ((1000, 44), 3)])

    def scripted(*args, **kwargs) -> Result:
        (f1, f2), proven = next(answers)
        return Result(Status.FEASIBLE, CASES[0][1], object(), None, f1, f1,
                      {"distance_nm": f1, "makespan_h": f2}, 0.0, proven_stages=proven)

    monkeypatch.setattr(search.solver, "solve", scripted)
    monkeypatch.setattr(search, "_hint", lambda *args: (None, False))
    effort = search.stage_effort
    search.solve(CASES[0][1], {})  # (1000, 50), every stage proven
    search.solve(CASES[0][1], {})  # (999, 60) cut: (1000, 50) is no worse, so not kept
    assert list(search.found) == [(1000, 50)] and search.stage_effort == 2 * effort
    search.solve(CASES[0][1], {})  # (1000, 40): proven
    search.solve(CASES[0][1], {})  # (1001, 45) cut: (1000, 40) is no worse
    assert list(search.found) == [(1000, 50), (1000, 40)] and search.stage_effort == 4 * effort
    search.unrefined.add((1000, 50))  # as if it had come from a cut stage
    search.solve(CASES[0][1], {})  # (1000, 44) beats the cut (1000, 50): dropped
    assert list(search.found) == [(1000, 40), (1000, 44)] and search.stage_effort == 8 * effort


def test_the_logged_certificate_steps_hold_for_the_brute_force_front(caplog):
    """Cut after its two extreme solves, `split_clusters`' run logs its steps on
    ``mpp.mobb``: the sweep cut short (one sub-solve, the other kept for the makespan
    extreme), the relaxation's bound over every plan and under makespan caps. Every
    logged bound holds for each brute-force point it speaks of, and the one over every
    plan is the certificate's ideal point."""
    import logging
    import re

    instance = split_clusters()
    objectives = ("distance_nm", "makespan_h")
    with caplog.at_level(logging.INFO, logger="mpp.mobb"):
        cut = exact_front(instance, objectives, max_subsolves=2)
    lines = [r.getMessage() for r in caplog.records if r.name == "mpp.mobb"]
    assert any(line.startswith("sweep cut short after 1 sub-solve (") for line in lines)
    stated = [(float(b), float(cap) if cap else math.inf) for b, cap in re.findall(
        r"^relaxation: distance_nm >= (\S+) (?:over every plan|with makespan_h <= (\S+))",
        "\n".join(lines), re.M)]
    assert len(stated) >= 2 and any(cap < math.inf for _, cap in stated)
    brute = brute_front(instance, objectives)
    for bound, cap in stated:
        assert all(d >= bound * (1 - 1e-5) for d, m in brute if m <= cap), (bound, cap)
    assert min(c[0] for c in cut.stats["lower_bounds"]) == pytest.approx(
        max(b for b, cap in stated if cap == math.inf), rel=1e-5)


@pytest.mark.parametrize("min_barred", [0.0, 1.0])
def test_the_fixing_lifts_the_ideal_point_to_the_optimum_the_relaxation_misses(
        min_barred, monkeypatch):
    """A random mission whose route relaxation stays below its distance optimum (by
    0.6 %), known only by its fastest plan: `lift_by_fixing` finds the brute force's
    distance optimum, keeps it as a point and lifts the ideal distance to it (within
    the model's resolution), never above it. Required to bar every pair at its first
    level, it solves nothing and leaves the ideal point and the points as they were."""
    import random

    from random_missions import brute, small_mission

    import mpp.cp.fixing
    from mpp.cp.columns import Relaxations

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)
    optimum = found.optima["distance_nm"]
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                             hints=[found.plans["makespan_h"]])
    cert = certificate.Certificate(search)
    relaxations = Relaxations(search.solver.mission, search.hints)
    lifted = relaxations.bounds(search.objectives)["distance_nm"]
    assert lifted < optimum * (1 - 1e-3)  # what the relaxation alone leaves open
    search.ideal[0] = lifted
    monkeypatch.setattr(certificate, "FIXING_MIN_BARRED", min_barred)
    monkeypatch.setattr(mpp.cp.fixing, "MIN_SETTLED", 1.1)  # no share of settled pairs will do
    cert.lift_by_fixing(cert.ladder(relaxations), None)
    if min_barred == 1.0:
        assert (search.ideal[0], search.found, search.subsolves) == (lifted, {}, 0)
        return
    resolution = search.solver.mission.resolution("distance_nm")
    assert optimum - 2 * resolution <= search.ideal[0] <= optimum * (1 + 1e-9)
    assert min(r.objectives["distance_nm"] for r in search.found.values()) == pytest.approx(
        optimum, rel=1e-6)


def _recording_ladder(built: list, bound: float, knowns: list | None = None) -> type:
    """A stand-in for `certificate.Ladder` that records the (duals, best, bounds) it is built
    with in ``built`` (and its ``known`` in ``knowns``) and climbs one level, proven
    empty, that bounds f1 by ``bound``."""
    from mpp.cp.fixing import Level
    from mpp.cp.solve import Result, Status

    class Ladder:
        skipped = None
        over = False

        def __init__(self, solver, columns, given, best, hint, workers, min_barred, bounds,
                     then=(), close=0.0, known=-math.inf):
            built.append((given, best, bounds))
            if knowns is not None:
                knowns.append(known)

        def climb(self, deadline):
            result = Result(Status.INFEASIBLE, ("distance_nm",), None, None, None, None,
                            None, 0.0)
            yield Level(bound, bound, result, 0, 0.0)

    return Ladder


@pytest.mark.parametrize("at_ideal", [False, True])
def test_the_levels_go_on_after_the_caps_only_where_the_gap_is_at_the_ideal(
        at_ideal, monkeypatch):
    """`Certificate.relax` climbs the fixing ladder before the makespan caps, for its share
    of the time; after them it climbs on, until the relaxations' deadline, exactly where
    the certified gap is then at the ideal f1 (which the caps cannot lower) and the
    ladder has not ended; elsewhere the corners that caps left get that time
    (`lift_capped_corner`). The ladder is a recording stand-in; the mission is one whose
    relaxation stays below its distance optimum."""
    import random
    import time

    from random_missions import brute, small_mission

    climbs = []

    class Ladder:
        over, skipped = False, None

        def __init__(self, *args, **kwargs):
            pass

        def climb(self, deadline):
            climbs.append(deadline)
            return iter(())

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                             hints=[found.plans["makespan_h"]])
    cert = certificate.Certificate(search)
    capped = []
    monkeypatch.setattr(certificate, "Ladder", Ladder)
    monkeypatch.setattr(certificate.Certificate, "_gap_at_ideal", lambda self: at_ideal)
    monkeypatch.setattr(certificate.Certificate, "lift_capped_corner",
                        lambda self, relaxations, deadline: capped.append(deadline))
    deadline = time.monotonic() + 600.0
    cert.relax(deadline)
    if at_ideal:  # all the time left before the caps, and what they left after them
        assert len(climbs) == 2 and climbs[1] == deadline and not capped
    else:  # half the time left before the caps; after them, the capped corners' levels
        assert len(climbs) == 1 and climbs[0] < deadline and capped == [deadline]


class _EndedLadder:
    """A stand-in for `certificate.Ladder` that has ended: it climbs no level."""

    over, skipped = True, None

    def __init__(self, *args, **kwargs):
        pass

    def climb(self, deadline):
        return iter(())


def test_the_start_tree_runs_only_where_the_least_f1_is_far_above_the_ideal(monkeypatch):
    """`Certificate.relax` runs the tree over coupled starts exactly where the least f1
    known lies `STARTS_MIN_EXCESS` or more above the ideal f1 after the relaxations:
    with the threshold at half that excess it runs, at twice it not. The tree and the
    ladder are recording stand-ins; the mission's relaxation stays below its optimum."""
    import random
    import time

    from random_missions import brute, small_mission

    from mpp.mobb.region import first_excess

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)

    monkeypatch.setattr(certificate, "Ladder", _EndedLadder)
    excesses = []
    monkeypatch.setattr(certificate.Certificate, "lift_by_starts", lambda self, r, d: (
        excesses.append(first_excess(self.search.known(), self.search.ideal[0]))))

    def runs(threshold: float) -> bool:
        monkeypatch.setattr(certificate, "STARTS_MIN_EXCESS", threshold)
        search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                                hints=[found.plans["makespan_h"]])
        before = len(excesses)
        certificate.Certificate(search).relax(time.monotonic() + 60.0)
        return len(excesses) > before

    assert runs(0.0)
    excess = excesses[0]
    assert excess > 0
    assert runs(excess / 2) and not runs(2 * excess)


@pytest.mark.parametrize("ideal, stated", [(0.95, 0.97), (0.97, 0.9)])
def test_a_corner_within_a_cap_is_lifted_by_the_levels_under_that_cap(
        ideal, stated, monkeypatch):
    """A front of one point (d, m) and a lower bound set of the ideal (ideal d, 0.8 m) and
    the statement "makespan <= m: distance >= stated d": the worst corner, (0.97 d,
    0.8 m), lies within that statement's region, left by the statement (0.97 d stated)
    or by the ideal (the statement below it). `lift_capped_corner` climbs a ladder of
    the generation under that cap (its duals, the cap as a CP bound), adds each level's
    bound as a statement of the cap, and stops when no untried cap holds the worst
    corner, or when a ladder climbs no level. The ladder is a recording stand-in."""
    import random
    import time
    from types import SimpleNamespace

    from random_missions import brute, small_mission

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                             hints=[found.plans["makespan_h"]])
    cert = certificate.Certificate(search)
    (d, m), = search.known()
    search.ideal = [ideal * d, 0.8 * m]
    search.statements = [((None, m), stated * d)]
    assert search.lower_bound_set().corners == [(0.97 * d, 0.8 * m), (ideal * d, m)][
        :1 + (stated > ideal)]
    mm = search.solver.mission
    duals = object()
    back_by = math.ceil(m / mm.time_unit_h) + 1
    relaxations = SimpleNamespace(columns=SimpleNamespace(duals={
        ("distance_nm", back_by): duals, ("distance_nm", None): object()}))
    built, knowns = [], []
    Ladder = _recording_ladder(built, 0.99 * d, knowns)
    monkeypatch.setattr(certificate, "Ladder", Ladder)
    cert.lift_capped_corner(relaxations, time.monotonic() + 60.0)
    units = mm.to_units("makespan_h", m) + mm.resolution_units("makespan_h")
    assert built == [(duals, d, {"makespan_h": units})]
    assert knowns == [max(ideal, stated) * d]  # it climbs from the least f1 proven there
    assert search.statements[-1] == ((None, m), 0.99 * d)
    assert min(c[0] for c in search.lower_bound_set().corners if c[1] < m) == 0.99 * d
    # a ladder that climbs nothing (its first level settles too few pairs) ends the lift:
    # the next cap's would be alike
    search.statements = [((None, m), stated * d), ((None, 1.5 * m), stated * d)]
    relaxations.columns.duals[("distance_nm", math.ceil(1.5 * m / mm.time_unit_h) + 1)] = duals
    built.clear()
    monkeypatch.setattr(Ladder, "climb", lambda self, deadline: iter(()))
    cert.lift_capped_corner(relaxations, time.monotonic() + 60.0)
    assert len(built) == 1


@pytest.mark.parametrize("looser", [0.99, 1.0])
def test_a_ladder_under_a_cap_starts_above_what_a_looser_cap_proved(looser, monkeypatch):
    """A looser cap's statement (every plan within 1.5 m has distance >= ``looser`` d)
    holds within the cap m of the one point known, (d, m): the ladder under m (CP-SAT
    on a tiny mission, the duals over every plan) solves no level at or below it, and
    where it reaches d (within `TOP_MARGIN`), it solves none and states d for the cap.
    Every plan the search keeps passes `evaluate` with the objectives it was kept with."""
    import random

    from random_missions import brute, small_mission

    from mpp.cp.columns import Relaxations

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                             hints=[found.plans["makespan_h"]])
    cert = certificate.Certificate(search)
    relaxations = Relaxations(search.solver.mission, search.hints)
    relaxations.bounds(search.objectives)
    duals = relaxations.columns.duals["distance_nm", None]
    (d, m), = search.known()
    search.statements = [((None, 1.5 * m), looser * d)]
    taken = []
    monkeypatch.setattr(cert, "_take", lambda level, where: taken.append(level))
    assert cert.climb_under(relaxations, m, None, duals)
    assert all(level.most > looser * d for level in taken)
    if looser == 1.0:
        assert taken == [] and search.statements[-1] == ((None, m), d)
    else:
        assert taken
    for kept in search.found.values():  # the hint's plan and any a level found
        verdict = evaluate(instance, kept.plan)
        assert verdict.feasible and all(verdict.objectives[n] == pytest.approx(v, rel=1e-9)
                                        for n, v in kept.objectives.items())


def test_a_capped_corner_climbs_under_the_sweep_cap_of_its_point(monkeypatch):
    """Two points, the shortest (dA, mA) and the fastest (dB, mB), and a statement at
    `CAP_STEP` under mA that holds the worst corner: `lift_capped_corner` relaxes and
    climbs under the sweep's cap of mA instead (`cap_under`, looser, the one the
    closing needs: its statement covers every plan within the tighter cap too), with
    that cap's generation's duals, up to dB, and the tighter cap counts as climbed, so
    neither ladder is climbed again. A cap with no point within `CAP_STEP` above it
    stays. The relaxation and the ladder are recording stand-ins."""
    import random
    import time
    from types import SimpleNamespace

    from random_missions import brute, small_mission

    from mpp.cp.columns import return_by

    _, instance, decision_sets = small_mission(random.Random("sweep:19"), 400)
    found = brute(instance, decision_sets)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                             hints=[found.plans["distance_nm"], found.plans["makespan_h"]])
    cert = certificate.Certificate(search)
    (da, ma), (db, mb) = sorted(search.known())
    assert da < db and mb < ma
    tight, sweep = ma * (1 - certificate.CAP_STEP), cert.cap_under(ma)
    assert mb < tight < sweep < ma
    assert cert._sweep_cap(tight) == sweep
    assert cert._sweep_cap(0.9 * mb) == 0.9 * mb  # no point within CAP_STEP above it
    search.ideal = [0.95 * da, 0.8 * mb]
    search.statements = [((None, tight), 0.97 * db)]
    mm = search.solver.mission
    duals = object()
    relaxed = []

    def bound_by_makespan(name, cap, seconds):
        relaxed.append(cap)
        return 0.96 * db

    relaxations = SimpleNamespace(bound_by_makespan=bound_by_makespan, columns=SimpleNamespace(
        duals={("distance_nm", return_by(mm, sweep)): duals,
               ("distance_nm", return_by(mm, tight)): object()}))
    built = []
    Ladder = _recording_ladder(built, 0.99 * db)
    monkeypatch.setattr(certificate, "Ladder", Ladder)
    for _ in range(2):
        cert.lift_capped_corner(relaxations, time.monotonic() + 60.0)
    assert relaxed == [sweep]
    assert built == [(duals, db, {"makespan_h": cert._cap_units(sweep)})]
    assert search.statements[1:] == [((None, sweep), 0.96 * db), ((None, sweep), 0.99 * db)]
    assert {tight, sweep} <= cert.caps_laddered
    assert min(c[0] for c in search.lower_bound_set().corners if c[1] <= tight) == 0.99 * db


def test_a_capped_corner_climbs_under_the_cap_that_closes_its_step(monkeypatch):
    """Points A (slowest), B and C (fastest), and D, dominated by C, just above a cap
    whose statement holds the worst corner, faster than C: `lift_capped_corner` relaxes
    and climbs under the sweep's cap of B (`_closing_cap`), the statement that closes
    the step from C to B, not under the sweep's cap of D (`_sweep_cap`), which it
    covers. A corner beyond the slowest point has no such cap. The points, the
    relaxation and the ladder are stand-ins."""
    import random
    import time
    from types import SimpleNamespace

    from random_missions import small_mission

    from mpp.cp.columns import return_by
    from mpp.mobb.region import worst_corner

    _, instance, _ = small_mission(random.Random("sweep:19"), 400)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None)
    cert = certificate.Certificate(search)
    a, b, c, d = (100.0, 10.0), (101.0, 6.6), (130.0, 6.0), (130.0, 6.5)
    monkeypatch.setattr(search, "known", lambda: [a, b, c, d])
    tight = d[1] * (1 - certificate.CAP_STEP)
    search.ideal = [99.0, 5.95]
    search.statements = [((None, cert.cap_under(a[1])), 100.5), ((None, tight), 120.0)]
    worst = worst_corner(search.known(), search.lower_bound_set().corners)
    assert worst == (120.0, 5.95)
    closing = cert.cap_under(b[1])
    assert cert._closing_cap(worst) == closing
    assert cert._sweep_cap(tight) == cert.cap_under(d[1]) < closing
    # the step from B to A; none beyond the slowest point; the step of C's makespan,
    # though B is nearer the corner
    assert cert._closing_cap((99.0, cert.cap_under(a[1]))) == cert.cap_under(a[1])
    assert cert._closing_cap((99.0, 10.5)) is None
    assert cert._closing_cap((99.5, c[1])) == closing
    mm = search.solver.mission
    duals = object()
    relaxed = []

    def bound_by_makespan(name, cap, seconds):
        relaxed.append(cap)
        return 121.0

    relaxations = SimpleNamespace(bound_by_makespan=bound_by_makespan, columns=SimpleNamespace(
        duals={("distance_nm", return_by(mm, closing)): duals}))
    built = []
    monkeypatch.setattr(certificate, "Ladder", _recording_ladder(built, 129.99))
    cert.lift_capped_corner(relaxations, time.monotonic() + 60.0)
    assert relaxed == [closing]
    assert built == [(duals, c[0], {"makespan_h": cert._cap_units(closing)})]
    assert search.statements[2:] == [((None, closing), 121.0), ((None, closing), 129.99)]
    assert {tight, closing} <= cert.caps_laddered


def test_a_first_solve_cut_at_its_share_leaves_the_rest_to_the_certificate(monkeypatch):
    """With a time limit, the first sub-solve may take `FIRST_SOLVE_SHARE` of it, and an
    extreme after a sweep cut that early only `EXTREME_SHARE`: the rest goes to the
    relaxations (`Certificate.relax`), which get the run's whole deadline. The first solve is
    made to come back unproven, as at 25 tasks."""
    import time

    from mpp.cp.solve import Result, Solver, Status

    limits, relaxed = [], []
    solve = Solver.solve

    def recorded(solver, objective, bounds=None, **kwargs):
        limits.append(kwargs["time_limit"])
        if len(limits) == 1:
            return Result(Status.UNKNOWN, tuple(objective), None, None, None, None, None,
                          kwargs["time_limit"])
        return solve(solver, objective, bounds, **kwargs)

    monkeypatch.setattr(Solver, "solve", recorded)
    monkeypatch.setattr(certificate.Certificate, "relax",
                        lambda search, deadline: relaxed.append(deadline - time.monotonic()))
    time_limit = 100.0
    cut = exact_front(load(CASES[0][0]), CASES[0][1], time_limit=time_limit)
    assert not cut.exact and len(limits) == 2  # the first solve, then the makespan extreme
    instance = load(CASES[0][0])
    assert cut.points  # the extreme's plan, which must pass the evaluator
    for point, plan in zip(cut.points, cut.plans, strict=True):
        verdict = evaluate(instance, plan)
        assert verdict.feasible
        assert point == tuple(verdict.objectives[n] for n in CASES[0][1])
    assert limits[0] <= epsilon.FIRST_SOLVE_SHARE * time_limit
    assert limits[1] <= epsilon.EXTREME_SHARE * time_limit
    assert relaxed[0] > (1 - epsilon.FIRST_SOLVE_SHARE - epsilon.EXTREME_SHARE) * time_limit - 5


def test_closing_by_levels_walks_the_front_to_its_end(monkeypatch):
    """Where the levels prove the least distance, `close_by_levels` closes the
    certificate as the sweep would: each cap lies just under a point's makespan
    (`cap_under`), the levels under it find the least distance there and prove it, and
    the certificate closes (`closed_front`) with every brute-force point within its
    gap, every statement below every brute-force plan within its cap, and no closed
    point beaten by a brute-force plan. The caps at `CAP_STEP` and the capped corners'
    levels are switched off, so these levels alone close it; without them the front
    stays open."""
    import random

    from random_missions import brute, small_mission

    _, instance, decision_sets = small_mission(random.Random("sweep:59"), 400)
    objectives = ("distance_nm", "makespan_h")
    truth = brute(instance, decision_sets)
    assert len(truth.front(objectives)) == 3
    monkeypatch.setattr(certificate.Certificate, "lift_by_makespan", lambda *args: None)
    monkeypatch.setattr(certificate.Certificate, "lift_capped_corner", lambda *args: None)

    def closing(close: bool) -> certificate.Certificate:
        search = epsilon.Search(instance, objectives, None,
                                 hints=[truth.plans["distance_nm"]])
        cert = certificate.Certificate(search)
        if not close:
            monkeypatch.setattr(certificate.Certificate, "close_by_levels", lambda *args: None)
        search.extremes()
        cert.relax(None)
        return cert

    cert = closing(True)
    search = cert.search
    closed = search.closed_front()
    assert closed is not None
    gap = certified_gap(closed, search.lower_bound_set().corners)
    for b in truth.front(objectives):
        assert any(all(e <= v * (1 + gap) + 1e-9 for e, v in zip(p, b, strict=True))
                   for p in closed), b
    plans = [(v[OBJECTIVES.index("distance_nm")], v[OBJECTIVES.index("makespan_h")])
             for v in truth.vectors]
    for (_, cap), least in search.statements:  # each statement holds for every plan
        within = [d for d, m in plans if cap is None or m <= cap]
        assert least <= min(within, default=math.inf) + 1e-9
    assert not any(beats(b, p) for b in plans for p in closed)  # MODEL.md's second claim
    assert len(cert.caps_laddered) >= 2
    assert closing(False).search.closed_front() is None


@pytest.mark.parametrize("at_ideal", [True, False])
def test_the_start_tree_goes_on_with_the_time_left_where_the_gap_is_at_the_ideal(
        monkeypatch, at_ideal):
    """After the levels and the caps, `Certificate.relax` gives the tree over coupled
    starts the time left, from where it stopped, exactly where the corner that sets the
    certified gap lies at the ideal f1 (which only it and the levels lift).
    The tree and the ladder are recording stand-ins."""
    import random
    import time

    from random_missions import brute, small_mission

    _, instance, decision_sets = small_mission(random.Random("fixing:6"), 400)
    found = brute(instance, decision_sets)

    lifts = []

    class Tree:
        pieces = 0

        def __init__(self, mission, columns, name, root):
            self.root = root

        def lift(self, best, deadline):
            lifts.append(deadline)
            self.pieces += 1
            return self.root  # no higher: the bound stays valid

    monkeypatch.setattr(certificate, "Ladder", _EndedLadder)
    monkeypatch.setattr(certificate, "StartTree", Tree)
    monkeypatch.setattr(certificate, "coupled_tasks", lambda instance: [0])
    monkeypatch.setattr(certificate, "STARTS_MIN_EXCESS", 0.0)
    monkeypatch.setattr(certificate.Certificate, "_worst_at_ideal", lambda self: at_ideal)
    search = epsilon.Search(instance, ("distance_nm", "makespan_h"), None,
                            hints=[found.plans["makespan_h"]])
    deadline = time.monotonic() + 60.0
    certificate.Certificate(search).relax(deadline)
    assert len(lifts) == (2 if at_ideal else 1) and lifts[0] < deadline
    assert lifts[1:] == ([deadline] if at_ideal else [])


@pytest.mark.parametrize(("corners", "at_ideal"), [
    ([(95.0, 3.0), (108.0, 2.95)], True),  # the worst, (95, 3), is 15.8 % from (110, 3)
    ([(95.0, 3.0), (100.0, 2.0)], False)])  # the worst, (100, 2), is 50 % from (110, 3)
def test_the_worst_corner_at_the_ideal_f1(corners, at_ideal):
    """`Certificate._worst_at_ideal` by hand: the points (100, 5) and (110, 3), the
    ideal f1 95; the corner farthest from its nearest point (the multiplicative
    excess) lies at the ideal f1 or above it."""
    from types import SimpleNamespace

    search = SimpleNamespace(known=lambda: [(100.0, 5.0), (110.0, 3.0)], ideal=[95.0, 2.0],
                             lower_bound_set=lambda: SimpleNamespace(corners=corners))
    assert certificate.Certificate(search)._worst_at_ideal() is at_ideal
