"""The paper's crossover and mutation operators keep chromosomes valid."""

from __future__ import annotations

import random

import pytest
from ga_support import chromosomes, load_pair
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.ga import operators as op
from mpp.ga.encoding import Chromosome, GeneSpace

SPACES = {name: GeneSpace.from_instance(load_pair(name)[0]) for name in ("tiny", "allen")}

CROSSOVERS = [op.cx_two_point_tasks, op.cx_pmx_order, op.cx_two_point_uavs, op.cx_chromosome]
MUTATIONS = {
    "mut_uniform_tasks": lambda ch, sp, rng: op.mut_uniform_tasks(ch, sp, rng, 1.0),
    "mut_insert_order": lambda ch, sp, rng: op.mut_insert_order(ch, rng),
    "mut_uniform_uavs": lambda ch, sp, rng: op.mut_uniform_uavs(ch, sp, rng, 1.0),
    "mut_chromosome": lambda ch, sp, rng: op.mut_chromosome(ch, sp, rng, 0.5),
    "mut_swap_uavs": lambda ch, sp, rng: op.mut_swap_uavs(ch, sp, rng),
}


class Scripted(random.Random):
    """A generator whose ``randint`` and ``sample`` return scripted values."""

    def __init__(self, ints=(), samples=()) -> None:
        super().__init__(0)
        self.ints, self.samples = list(ints), list(samples)

    def randint(self, a: int, b: int) -> int:
        v = self.ints.pop(0)
        assert a <= v <= b
        return v

    def sample(self, population, k):
        return self.samples.pop(0)


RNGS = st.randoms(use_true_random=False)
"""Generators whose draws hypothesis controls, so that a failing example shrinks."""


@settings(max_examples=80, deadline=None)
@given(data=st.data(), name=st.sampled_from(sorted(SPACES)),
       index=st.integers(0, len(CROSSOVERS) - 1), rng=RNGS)
def test_crossovers_keep_children_valid(data, name: str, index: int, rng) -> None:
    """Every crossover turns two valid parents into two valid children."""
    space = SPACES[name]
    a, b = data.draw(chromosomes(space)), data.draw(chromosomes(space))
    c, d = CROSSOVERS[index](a.copy(), b.copy(), rng)
    assert space.problems(c) == [] and space.problems(d) == []


@settings(max_examples=80, deadline=None)
@given(data=st.data(), name=st.sampled_from(sorted(SPACES)),
       which=st.sampled_from(sorted(MUTATIONS)), rng=RNGS)
def test_mutations_keep_chromosomes_valid(data, name: str, which: str, rng) -> None:
    """Every mutation, at high rates, leaves a valid chromosome."""
    space = SPACES[name]
    ch = data.draw(chromosomes(space))
    (out,) = MUTATIONS[which](ch, space, rng)
    assert out is ch and space.problems(ch) == []


@settings(max_examples=50, deadline=None)
@given(a=chromosomes(SPACES["allen"]), b=chromosomes(SPACES["allen"]), rng=RNGS)
def test_task_crossover_moves_task_genes_together(a: Chromosome, b: Chromosome, rng) -> None:
    """Parts 1, 4 and 5 are cut at the same points: each task's UAVs, profiles and
    sensors come from one parent, and the two children share out the parents' genes."""
    space = SPACES["allen"]
    c, d = op.cx_two_point_tasks(a.copy(), b.copy(), rng)

    def triple(ch: Chromosome, t: int) -> tuple:
        return ch.uavs[t], ch.profiles[t], ch.sensors[t]

    for t in range(space.n_tasks):
        assert {triple(c, t), triple(d, t)} == {triple(a, t), triple(b, t)}
        assert triple(c, t) in (triple(a, t), triple(b, t))


def test_pmx_matches_the_textbook_example() -> None:
    """PMX of Goldberg's example (cuts after 3 and 7) gives the textbook children."""
    p1 = [v - 1 for v in (1, 2, 3, 4, 5, 6, 7, 8, 9)]
    p2 = [v - 1 for v in (4, 5, 2, 1, 8, 7, 6, 9, 3)]
    c1, c2 = op.pmx(p1, p2, Scripted(ints=[3, 6]))
    assert [v + 1 for v in c1] == [4, 2, 3, 1, 8, 7, 6, 5, 9]
    assert [v + 1 for v in c2] == [1, 8, 2, 4, 5, 6, 7, 9, 3]


@pytest.mark.parametrize(("positions", "expected"), [
    ((1, 3), [0, 1, 3, 2, 4]),
    ((3, 1), [0, 2, 3, 1, 4]),
])
def test_insert_mutation_moves_second_next_to_first(positions, expected) -> None:
    """Insert mutation puts the value at the second position right after the first."""
    space = SPACES["allen"]
    ch = space.random(random.Random(1))
    ch.order = [0, 1, 2, 3, 4]
    op.mut_insert_order(ch, Scripted(samples=[list(positions)]))
    assert ch.order == expected


