"""The local-search moves (`mpp.ga.local`): valid, doing what they say, and the move that
reaches instance 5's second exact point."""

from __future__ import annotations

import random

import pytest
from ga_support import INSTANCES, load_pair
from hypothesis import given, settings
from hypothesis import strategies as st

import mpp
from mpp.evaluate import evaluate
from mpp.ga.decode import Decoder
from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.ga.local import ParetoLocalSearch, apply_move, moves
from mpp.io import load_front

FIVE = mpp.load(INSTANCES / "5.json")
SPACES = {name: GeneSpace.from_instance(load_pair(name)[0]) for name in ("tiny", "allen")}
SPACES["5"] = GeneSpace.from_instance(FIVE)
SPACES["4d"] = GeneSpace.from_instance(mpp.load(INSTANCES / "4d.json"))
"""4d has no fixed windows and no dependencies: the order alone decides the sequences."""

NEAR_MISS = Chromosome(
    uavs=[(3,), (4,), (4,), (0,), (1,), (0, 1), (1,)], order=[2, 6, 0, 3, 5, 1, 4],
    gcs=[1, 0, 0, 1, 2],
    profiles=[("economy",), ("economy",), ("fast",), ("economy",), ("fast",),
              ("economy", "fast"), ("fast",)],
    sensors=[("EOIR_VIDEO",), ("EOIR_VIDEO",), ("EOIR_THERMAL",), ("EOIR",), ("EOIR",),
             ("MPR", "MPR"), ("MPR",)],
    returns=["economy", "fast", "economy", "economy", "fast"])
"""A front member the default GA (before the local search) got stuck on, on instance 5:
M2 flies T7, T6, T5 and R2 flies T3, T2 (distance 2319.8 NM, makespan 7.78 h)."""


def _plan_values(space: GeneSpace, ch: Chromosome) -> tuple[float, float] | None:
    verdict = evaluate(space.instance, Decoder(space)(ch).plan)
    if not verdict.feasible:
        return None
    return verdict.objectives["distance_nm"], verdict.objectives["makespan_h"]


@settings(max_examples=30, deadline=None)
@given(name=st.sampled_from(sorted(SPACES)), seed=st.integers(0, 2**32))
def test_every_move_keeps_the_chromosome_valid(name: str, seed: int) -> None:
    """Each move gives a valid chromosome, a new object, and leaves the original alone."""
    space = SPACES[name]
    ch = space.random(random.Random(seed))
    before = ch.key()
    seqs = Decoder(space).sequences(ch)
    options = moves(ch, space, seqs)
    assert options
    for move in options:
        nb = apply_move(ch, space, seqs, move)
        assert nb is not ch and nb.fitness is None
        assert space.problems(nb) == [], move
    assert ch.key() == before


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32))
def test_relocate_puts_the_task_in_the_chosen_gap(seed: int) -> None:
    """On a mission without forced orders, relocating task t to UAV v at gap i makes t the
    i-th task of v's decoded sequence; v's other tasks keep their order, the tasks of the
    other UAVs too; with ``fast`` every leg of v and its return are at v's fastest
    profile."""
    space = SPACES["4d"]
    decoder = Decoder(space)
    ch = space.random(random.Random(seed))
    seqs = decoder.sequences(ch)
    for _, t, k, v, gap, fast in (m for m in moves(ch, space, seqs) if m[0] == "relocate"):
        nb = apply_move(ch, space, seqs, ("relocate", t, k, v, gap, fast))
        after = decoder.sequences(nb)
        rest = [x for x in seqs[v] if x != t]
        assert list(after[v]) == rest[:gap] + [t] + rest[gap:]
        assert v in nb.uavs[t]
        for w in range(space.n_uavs):
            if w not in (v, *ch.uavs[t]):
                assert after[w] == seqs[w]
        if fast:
            speed = space.instance.uavs[v].profiles
            top = max(p.speed_kt for p in speed.values())
            for x in after[v]:
                assert speed[nb.profiles[x][nb.uavs[x].index(v)]].speed_kt == top
            assert speed[nb.returns[v]].speed_kt == top