def test_two_point_uav_crossover_swaps_gcs_and_return_together() -> None:
    """Parts 3 and 6 exchange the same UAV positions between the parents."""
    space, rng = SPACES["allen"], random.Random(5)
    a, b = space.random(rng), space.random(rng)
    c, d = op.cx_two_point_uavs(a.copy(), b.copy(), Scripted(ints=[1, 2]))
    assert c.gcs == a.gcs[:1] + b.gcs[1:3] + a.gcs[3:]
    assert c.returns == a.returns[:1] + b.returns[1:3] + a.returns[3:]
    assert d.gcs == b.gcs[:1] + a.gcs[1:3] + b.gcs[3:]


def test_swap_uavs_exchanges_the_roles_of_two_uavs() -> None:
    """mut_swap_uavs moves every task of one UAV to the other (and back) when both can
    perform it, leaving the other tasks alone."""
    space = SPACES["tiny"]
    rng = random.Random(5)
    for _ in range(50):
        ch = space.random(rng)
        before = ch.copy()
        scripted = Scripted(samples=[[0, 1]])
        scripted.seed(1)
        (out,) = op.mut_swap_uavs(ch, space, scripted)
        assert space.problems(out) == []
        for t in range(space.n_tasks):
            old, new = set(before.uavs[t]), set(out.uavs[t])
            if (0 in old) != (1 in old) and {0, 1} <= set(space.capable[t]):
                assert new == old ^ {0, 1}
            else:
                assert new == old


# ---------------------------------------------------------------- what each operator changes

ALLEN = SPACES["allen"]
SEEDS = range(300)
SHARE_TOLERANCE = 0.04
"""Measured against predicted shares over `SEEDS` draws: several standard deviations."""


def task_genes(ch: Chromosome, t: int) -> tuple:
    """Task t's genes in parts 1, 4 and 5."""
    return ch.uavs[t], ch.profiles[t], ch.sensors[t]


def unchanged_chance(space: GeneSpace, ch: Chromosome, t: int) -> float:
    """The chance that `op.mut_uniform_tasks` redraws task t's genes as they were: the
    slot drawn keeps its UAV (one of the capable UAVs not in the other slots), then its
    profile and its sensor."""
    pool = len(space.capable[t]) - space.required[t] + 1
    return sum(1 / pool / len(space.profiles[u]) / len(space.sensors[t][u])
               for u in ch.uavs[t]) / len(ch.uavs[t])


def test_uniform_task_mutation_redraws_one_slot_of_every_task_at_rate_one() -> None:
    """At rate 1 every task has one UAV slot redrawn: the share of tasks whose genes
    change is the one the gene space predicts, at most one (UAV, profile, sensor) of a
    task is new, and the order and the UAV parts stay. At rate 0 nothing changes."""
    changed = expected = total = 0.0
    for seed in SEEDS:
        rng = random.Random(seed)
        ch = ALLEN.random(rng)
        before = ch.copy()
        op.mut_uniform_tasks(ch, ALLEN, rng, 0.0)
        assert ch.key() == before.key()
        op.mut_uniform_tasks(ch, ALLEN, rng, 1.0)
        assert (ch.order, ch.gcs, ch.returns) == (before.order, before.gcs, before.returns)
        for t in range(ALLEN.n_tasks):
            new = set(zip(*task_genes(ch, t), strict=True))
            assert len(new - set(zip(*task_genes(before, t), strict=True))) <= 1
            changed += task_genes(ch, t) != task_genes(before, t)
            expected += 1 - unchanged_chance(ALLEN, before, t)
            total += 1
    assert abs(changed / total - expected / total) < SHARE_TOLERANCE
    assert changed / total > 0.5


def test_insert_mutation_moves_one_task() -> None:
    """Insert mutation moves one value of the order (the rest keep their relative
    order), changing the order unless the value lands where it was: 1 - 1/n of the
    time; the other parts stay."""
    n, changed = ALLEN.n_tasks, 0
    for seed in SEEDS:
        rng = random.Random(seed)
        ch = ALLEN.random(rng)
        before = ch.copy()
        op.mut_insert_order(ch, rng)
        assert ch.key()[:1] + ch.key()[2:] == before.key()[:1] + before.key()[2:]
        assert any([v for v in ch.order if v != moved] == [v for v in before.order if v != moved]
                   for moved in range(n))
        changed += ch.order != before.order
    assert abs(changed / len(SEEDS) - (1 - 1 / n)) < SHARE_TOLERANCE


def test_uniform_uav_mutation_redraws_gcs_and_return_at_rate_one() -> None:
    """At rate 1 each UAV's GCS and return profile are redrawn among its valid values:
    the shares that change are 1 - 1/(number of values); the task parts stay."""
    gcs = returns = gcs_expected = returns_expected = 0.0
    for seed in SEEDS:
        rng = random.Random(seed)
        ch = ALLEN.random(rng)
        before = ch.copy()
        op.mut_uniform_uavs(ch, ALLEN, rng, 1.0)
        assert ch.key()[:2] + ch.key()[3:5] == before.key()[:2] + before.key()[3:5]
        for u in range(ALLEN.n_uavs):
            gcs += ch.gcs[u] != before.gcs[u]
            returns += ch.returns[u] != before.returns[u]
            gcs_expected += 1 - 1 / len(ALLEN.gcss[u])
            returns_expected += 1 - 1 / len(ALLEN.profiles[u])
    total = len(SEEDS) * ALLEN.n_uavs
    assert abs(gcs - gcs_expected) / total < SHARE_TOLERANCE
    assert abs(returns - returns_expected) / total < SHARE_TOLERANCE
    assert gcs > 0 and returns > 0


def marked(tag: str, n_tasks: int, n_uavs: int) -> Chromosome:
    """A chromosome whose every gene carries ``tag``, to see which parent a child's
    gene comes from (the two-point crossovers do not look at the values)."""
    return Chromosome([(tag,)] * n_tasks, list(range(n_tasks)), [tag] * n_uavs,
                      [(tag,)] * n_tasks, [(tag,)] * n_tasks, [tag] * n_uavs)


@pytest.mark.parametrize(("crossover", "parts", "size"), [
    (op.cx_two_point_tasks, ("uavs", "profiles", "sensors"), 11),
    (op.cx_two_point_uavs, ("gcs", "returns"), 5),
])
def test_two_point_crossover_exchanges_one_block(crossover, parts, size) -> None:
    """A two-point crossover exchanges one non-empty block of positions, the same in
    each of its parts and in both children, and nothing else; with the two cut points
    uniform among 1..n the block covers (n + 1) / (3n) of the positions on average."""
    exchanged = 0
    for seed in SEEDS:
        a, b = marked("a", 11, 5), marked("b", 11, 5)
        c, d = crossover(a, b, random.Random(seed))
        blocks = {tuple(i for i, g in enumerate(getattr(c, part)) if "b" in g)
                  for part in parts}
        (block,) = blocks
        assert block and block == tuple(range(block[0], block[-1] + 1))
        for part in parts:
            assert [i for i, g in enumerate(getattr(d, part)) if "a" in g] == list(block)
        untouched = {"uavs", "profiles", "sensors", "gcs", "returns"} - set(parts)
        assert all(all("a" in g for g in getattr(c, part)) for part in untouched)
        exchanged += len(block)
    assert abs(exchanged / (len(SEEDS) * size) - (size + 1) / (3 * size)) < SHARE_TOLERANCE


def test_pmx_changes_the_order_and_only_the_order() -> None:
    """PMX of two different random orders changes the children's orders (nearly
    always) and leaves the other parts alone."""
    changed = 0
    for seed in SEEDS:
        rng = random.Random(seed)
        a, b = ALLEN.random(rng), ALLEN.random(rng)
        c, d = op.cx_pmx_order(a.copy(), b.copy(), rng)
        assert c.key()[:1] + c.key()[2:] == a.key()[:1] + a.key()[2:]
        assert d.key()[:1] + d.key()[2:] == b.key()[:1] + b.key()[2:]
        changed += (c.order != a.order) + (d.order != b.order)
    assert changed / (2 * len(SEEDS)) > 0.9


def test_paper_operators_change_every_part() -> None:
    """The paper's crossover and mutation (at rate 1) each change all six parts over
    many draws; the mutation at rate 0 changes only the order (its one insert move)."""
    parts = ("uavs", "order", "gcs", "profiles", "sensors", "returns")
    crossed, mutated = dict.fromkeys(parts, 0), dict.fromkeys(parts, 0)
    for seed in SEEDS:
        rng = random.Random(seed)
        a, b = ALLEN.random(rng), ALLEN.random(rng)
        c, _ = op.cx_chromosome(a.copy(), b.copy(), rng)
        m = a.copy()
        op.mut_chromosome(m, ALLEN, rng, 1.0)
        still = a.copy()
        op.mut_chromosome(still, ALLEN, rng, 0.0)
        assert still.key()[:1] + still.key()[2:] == a.key()[:1] + a.key()[2:]
        for part in parts:
            crossed[part] += getattr(c, part) != getattr(a, part)
            mutated[part] += getattr(m, part) != getattr(a, part)
    assert all(crossed.values()) and all(mutated.values()), (crossed, mutated)