def test_relocate_gives_the_new_uav_a_gcs_with_room() -> None:
    """Instance 5: T6's second slot moves from C1 to M2, whose GCS G3 is too far from T6;
    G1 (the only one covering it) is C1's, and C1 stops flying, so M2 gets G1: a
    feasible plan, which the move alone (M2 kept on G3) is not."""
    space = SPACES["5"]
    ch = Chromosome(
        uavs=[(3,), (4,), (4,), (0,), (4,), (0, 2), (1,)], order=[2, 6, 0, 3, 4, 5, 1],
        gcs=[1, 2, 0, 1, 2],
        profiles=[("fast",), ("fast",), ("fast",), ("fast",), ("fast",),
                  ("economy", "fast"), ("fast",)],
        sensors=[("EOIR_VIDEO",), ("EOIR_VIDEO",), ("EOIR_THERMAL",), ("EOIR",),
                 ("EOIR_THERMAL",), ("MPR", "SAR"), ("MPR",)],
        returns=["economy", "economy", "fast", "fast", "fast"])
    seqs = Decoder(space).sequences(ch)
    nb = apply_move(ch, space, seqs, ("relocate", 5, 1, 1, 1, False))
    assert nb.uavs[5] == (0, 1) and nb.sensors[5] == ("MPR", "MPR")
    assert nb.gcs[1] == 0 and ch.gcs[1] == 2
    assert _plan_values(space, ch) is not None and _plan_values(space, nb) is not None
    kept = nb.copy()
    kept.gcs[1] = 2
    assert _plan_values(space, kept) is None  # the same move without the GCS change


def test_one_move_takes_the_near_miss_to_the_exact_point() -> None:
    """From `NEAR_MISS`, moving T5 onto R2 between T3 and T2 with R2 flying fast gives
    instance 5's exact point (2316.65 NM, 7.21 h); without ``fast`` T2 misses its window.
    The paper's mutations need three gene changes at once for this."""
    space = SPACES["5"]
    exact = load_front(INSTANCES / "fronts" / "5__distance_nm__makespan_h.json", FIVE)
    seqs = Decoder(space).sequences(NEAR_MISS)
    assert seqs[4] == (2, 1)
    move = ("relocate", 4, 0, 4, 1, True)
    assert move in moves(NEAR_MISS, space, seqs)
    values = _plan_values(space, apply_move(NEAR_MISS, space, seqs, move))
    assert values == pytest.approx(exact.points[1], rel=1e-9)
    assert _plan_values(space, apply_move(NEAR_MISS, space, seqs, move[:-1] + (False,))) \
        is None


def test_search_draws_each_move_once_and_then_marks_the_member_explored() -> None:
    """Steps of budget 7 hand out distinct unknown neighbours until the member's moves
    are used up; the member is then explored and further steps give nothing."""
    space = SPACES["5"]
    decoder = Decoder(space)
    search = ParetoLocalSearch(decoder)
    known = {NEAR_MISS.key()}
    seqs = decoder.sequences(NEAR_MISS)
    expected = {apply_move(NEAR_MISS, space, seqs, m).key()
                for m in moves(NEAR_MISS, space, seqs)} - known
    rng = random.Random(3)
    drawn: list[tuple] = []
    while True:
        out = search.step([NEAR_MISS], 7, known.__contains__, rng)
        assert len(out) <= 7
        if not out:
            break
        drawn += [nb.key() for nb in out]
        known.update(nb.key() for nb in out)
    assert len(drawn) == len(set(drawn)) and set(drawn) == expected
    assert NEAR_MISS.key() in search.explored
    assert search.step([NEAR_MISS], 7, known.__contains__, rng) == []
